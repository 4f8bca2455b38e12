// Rigid-body dynamics against analytic answers: free fall, torque-free asymmetric top, a clump
// at rest on a plane, two-sphere impact, friction on an incline.
#include <gtest/gtest.h>

#include <cmath>

#include "seedbed/core/error.h"
#include "seedbed/dynamics/integrator.h"
#include "tests/fixtures/world_fixtures.h"

namespace seedbed {
namespace {

using testing::BoxOptions;
using testing::FloorPlane;
using testing::SingleMaterialSetup;
using testing::SphereSpec;
using testing::SpringDashpot;

TEST(FreeFall, MatchesTheDiscreteAndTheContinuousSolution) {
  SpringDashpot model;
  const double dt = 1e-4;
  dynamics::World world(BoxOptions(dt, Vec3::Constant(-10), Vec3::Constant(10)),
                        SingleMaterialSetup(&model));
  particles::ClumpSpec s = SphereSpec(Vec3(0, 0, 5), 0.005);
  s.velocity = Vec3(0.3, 0, 1.0);
  world.AddClump(s);
  const int n = 10000;
  world.Run(n);
  const double g = -9.81, t = n * dt;
  // Symplectic Euler: v_n = v0 + n g dt, x_n = x0 + n v0 dt + g dt^2 n (n + 1) / 2.
  const double z_discrete = 5 + n * 1.0 * dt + g * dt * dt * n * (n + 1) / 2.0;
  EXPECT_NEAR(world.store().position[0].z(), z_discrete, 1e-12);
  EXPECT_NEAR(world.store().position[0].x(), 0.3 * t, 1e-12);
  EXPECT_NEAR(world.store().velocity[0].z(), 1.0 + g * t, 1e-12);
  // The continuum solution differs by g dt t / 2.
  const double z_exact = 5 + t + 0.5 * g * t * t;
  EXPECT_NEAR(world.store().position[0].z(), z_exact, std::abs(g) * dt * t / 2 * 1.0001);
  EXPECT_DOUBLE_EQ(world.time(), t);
}

TEST(FreeFall, ChangingTheTimeStepMidRunKeepsTheClockAndTheDiscreteSolution) {
  // World::ChangeTimeStep (the probe phase of `compact` runs on its own step): time() goes on
  // from where it was, step() keeps counting, and the state continues the symplectic Euler
  // solution of the first step with the second.
  SpringDashpot model;
  const double dt1 = 1e-4, dt2 = 2.5e-4;
  dynamics::World world(BoxOptions(dt1, Vec3::Constant(-10), Vec3::Constant(10)),
                        SingleMaterialSetup(&model));
  particles::ClumpSpec s = SphereSpec(Vec3(0, 0, 5), 0.005);
  s.velocity = Vec3(0.3, 0, 1.0);
  world.AddClump(s);
  const int n1 = 3000, n2 = 2000;
  world.Run(n1);
  const double t1 = world.time();
  EXPECT_THROW(world.SetTimeStep(dt2), InternalError) << "SetTimeStep is for before the start";
  world.ChangeTimeStep(dt2);
  EXPECT_EQ(world.dt(), dt2);
  EXPECT_NEAR(world.time(), t1, 1e-15);
  EXPECT_EQ(world.step(), n1);
  world.Run(n2);
  EXPECT_EQ(world.step(), n1 + n2);
  EXPECT_NEAR(world.time(), n1 * dt1 + n2 * dt2, 1e-14);
  const double g = -9.81;
  const double v1 = 1.0 + n1 * g * dt1;
  const double z1 = 5 + n1 * 1.0 * dt1 + g * dt1 * dt1 * n1 * (n1 + 1) / 2.0;
  const double z2 = z1 + n2 * v1 * dt2 + g * dt2 * dt2 * n2 * (n2 + 1) / 2.0;
  EXPECT_NEAR(world.store().position[0].z(), z2, 1e-12);
  EXPECT_NEAR(world.store().velocity[0].z(), v1 + n2 * g * dt2, 1e-12);
  EXPECT_NEAR(world.store().position[0].x(), 0.3 * (n1 * dt1 + n2 * dt2), 1e-12);
  EXPECT_THROW(world.ChangeTimeStep(0.0), Error);
}

TEST(AsymmetricTop, ConservesAngularMomentumAndEnergy) {
  // Torque-free rotation near the unstable intermediate axis: the body tumbles, L stays fixed to
  // rounding and the kinetic energy error stays bounded (no drift) with the splitting scheme.
  const Vec3 inertia(1.0, 2.0, 3.0);
  Quat q = Quat::Identity();
  const Vec3 w0(0.01, 2.0, 0.02);
  const Vec3 L = inertia.cwiseProduct(w0);  // body = world at t = 0
  auto energy = [&](const Quat& qq) {
    const Vec3 pi = qq.conjugate() * L;
    return 0.5 * (pi.array().square() / inertia.array()).sum();
  };
  const double e0 = energy(q);
  const double dt = 1e-3;
  double max_err = 0;
  double min_w2 = 1e9;
  for (int i = 0; i < 200000; ++i) {  // 200 s, several flips of the intermediate axis
    dynamics::RotateFree(q, inertia.cwiseInverse(), L, dt);
    max_err = std::max(max_err, std::abs(energy(q) - e0) / e0);
    const Vec3 w = (q.conjugate() * L).cwiseQuotient(inertia);
    min_w2 = std::min(min_w2, w.y());
  }
  EXPECT_LT(max_err, 1e-5) << "energy error bounded at O(dt^2)";
  EXPECT_LT(min_w2, -1.5) << "the body must flip about its intermediate axis";
  // In the world frame L is not updated by the free rotation; check the body-frame magnitude.
  EXPECT_NEAR((q.conjugate() * L).norm(), L.norm(), 1e-12 * L.norm());
}

TEST(AsymmetricTop, WorldAngularMomentumIsConstantThroughTheIntegrator) {
  SpringDashpot model;
  dynamics::WorldOptions o = BoxOptions(1e-3, Vec3::Constant(-10), Vec3::Constant(10));
  o.gravity = Vec3::Zero();
  dynamics::World world(o, SingleMaterialSetup(&model));
  particles::ClumpSpec c;
  c.sphere_centres = {Vec3(-0.01, 0, 0), Vec3(0.01, 0.002, 0)};
  c.sphere_radii = {0.005, 0.006};
  c.mass = 1e-3;
  c.inertia = Vec3(2e-8, 5e-8, 6e-8);
  c.angular_velocity = Vec3(1.0, 30.0, 0.5);
  c.orientation = Quat(Eigen::AngleAxisd(0.4, Vec3(1, 1, 0).normalized()));
  world.AddClump(c);
  const Vec3 L0 = world.store().angular_momentum[0];
  const double e0 = world.ComputeEnergies().kinetic_rotational;
  world.Run(20000);
  EXPECT_NEAR((world.store().angular_momentum[0] - L0).norm(), 0, 1e-15 * L0.norm());
  EXPECT_NEAR(world.ComputeEnergies().kinetic_rotational, e0, 1e-5 * e0);
}

TEST(RestingClump, ContactForceEqualsWeight) {
  SpringDashpot model;
  model.kn = 2e3;
  model.cn = 0.5;  // well damped
  model.kt = 1e3;
  model.ct = 0.3;
  model.mu = 0.5;
  dynamics::World world(BoxOptions(2e-5, Vec3(-1, -1, -0.1), Vec3(1, 1, 1)),
                        SingleMaterialSetup(&model));
  world.AddGeometry(FloorPlane());
  particles::ClumpSpec c;
  c.sphere_centres = {Vec3(-0.006, -0.002, 0), Vec3(0.006, -0.002, 0), Vec3(0, 0.004, 0)};
  c.sphere_radii = {0.005, 0.005, 0.005};
  c.mass = 2e-3;
  c.inertia = Vec3(2e-8, 3e-8, 4e-8);
  c.position = Vec3(0, 0, 0.006);
  c.orientation = Quat(Eigen::AngleAxisd(0.2, Vec3::UnitZ()));
  world.AddClump(c);
  world.Run(100000);  // 2 s
  // The sensor reports the force on the floor: the weight of the clump, downwards.
  const auto& w = world.geometries()[0].wrench;
  EXPECT_NEAR(w.force.z(), -2e-3 * 9.81, 1e-6 * 2e-3 * 9.81);
  EXPECT_NEAR(w.force.x(), 0, 1e-9);
  EXPECT_EQ(w.contacts, 3);
  EXPECT_LT(world.store().velocity[0].norm(), 1e-7);

  // A larger step from here on leaves the resting clump at rest and its contacts (with their
  // tangential springs) as they were: the history holds lengths, not steps.
  const Vec3 x_rest = world.store().position[0];
  world.ChangeTimeStep(5e-5);
  world.Run(20000);  // 1 s more
  EXPECT_NEAR(w.force.z(), -2e-3 * 9.81, 1e-6 * 2e-3 * 9.81);
  EXPECT_EQ(w.contacts, 3);
  EXPECT_LT((world.store().position[0] - x_rest).norm(), 1e-9);
  EXPECT_LT(world.store().velocity[0].norm(), 1e-7);
}

TEST(LinearImpact, RestitutionAndContactTimeMatchTheOscillator) {
  // Two equal spheres, head on, linear spring-dashpot: e = exp(-zeta pi / sqrt(1 - zeta^2)),
  // t_c = pi / omega_d with omega_d = omega_0 sqrt(1 - zeta^2), omega_0 = sqrt(k / m*).
  SpringDashpot model;
  model.kn = 5e3;
  const double r = 0.005, rho = 2600;
  const double m = rho * 4.0 / 3.0 * kPi * r * r * r, m_eff = m / 2;
  const double e_target = 0.6;
  const double ln_e = std::log(e_target);
  const double zeta = -ln_e / std::sqrt(ln_e * ln_e + kPi * kPi);
  model.cn = 2 * zeta * std::sqrt(model.kn * m_eff);
  model.tensile = true;  // the ideal oscillator: no clamp of the force at zero
  const double w0 = std::sqrt(model.kn / m_eff);
  const double tc = kPi / (w0 * std::sqrt(1 - zeta * zeta));
  const double dt = tc / 2000;
  dynamics::WorldOptions o = BoxOptions(dt, Vec3::Constant(-1), Vec3::Constant(1));
  o.gravity = Vec3::Zero();
  dynamics::World world(o, SingleMaterialSetup(&model));
  particles::ClumpSpec a = SphereSpec(Vec3(-r - 1e-5, 0, 0), r);
  particles::ClumpSpec b = SphereSpec(Vec3(r + 1e-5, 0, 0), r);
  a.velocity = Vec3(0.5, 0, 0);
  b.velocity = Vec3(-0.5, 0, 0);
  world.AddClump(a);
  world.AddClump(b);
  double t_start = -1, t_end = -1;
  for (int i = 0; i < 20000 && t_end < 0; ++i) {
    world.Step();
    const bool touching = world.last_stats().sphere_contacts > 0;
    if (touching && t_start < 0) t_start = world.time() - dt;
    if (!touching && t_start >= 0) t_end = world.time() - dt;
  }
  ASSERT_GT(t_end, 0);
  const double v_rel_after = world.store().velocity[1].x() - world.store().velocity[0].x();
  EXPECT_NEAR(v_rel_after / 1.0, e_target, 0.005 * e_target);
  EXPECT_NEAR(t_end - t_start, tc, 0.005 * tc);
  // Momentum is conserved exactly by the pairwise forces.
  EXPECT_NEAR(world.store().velocity[0].x() + world.store().velocity[1].x(), 0, 1e-15);
}

class Incline : public ::testing::TestWithParam<double> {};

TEST_P(Incline, HoldsBelowTheFrictionAngleAndSlidesAbove) {
  // A flat three-sphere clump on a plane tilted by theta (gravity tilted instead of the plane):
  // it stays put for tan(theta) < mu and accelerates at g (sin - mu cos) above.
  const double mu = 0.4;
  const double ratio = GetParam();  // tan(theta) / mu
  const double theta = std::atan(ratio * mu);
  SpringDashpot model;
  model.kn = 5e3;
  model.cn = 1.0;
  model.kt = 4e3;
  model.ct = 0.5;
  model.mu = mu;
  dynamics::World world(testing::TiltedBoxOptions(1e-5, theta), SingleMaterialSetup(&model));
  world.AddGeometry(FloorPlane());
  particles::ClumpSpec c;
  c.sphere_centres = {Vec3(-0.006, -0.003, 0), Vec3(0.006, -0.003, 0), Vec3(0, 0.006, 0)};
  c.sphere_radii = {0.005, 0.005, 0.005};
  c.mass = 3e-3;
  c.inertia = Vec3(3e-8, 3e-8, 5e-8);
  c.position = Vec3(0, 0, 0.005 - 3e-3 * 9.81 * std::cos(theta) / 3 / 5e3);
  world.AddClump(c);
  world.Run(20000);  // settle 0.2 s
  const double x0 = world.store().position[0].x();
  const double v0 = world.store().velocity[0].x();
  world.Run(30000);  // 0.3 s
  const double t = 0.3;
  const double dx = world.store().position[0].x() - x0;
  if (ratio < 1) {
    EXPECT_LT(std::abs(dx), 1e-6) << "must stick";
  } else {
    const double a = 9.81 * (std::sin(theta) - mu * std::cos(theta));
    EXPECT_NEAR(dx, v0 * t + 0.5 * a * t * t, 0.01 * (v0 * t + 0.5 * a * t * t));
  }
}

INSTANTIATE_TEST_SUITE_P(BelowAndAbove, Incline, ::testing::Values(0.8, 1.25));

}  // namespace
}  // namespace seedbed
