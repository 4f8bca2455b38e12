// The periodic seam: contacts across it behave exactly as anywhere else.
#include <gtest/gtest.h>

#include <cmath>

#include "tests/fixtures/world_fixtures.h"

namespace seedbed {
namespace {

using testing::SpringDashpot;

// Head-on collision along the periodic axis y, centred at `y_contact`.
Vec3 CollisionAlongY(double y_contact, int* max_contacts) {
  SpringDashpot model;
  model.kn = 3e3;
  model.cn = 0.05;
  dynamics::WorldOptions o = testing::BoxOptions(1e-5, Vec3(-0.1, 0, -0.1), Vec3(0.1, 0.1, 0.1));
  o.gravity = Vec3::Zero();
  o.periodic = {1, 0.0, 0.1};
  dynamics::World world(o, testing::SingleMaterialSetup(&model));
  const double r = 0.005;
  particles::ClumpSpec a = testing::SphereSpec(Vec3(0, y_contact - r - 1e-4, 0), r);
  particles::ClumpSpec b = testing::SphereSpec(Vec3(0, y_contact + r + 1e-4, 0), r);
  a.velocity = Vec3(0, 0.3, 0);
  b.velocity = Vec3(0, -0.1, 0);
  world.AddClump(a);
  world.AddClump(b);
  *max_contacts = 0;
  for (int i = 0; i < 3000; ++i) {
    world.Step();
    *max_contacts =
        std::max<int>(*max_contacts, static_cast<int>(world.last_stats().sphere_contacts));
  }
  const auto& s = world.store();
  return Vec3(s.velocity[0].y(), s.velocity[1].y(),
              s.mass[0] * s.velocity[0].y() + s.mass[1] * s.velocity[1].y());
}

TEST(PeriodicSeam, CollisionAcrossTheSeamEqualsOneInside) {
  int inside_contacts = 0, seam_contacts = 0;
  const Vec3 inside = CollisionAlongY(0.05, &inside_contacts);
  const Vec3 seam = CollisionAlongY(0.0, &seam_contacts);  // one sphere on each side
  EXPECT_EQ(inside_contacts, 1);
  EXPECT_EQ(seam_contacts, 1);
  EXPECT_NEAR(seam.x(), inside.x(), 1e-12);
  EXPECT_NEAR(seam.y(), inside.y(), 1e-12);
  EXPECT_LT(inside.x(), 0.3) << "the collision happened";
  // Momentum is conserved across the seam.
  const double m = 2600 * 4.0 / 3.0 * kPi * 0.005 * 0.005 * 0.005;
  EXPECT_NEAR(seam.z(), m * 0.2, 1e-15);
}

TEST(PeriodicSeam, ClumpOnTheSeamRestsAndSlidesAcrossWithItsContacts) {
  SpringDashpot model;
  model.kn = 2e3;
  model.cn = 0.5;
  model.kt = 1e3;
  model.ct = 0.3;
  model.mu = 0.5;
  dynamics::WorldOptions o = testing::BoxOptions(2e-5, Vec3(-0.1, 0, -0.05), Vec3(0.1, 0.08, 0.1));
  o.periodic = {1, 0.0, 0.08};
  dynamics::World world(o, testing::SingleMaterialSetup(&model));
  world.AddGeometry(testing::FloorPlane());
  // A second clump sits in the pocket of the first, so that they share three contacts that must
  // survive the seam.
  particles::ClumpSpec c;
  const double d = 0.0055;  // an equilateral trefoil, spanning the seam in y
  c.sphere_centres = {Vec3(0, d, 0), Vec3(-d * std::sqrt(0.75), -0.5 * d, 0),
                      Vec3(d * std::sqrt(0.75), -0.5 * d, 0)};
  c.sphere_radii = {0.005, 0.005, 0.005};
  c.mass = 2e-3;
  c.inertia = Vec3(3e-8, 3e-8, 5e-8);
  c.position = Vec3(0, 0.0795, 0.005);
  world.AddClump(c);
  particles::ClumpSpec top = testing::SphereSpec(Vec3(0, 0.0795, 0.0158), 0.007);
  world.AddClump(top);
  world.Run(50000);  // 1 s: settle
  const auto& w = world.geometries()[0].wrench;
  const double weight = (2e-3 + world.store().mass[1]) * 9.81;
  EXPECT_NEAR(-w.force.z(), weight, 1e-6 * weight);
  EXPECT_EQ(w.contacts, 3);
  EXPECT_EQ(world.last_stats().sphere_contacts, 3);
  // Drive both along y: the pair slides across the seam; the clump-clump contacts are never lost.
  Vec3 p0 = world.store().position[0];
  for (int i = 0; i < 20000; ++i) {
    world.store().velocity[0].y() = 0.5;
    world.store().velocity[1].y() = 0.5;
    world.Step();
    ASSERT_EQ(world.last_stats().sphere_contacts, 3) << "step " << i;
  }
  // Two and a half periods (floor friction takes a little of each step's imposed speed).
  EXPECT_NEAR(world.store().position[0].y() - p0.y(), 0.5 * 20000 * 2e-5, 1e-3 * 0.2);
  EXPECT_GT(world.neighbor_list().num_builds(), 10);
}

}  // namespace
}  // namespace seedbed
