#include "experiments/control/actuator.h"

#include <gtest/gtest.h>

#include "seedbed/core/config.h"
#include "seedbed/core/error.h"

namespace seedbed::experiments {
namespace {

TEST(ElectricCylinder, DeeperMeansShorterRodAndLowerRoller) {
  CylinderOptions o;  // 5 mm/s, height = -45 + (z - 285)
  ElectricCylinder c(o, 285);
  EXPECT_DOUBLE_EQ(c.RollerHeight_mm(), -45);
  c.Command(1.0);  // deeper for 1 s
  for (int k = 0; k < 40; ++k) c.Advance(0.025, 1000);
  EXPECT_NEAR(c.Rod_mm(), 280, 1e-9);
  EXPECT_NEAR(c.RollerHeight_mm(), -50, 1e-9);
  EXPECT_DOUBLE_EQ(c.RemainingDrive_s(), 0);
  c.Advance(0.025, 1000);  // drive finished: no motion
  EXPECT_NEAR(c.Rod_mm(), 280, 1e-9);
  // Table 2: z = 310 is shallower than z = 260.
  EXPECT_GT(o.RollerHeight_mm(310), o.RollerHeight_mm(260));
  EXPECT_DOUBLE_EQ(o.RollerHeight_mm(310) - o.RollerHeight_mm(260), 50);
  EXPECT_DOUBLE_EQ(o.RodForHeight_mm(o.RollerHeight_mm(301.5)), 301.5);
}

TEST(ElectricCylinder, PartialSampleNewCommandReplacesOldAndLimits) {
  CylinderOptions o;
  ElectricCylinder c(o, 300);
  c.Command(-0.01);  // shallower for 10 ms: 0.05 mm within one 25 ms sample
  c.Advance(0.025, 0);
  EXPECT_NEAR(c.Rod_mm(), 300.05, 1e-12);
  c.Command(-5.0);
  c.Advance(1.0, 0);
  c.Command(0.2);  // replaces the 4 s still to go
  c.Advance(1.0, 0);
  EXPECT_NEAR(c.Rod_mm(), 305.05 - 1.0, 1e-9);
  c.Command(-100);
  c.Advance(100, 0);
  EXPECT_DOUBLE_EQ(c.Rod_mm(), o.rod_max_mm);
  EXPECT_TRUE(c.AtLimit());
}

TEST(ElectricCylinder, StallsAgainstMoreThanItsDrivingForce) {
  CylinderOptions o;
  ElectricCylinder c(o, 285);
  c.Command(1.0);
  c.Advance(0.5, 5200);  // deeper against 5200 N > 5000 N: stalls, time runs
  EXPECT_TRUE(c.Stalled());
  EXPECT_DOUBLE_EQ(c.Rod_mm(), 285);
  EXPECT_DOUBLE_EQ(c.RemainingDrive_s(), 0.5);
  c.Command(-1.0);  // lifting is never blocked by the soil
  c.Advance(1.0, 5200);
  EXPECT_FALSE(c.Stalled());
  EXPECT_DOUBLE_EQ(c.Rod_mm(), 290);
}

TEST(ElectricCylinder, InvertedLinkageAndValidation) {
  Config cfg = Config::FromString("linkage:\n  height_per_rod_mm: -1\n");
  CylinderOptions o = CylinderOptions::FromConfig(cfg);
  ElectricCylinder c(o, 285);
  c.Command(1.0);
  c.Advance(1.0, 0);
  EXPECT_DOUBLE_EQ(c.Rod_mm(), 290);  // this linkage lowers the roller with a longer rod
  EXPECT_DOUBLE_EQ(c.RollerHeight_mm(), -50);
  EXPECT_THROW(ElectricCylinder(CylinderOptions{}, 100), Error);
  EXPECT_THROW(CylinderOptions::FromConfig(Config::FromString("linkage: {height_per_rod_mm: 0}")),
               Error);
  EXPECT_THROW(CylinderOptions::FromConfig(Config::FromString("rod_min_mm: 400")), Error);
  EXPECT_THROW(CylinderOptions::FromConfig(Config::FromString("rod_speed_mmps: -5")), Error);
}

}  // namespace
}  // namespace seedbed::experiments
