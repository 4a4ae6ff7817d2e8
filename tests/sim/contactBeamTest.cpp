#include <cmath>

#include <gtest/gtest.h>

#include "sim/contactBeam.h"

namespace rigbench::sim {
namespace {

ContactConfig beam() {
  ContactConfig c;
  c.enabled = true;
  c.angle = 0.15;
  c.side = -1;
  c.radius = 0.49;
  c.stiffness = 2500.0;
  c.damping = 50.0;
  return c;
}

TEST(ContactBeam, NoForceOnTheFreeSideOrWhenDisabled) {
  const ContactConfig c = beam();
  EXPECT_EQ(contactForce(c, 0.2, -1.0).force, 0.0);
  EXPECT_FALSE(contactForce(c, 0.2, -1.0).touching);
  ContactConfig off = c;
  off.enabled = false;
  EXPECT_EQ(contactForce(off, 0.1, 0.0).force, 0.0);
}

TEST(ContactBeam, StaticForceIsStiffnessTimesRodPenetrationAndTorqueOpposesIt) {
  const ContactConfig c = beam();
  const ContactForce f = contactForce(c, 0.15 - 0.01, 0.0);
  EXPECT_TRUE(f.touching);
  EXPECT_NEAR(f.force, 2500.0 * 0.49 * 0.01, 1e-12);
  EXPECT_NEAR(f.torque, 0.49 * f.force, 1e-12);  // pushes the arm back towards +gamma
}

TEST(ContactBeam, BeamPushesButNeverPulls) {
  const ContactConfig c = beam();
  // Penetrating slightly but retreating fast: the damper would pull; the contact cannot.
  const ContactForce f = contactForce(c, 0.15 - 1e-4, 5.0);
  EXPECT_TRUE(f.touching);
  EXPECT_EQ(f.force, 0.0);
}

TEST(ContactBeam, SideFlipsTheGeometry) {
  ContactConfig c = beam();
  c.side = 1;
  EXPECT_EQ(contactForce(c, 0.1, 0.0).force, 0.0);
  const ContactForce f = contactForce(c, 0.16, 0.0);
  EXPECT_NEAR(f.force, 2500.0 * 0.49 * 0.01, 1e-9);
  EXPECT_LT(f.torque, 0.0);
}


// --- The beam with a modal mass (docs/model.md 7.1) -------------------------------------------

ContactConfig massiveBeam() {
  ContactConfig c = beam();
  c.modalMass = 0.3;
  c.contactStiffness = 2.0e5;
  c.contactDissipation = 1.0e5;
  return c;
}

TEST(ContactBeam, WithoutAModalMassTheBeamContactIsTheMasslessBeamsForce) {
  const ContactConfig c = beam();
  for (double gamma : {0.2, 0.15 - 1e-3, 0.14, 0.1}) {
    for (double rate : {-0.4, 0.0, 0.3}) {
      const ContactForce plain = contactForce(c, gamma, rate);
      // The deflection arguments are not read without a modal mass.
      const BeamContact b = beamContact(c, gamma, rate, 1.0, -2.0);
      EXPECT_EQ(b.contact.force, plain.force);
      EXPECT_EQ(b.contact.torque, plain.torque);
      EXPECT_EQ(b.contact.touching, plain.touching);
      EXPECT_EQ(b.beamAcceleration, 0.0);
    }
  }
}

TEST(ContactBeam, TheRodPressesTheModalMassThroughTheContactSpringAndTheBeamHoldsItBack) {
  const ContactConfig c = massiveBeam();
  // Rod 1 mm into the beam's rest position, the modal mass deflected by 0.8 mm, both at rest:
  // the contact carries k_c (p - y) = 2e5 x 0.2e-3 = 40 N; the bending spring holds 2500 x 0.8e-3.
  const double gamma = 0.15 - 1e-3 / 0.49;
  const BeamContact b = beamContact(c, gamma, 0.0, 0.8e-3, 0.0);
  EXPECT_TRUE(b.contact.touching);
  EXPECT_NEAR(b.contact.force, 40.0, 1e-9);
  EXPECT_NEAR(b.contact.torque, 0.49 * 40.0, 1e-9);
  EXPECT_NEAR(b.beamAcceleration, (40.0 - 2.0) / 0.3, 1e-9);
  // With the rod moving in at 0.1 m/s and the mass at 0.04 m/s, the Hunt-Crossley dissipation
  // adds 1e5 x 0.2e-3 x 0.06 = 1.2 N and the beam's own damping holds back 50 x 0.04 N.
  const BeamContact moving = beamContact(c, gamma, -0.1 / 0.49, 0.8e-3, 0.04);
  EXPECT_NEAR(moving.contact.force, 41.2, 1e-9);
  EXPECT_NEAR(moving.beamAcceleration, (41.2 - 2.0 - 2.0) / 0.3, 1e-9);
  // At the touch (no indentation yet) the force is zero however fast the rod comes in.
  EXPECT_LT(beamContact(c, 0.15 - 1e-12, -1.0, 0.0, 0.0).contact.force, 1e-6);
}

TEST(ContactBeam, AModalMassAheadOfTheRodRingsOnItsOwnSpringAndIsNeverPulled) {
  const ContactConfig c = massiveBeam();
  // The rod 1 mm in, the mass 1.5 mm: a gap, no force; the mass falls back on its own spring.
  const double gamma = 0.15 - 1e-3 / 0.49;
  const BeamContact apart = beamContact(c, gamma, 0.0, 1.5e-3, 0.1);
  EXPECT_FALSE(apart.contact.touching);
  EXPECT_EQ(apart.contact.force, 0.0);
  EXPECT_EQ(apart.contact.torque, 0.0);
  EXPECT_NEAR(apart.beamAcceleration, -(2500.0 * 1.5e-3 + 50.0 * 0.1) / 0.3, 1e-9);
  // In contact but the mass running away faster than the spring pushes (g' below
  // -contactStiffness / contactDissipation = -2 m/s): no pull.
  const BeamContact leaving = beamContact(c, gamma, 0.0, 0.9e-3, 3.0);
  EXPECT_TRUE(leaving.contact.touching);
  EXPECT_EQ(leaving.contact.force, 0.0);
}

// A free rod of mass M hitting the beam's modal mass m through an undamped contact spring much
// stiffer than the beam's: the collision is elastic, so after it the velocities are the closed
// form of momentum and energy conservation, v1 = v0 (M - m) / (M + m), u1 = 2 M v0 / (M + m).
TEST(ContactBeam, AnElasticImpactOnTheModalMassConservesMomentumAndEnergy) {
  ContactConfig c = massiveBeam();
  c.contactDissipation = 0.0;
  c.stiffness = 1e-6;  // the beam's own spring and damper take no part in the short impact
  c.damping = 0.0;
  const double rodMass = 2.96;  // kg, the arm's 0.71 kg m^2 seen at 0.49 m
  const double inertia = rodMass * c.radius * c.radius;
  const double v0 = 0.17;  // m/s at the rod, towards the beam (gamma decreasing)
  // State: gamma, gamma', y, y'; RK4 with dt = 1 us (the contact's period is 8 ms).
  double x[4] = {c.angle + 1e-5, -v0 / c.radius, 0.0, 0.0};
  auto deriv = [&](const double* s, double* d) {
    const BeamContact b = beamContact(c, s[0], s[1], s[2], s[3]);
    d[0] = s[1];
    d[1] = b.contact.torque / inertia;
    d[2] = s[3];
    d[3] = b.beamAcceleration;
  };
  const double dt = 1e-6;
  bool touched = false;
  for (int n = 0; n < 100000; ++n) {
    double k1[4], k2[4], k3[4], k4[4], t[4];
    deriv(x, k1);
    for (int i = 0; i < 4; ++i) t[i] = x[i] + 0.5 * dt * k1[i];
    deriv(t, k2);
    for (int i = 0; i < 4; ++i) t[i] = x[i] + 0.5 * dt * k2[i];
    deriv(t, k3);
    for (int i = 0; i < 4; ++i) t[i] = x[i] + dt * k3[i];
    deriv(t, k4);
    for (int i = 0; i < 4; ++i) x[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    const bool touching = beamContact(c, x[0], x[1], x[2], x[3]).contact.touching;
    if (touching) touched = true;
    if (touched && !touching) break;
  }
  ASSERT_TRUE(touched);
  const double m = c.modalMass;
  EXPECT_NEAR(-x[1] * c.radius, v0 * (rodMass - m) / (rodMass + m), 1e-5);
  EXPECT_NEAR(x[3], 2.0 * rodMass * v0 / (rodMass + m), 1e-5);
}

}  // namespace
}  // namespace rigbench::sim
