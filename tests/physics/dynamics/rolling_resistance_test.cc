// Rolling resistance as the engine applies it (dynamics/rolling_resistance.h): the constant
// directional torque against the spin, implicit and capped so that it never reverses the spin
// within a step. Against analytic answers: the cap itself, a sphere held on an incline below
// tan(theta) = mu_r without creeping and rolling down at (5/7) g (sin - mu_r cos) above it, and a
// spinning clump that stops at the analytic time and then stays still.
#include "seedbed/dynamics/rolling_resistance.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/fixtures/world_fixtures.h"

namespace seedbed {
namespace {

using testing::BoxOptions;
using testing::FloorPlane;
using testing::SingleMaterialSetup;
using testing::SphereSpec;
using testing::SpringDashpot;

Vec3 Spin(const Quat& q, const Vec3& inv_inertia, const Vec3& l) {
  const Mat3 r = q.toRotationMatrix();
  return r * inv_inertia.cwiseProduct(r.transpose() * l);
}

TEST(RollingResistance, ActsAgainstTheSpinAndIsCappedWhereTheSpinStops) {
  const Quat q = Quat(0.3, -0.5, 0.2, 0.7).normalized();
  const Vec3 inv_inertia(1 / 2e-8, 1 / 3e-8, 1 / 7e-8);  // an asymmetric clump
  const Vec3 l0(2e-9, -1e-9, 3e-9);
  const double dt = 1e-5;
  const Vec3 w0 = Spin(q, inv_inertia, l0);
  const Vec3 u = w0.normalized();

  // Below the cap: L changes by exactly C dt against the spin.
  Vec3 l = l0;
  dynamics::ApplyRollingResistance(1e-7, q, inv_inertia, dt, l);
  EXPECT_NEAR((l - (l0 - 1e-7 * dt * u)).norm(), 0, 1e-15 * l0.norm());

  // Far above it: the spin's component along its direction is stopped, not reversed.
  l = l0;
  dynamics::ApplyRollingResistance(1.0, q, inv_inertia, dt, l);
  const Vec3 w = Spin(q, inv_inertia, l);
  EXPECT_NEAR(w.dot(u), 0, 1e-12 * w0.norm());
  EXPECT_LT(l.norm(), l0.norm());

  // A sphere is stopped exactly.
  l = l0;
  dynamics::ApplyRollingResistance(1.0, q, Vec3::Constant(1 / 3e-8), dt, l);
  EXPECT_LT(l.norm(), 1e-15 * l0.norm());

  // No capacity, or no spin: nothing changes.
  l = l0;
  dynamics::ApplyRollingResistance(0.0, q, inv_inertia, dt, l);
  EXPECT_EQ(l, l0);
  l = Vec3::Zero();
  dynamics::ApplyRollingResistance(1.0, q, inv_inertia, dt, l);
  EXPECT_EQ(l, Vec3::Zero());
}

class RollingIncline : public ::testing::TestWithParam<double> {};

TEST_P(RollingIncline, HoldsBelowTanThetaEqualsMuRWithoutCreepingAndRollsAbove) {
  // A 5 mm sphere on a plane tilted by theta (gravity tilted instead), friction high enough that
  // it never slides. Rolling without slip about the contact point, the weight's torque
  // m g sin(theta) R meets the rolling resistance mu_r m g cos(theta) R: the sphere stays put
  // for tan(theta) < mu_r and rolls down at a = (sin - mu_r cos) g m R^2 / (I + m R^2) above.
  // Applied explicitly, the resistance would flip every step and the held sphere would creep
  // by micrometres in 0.3 s.
  const double mu_r = 0.1, radius = 0.005;
  const double ratio = GetParam();  // tan(theta) / mu_r
  const double theta = std::atan(ratio * mu_r);
  SpringDashpot model;
  model.kn = 5e3;
  model.cn = 0.3;
  model.kt = 4e3;
  model.ct = 0.2;
  model.mu = 0.8;
  model.mu_r = mu_r;
  dynamics::World world(testing::TiltedBoxOptions(1e-5, theta), SingleMaterialSetup(&model));
  world.AddGeometry(FloorPlane());
  particles::ClumpSpec s = SphereSpec(Vec3::Zero(), radius);
  s.position = Vec3(0, 0, radius - s.mass * 9.81 * std::cos(theta) / model.kn);
  world.AddClump(s);
  world.Run(20000);  // settle 0.2 s
  const double x0 = world.store().position[0].x();
  const double v0 = world.store().velocity[0].x();
  world.Run(30000);  // 0.3 s
  const double t = 0.3;
  const double dx = world.store().position[0].x() - x0;
  if (ratio < 1) {
    EXPECT_LT(std::abs(dx), 1e-9) << "must hold without creeping";
    EXPECT_LT(world.store().angular_velocity[0].norm(), 1e-9);
  } else {
    const double inertia = 0.4 * s.mass * radius * radius;
    const double a = 9.81 * (std::sin(theta) - mu_r * std::cos(theta)) * s.mass * radius * radius /
                     (inertia + s.mass * radius * radius);
    const double expected = v0 * t + 0.5 * a * t * t;
    EXPECT_NEAR(dx, expected, 0.01 * expected);
  }
}

INSTANTIATE_TEST_SUITE_P(BelowAndAbove, RollingIncline, ::testing::Values(0.8, 1.25));

TEST(RollingResistance, SpinningClumpStopsAtTheAnalyticTimeAndStaysStill) {
  // A flat three-sphere clump resting on a frictionless floor, spinning about the vertical (a
  // principal axis). Each sphere carries a third of the weight at the arm R_i from the contact
  // point to the centre of mass, so the spin falls at C / I_z, C = mu_r (m g / 3) sum R_i, and
  // stops at t = w0 I_z / C. After that it stays exactly still: an explicit torque would leave it
  // chattering at about C dt / I_z.
  const double mu_r = 0.2, radius = 0.005, w0 = 20;
  SpringDashpot model;
  model.kn = 5e3;
  model.cn = 1.0;
  model.mu_r = mu_r;
  const double dt = 1e-5;
  dynamics::WorldOptions o = BoxOptions(dt, Vec3(-5, -5, -0.1), Vec3(5, 5, 1));
  dynamics::World world(o, SingleMaterialSetup(&model));
  world.AddGeometry(FloorPlane());
  particles::ClumpSpec c;
  c.sphere_centres = {Vec3(-0.006, -0.003, 0), Vec3(0.006, -0.003, 0), Vec3(0, 0.006, 0)};
  c.sphere_radii = {radius, radius, radius};
  c.mass = 3e-3;
  c.inertia = Vec3(3e-8, 3e-8, 5e-8);
  const double load = c.mass * 9.81 / 3;
  c.position = Vec3(0, 0, radius - load / model.kn);
  world.AddClump(c);
  world.Run(5000);  // settle the bounce of the start, 0.05 s
  // Spin it up: set the angular momentum about z directly.
  world.store().angular_momentum[0] = Vec3(0, 0, c.inertia.z() * w0);
  world.store().angular_velocity[0] = Vec3(0, 0, w0);
  double arms = 0;
  for (const Vec3& p : c.sphere_centres) arms += std::hypot(p.x(), p.y(), radius - load / model.kn);
  const double decel = mu_r * load * arms / c.inertia.z();
  const double t_stop = w0 / decel;
  const int half = static_cast<int>(std::lround(0.5 * t_stop / dt));
  world.Run(half);
  EXPECT_NEAR(world.store().angular_velocity[0].z(), w0 - decel * half * dt, 0.01 * w0);
  world.Run(2 * half);  // to 1.5 t_stop
  EXPECT_LT(world.store().angular_velocity[0].norm(), 1e-9 * w0) << "stopped and still";
}

}  // namespace
}  // namespace seedbed
