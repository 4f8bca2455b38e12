// The ball-drop surface of scenario/surface.h against hand-computed heights, and the clods it
// leaves out when told to: a clod carried by the spinning roller over a probe once set that
// probe's start 0.17 m above the soil (World::SupportedClumps).
#include "seedbed/scenario/surface.h"

#include <gtest/gtest.h>

#include <cmath>

#include "seedbed/core/error.h"
#include "tests/fixtures/world_fixtures.h"

namespace seedbed::scenario {
namespace {

using testing::BoxOptions;
using testing::FloorPlane;
using testing::SingleMaterialSetup;
using testing::SphereSpec;
using testing::SpringDashpot;

constexpr double kR = 0.005;

// A square layer of touching spheres of radius kR resting on a floor, 10 x 10, centres at
// z = kR (clumps 0..99, row-major in x).
void AddLayer(dynamics::World& world) {
  world.AddGeometry(FloorPlane());
  for (int i = 0; i < 10; ++i) {
    for (int j = 0; j < 10; ++j) {
      world.AddClump(SphereSpec(Vec3(2 * kR * i, 2 * kR * j, kR * 0.999), kR));
    }
  }
}

TEST(Surface, BallDropOnASphereAndBetweenFour) {
  SpringDashpot model;
  dynamics::World world(BoxOptions(1e-5, Vec3(-1, -1, -0.1), Vec3(1, 1, 1)),
                        SingleMaterialSetup(&model));
  AddLayer(world);
  world.Step();
  SurfaceOptions o;
  o.ball_radius = 0.005;
  // Right above a sphere: the ball rests on its top.
  EXPECT_NEAR(SurfaceHeightAt(world.store(), 4 * kR, 4 * kR, o),
              world.store().position[22].z() + kR, 1e-12);
  // Above the middle of four spheres (horizontal distance sqrt(2) kR to each): the ball centre
  // sits at z + sqrt((b + r)^2 - 2 r^2), its bottom b lower.
  const double z = world.store().position[0].z();
  const double expected =
      z + std::sqrt(std::pow(o.ball_radius + kR, 2) - 2 * kR * kR) - o.ball_radius;
  EXPECT_NEAR(SurfaceHeightAt(world.store(), 3 * kR, 3 * kR, o), expected, 1e-12);
  // The median over the interior of the layer lies between the two.
  const SurfaceMap m = MeasureSurface(world.store(), 2 * kR, 16 * kR, 2 * kR, 16 * kR, o);
  EXPECT_GE(m.Median(), expected - 1e-12);
  EXPECT_LE(m.Median(), z + kR + 1e-12);
}

TEST(Surface, ClodsInTheAirAreLeftOutWhenOnlyRestingClumpsCount) {
  SpringDashpot model;
  dynamics::World world(BoxOptions(1e-5, Vec3(-1, -1, -0.1), Vec3(1, 1, 1)),
                        SingleMaterialSetup(&model));
  AddLayer(world);
  // A clod flying 0.17 m above the layer, a pair of clods touching each other in the air, and
  // one resting on the layer.
  particles::ClumpSpec flying = SphereSpec(Vec3(4 * kR, 4 * kR, 0.17), kR);
  flying.velocity = Vec3(0, 0, 2.0);
  world.AddClump(flying);
  world.AddClump(SphereSpec(Vec3(12 * kR, 12 * kR, 0.2), kR));
  world.AddClump(SphereSpec(Vec3(12 * kR, 12 * kR, 0.2 + 1.99 * kR), kR));
  world.AddClump(SphereSpec(Vec3(15 * kR, 15 * kR, 0.999 * kR * (1 + std::sqrt(2.0))), kR));
  world.Step();
  const std::vector<char> resting = world.SupportedClumps();
  ASSERT_EQ(resting.size(), 104u);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(resting[i], 1) << "layer clump " << i;
  EXPECT_EQ(resting[100], 0) << "a clod in the air touches nothing";
  EXPECT_EQ(resting[101], 0) << "two clods touching each other in the air are not supported";
  EXPECT_EQ(resting[102], 0);
  EXPECT_EQ(resting[103], 1) << "a clod on the layer rests on the floor through it";

  SurfaceOptions o;
  const double layer_top = world.store().position[44].z() + kR;
  EXPECT_NEAR(SurfaceHeightAt(world.store(), 4 * kR, 4 * kR, o),
              world.store().position[100].z() + kR, 1e-12)
      << "every clump counts by default";
  o.include_clump = resting;
  EXPECT_NEAR(SurfaceHeightAt(world.store(), 4 * kR, 4 * kR, o), layer_top, 1e-12);
  o.include_clump.pop_back();
  EXPECT_THROW(SurfaceHeightAt(world.store(), 4 * kR, 4 * kR, o), InternalError);
}

TEST(Surface, ClodsCarriedByMovingGeometryDoNotRest) {
  // Clods on a rising plate (a lifted roller, say), one of them touching it and one only the
  // other clod, are carried, not supported.
  SpringDashpot model;
  dynamics::World world(BoxOptions(1e-5, Vec3(-1, -1, -0.1), Vec3(1, 1, 1)),
                        SingleMaterialSetup(&model));
  geometry::Geometry plate;
  plate.name = "plate";
  plate.shape = geometry::Shape::Cylinder(0.05, 0.02);  // axis z, top face at z = 0.11
  plate.motion = geometry::Motion(Vec3(0, 0, 0.1));
  plate.motion.AddSegment(0.0, Vec3(0, 0, 0.2));
  world.AddGeometry(plate);
  world.AddGeometry(FloorPlane());
  world.AddClump(SphereSpec(Vec3(0, 0, 0.11 + 0.999 * kR), kR));  // on the plate
  world.AddClump(SphereSpec(Vec3(0, 0, 0.11 + 2.997 * kR), kR));  // on that clod
  world.AddClump(SphereSpec(Vec3(0.3, 0, 0.999 * kR), kR));       // on the floor
  world.Step();
  const std::vector<char> resting = world.SupportedClumps();
  EXPECT_EQ(resting[0], 0);
  EXPECT_EQ(resting[1], 0);
  EXPECT_EQ(resting[2], 1);
}

}  // namespace
}  // namespace seedbed::scenario
