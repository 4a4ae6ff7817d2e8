#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/kinematics/jointGeometry.h"

namespace rigbench {
namespace {

using ::testing::HasSubstr;

TEST(JointGeometry, Table31ValuesAreTheThesisCalibrationInSi) {
  const JointGeometry g = JointGeometry::thesisTable31();
  EXPECT_DOUBLE_EQ(g.k1, 0.2230);
  EXPECT_DOUBLE_EQ(g.k2, 0.2229);
  EXPECT_DOUBLE_EQ(g.r, 0.06374);
  EXPECT_DOUBLE_EQ(g.rho10, 0.2209);
  EXPECT_DOUBLE_EQ(g.rho20, 0.2204);
  EXPECT_DOUBLE_EQ(g.psi, 0.633);
  EXPECT_DOUBLE_EQ(g.lambda1(), 0.2230 + 0.06374);
  EXPECT_DOUBLE_EQ(g.lambda2(), 0.2229 + 0.06374);
}

TEST(JointGeometry, Table31IsValidWithAnEmptyMessage) {
  std::string error = "stale";
  EXPECT_TRUE(JointGeometry::thesisTable31().isValid(&error));
  EXPECT_EQ(error, "");
  EXPECT_TRUE(JointGeometry::thesisTable31().isValid(nullptr));
}

TEST(JointGeometry, NegativeArmRadiusIsRejectedNamingTheFieldAndValue) {
  JointGeometry g = JointGeometry::thesisTable31();
  g.r = -0.01;
  std::string error;
  EXPECT_FALSE(g.isValid(&error));
  EXPECT_THAT(error, HasSubstr("JointGeometry.r = -0.01"));
  EXPECT_THAT(error, HasSubstr("> 0"));
}

TEST(JointGeometry, EachInvalidLengthIsNamedInTheMessage) {
  for (const char* field : {"k1", "k2", "rho10", "rho20"}) {
    JointGeometry g = JointGeometry::thesisTable31();
    const std::string name = field;
    if (name == "k1") g.k1 = 0.0;
    if (name == "k2") g.k2 = -1.0;
    if (name == "rho10") g.rho10 = std::nan("");
    if (name == "rho20") g.rho20 = 0.0;
    std::string error;
    EXPECT_FALSE(g.isValid(&error)) << field;
    EXPECT_THAT(error, HasSubstr(std::string("JointGeometry.") + field + " = ")) << error;
  }
}

TEST(JointGeometry, PsiOutsideZeroToPiIsRejectedNamingPsi) {
  for (double psi : {0.0, -0.5, 3.2, 1e300}) {
    JointGeometry g = JointGeometry::thesisTable31();
    g.psi = psi;
    std::string error;
    EXPECT_FALSE(g.isValid(&error)) << psi;
    EXPECT_THAT(error, HasSubstr("JointGeometry.psi = ")) << error;
    EXPECT_THAT(error, HasSubstr("(0, pi)")) << error;
  }
}

TEST(JointGeometry, EveryViolationIsReportedAtOnce) {
  JointGeometry g;  // all zero
  std::string error;
  EXPECT_FALSE(g.isValid(&error));
  for (const char* field : {"k1", "k2", "r", "rho10", "rho20", "psi"}) {
    EXPECT_THAT(error, HasSubstr(std::string("JointGeometry.") + field)) << error;
  }
}

}  // namespace
}  // namespace rigbench
