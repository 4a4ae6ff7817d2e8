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

}  // namespace
}  // namespace rigbench::sim
