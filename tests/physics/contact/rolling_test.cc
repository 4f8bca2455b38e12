// Rolling friction (constant directional torque, plugins/granular/rolling_kernel.h, applied as
// the engine does, dynamics/rolling_resistance.h): a sphere
// rolling without slip on a plane under gravity stops after the analytic distance. With the torque
// mu_r m g R and rolling without slip, the deceleration is
//   a = mu_r g R * m R / (I + m R^2)     (= mu_r g / 1.4 for a solid sphere),
// so the sphere stops after v0^2 / (2 a). A small rigid-body integration: translation and spin of
// the sphere, the contact with the plane through the hertz_mindlin model (whose tangential spring
// keeps it from slipping).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "seedbed/dynamics/rolling_resistance.h"
#include "tests/unit/contact/contact_fixture.h"

namespace seedbed::contact {
namespace {

struct Roll {
  double distance;  // [m] travelled until the centre stops
  double time;      // [s]
  double max_slip;  // largest |contact-point velocity| while rolling [m/s]
};

// Rolls until the sphere stops or `max_time` [s] has passed.
Roll RollToStop(const ContactModel& model, double radius, double density, double stiffness_e_star,
                double v0, double max_time) {
  const double g = 9.81;
  const double m = density * 4.0 / 3.0 * kPi * std::pow(radius, 3);
  const double inertia = 0.4 * m * radius * radius;
  // Start at the static overlap under the weight, rolling without slip along x.
  const double k = 4.0 / 3.0 * stiffness_e_star * std::sqrt(radius);
  const double overlap0 = std::pow(m * g / k, 2.0 / 3.0);
  Vec3 x(0, 0, radius - overlap0), v(v0, 0, 0), w(0, v0 / (radius - overlap0), 0);
  // Time step: 1/50 of the period of the normal oscillation about the static overlap.
  const double k_lin = 1.5 * k * std::sqrt(overlap0);
  const double dt = 2 * kPi * std::sqrt(m / k_lin) / 50;
  std::vector<double> history(static_cast<std::size_t>(model.HistorySize()), 0.0);
  Roll out{0, 0, 0};
  while (out.time < max_time) {
    const double overlap = radius - x.z();
    ContactState c{};
    c.overlap = overlap;
    c.normal = -Vec3::UnitZ();  // from the sphere (a) to the plane (b)
    const Vec3 point(x.x(), x.y(), 0);
    const Vec3 arm = point - x;
    c.v_rel = -(v + w.cross(arm));
    c.omega_a = w;
    c.omega_b = Vec3::Zero();
    c.arm_a = arm.norm();
    c.arm_b = 0;
    c.radius_a = radius;
    c.radius_b = 0;
    c.r_eff = radius;
    c.m_eff = m;
    c.dt = dt;
    c.history = history.data();
    const ContactResult r = testing::EvaluateOne(model, c);
    const Vec3 force_on_sphere = -r.force + Vec3(0, 0, -m * g);
    const Vec3 torque = arm.cross(-r.force) + r.torque_a;  // then the rolling resistance
    if (out.time > 100 * dt) out.max_slip = std::max(out.max_slip, c.v_rel.norm());
    v += force_on_sphere / m * dt;
    Vec3 l = inertia * w + torque * dt;
    dynamics::ApplyRollingResistance(r.rolling_a, Quat::Identity(), Vec3::Constant(1 / inertia), dt,
                                     l);
    w = l / inertia;
    x += v * dt;
    out.time += dt;
    if (v.x() <= 0) break;
  }
  out.distance = x.x();
  return out;
}

TEST(RollingFriction, SphereRollingOnAPlaneStopsAtTheAnalyticDistance) {
  // A stiff 10 mm sphere (E = 1 GPa) on steel: the overlap is 5e-5 R, so R is the lever arm.
  const std::string yaml = std::string(testing::kMaterials) +
                           "  rock: {density: 2600, youngs_modulus: 1.0e9, poisson_ratio: 0.3}\n"
                           "  slab: {density: 7850, youngs_modulus: 2.0e11, poisson_ratio: 0.3}\n"
                           "contact:\n  pairs:\n"
                           "    - {materials: [rock, steel], model: hertz_mindlin, "
                           "restitution: 0.5, friction: 0.5, rolling_friction: 0.1}\n"
                           "    - {materials: [rock, slab], model: hertz_mindlin, "
                           "restitution: 0.5, friction: 0.5, rolling_friction: 0}\n";
  const InteractionTable t = InteractionTable::FromConfig(Config::FromString(yaml));
  const int rock = t.MaterialIndex("rock");
  const double e_star = 1.0 / ((1 - 0.09) / 1.0e9 + (1 - 0.09) / 2.0e11);
  const double radius = 0.005, v0 = 0.05, mu_r = 0.1, g = 9.81;
  const double m = 2600 * 4.0 / 3.0 * kPi * std::pow(radius, 3);
  const double inertia = 0.4 * m * radius * radius;
  const double a = mu_r * g * radius * m * radius / (inertia + m * radius * radius);
  const double expected = v0 * v0 / (2 * a);
  const Roll roll =
      RollToStop(t.Require(rock, t.MaterialIndex("steel")), radius, 2600, e_star, v0, 10 * v0 / a);
  std::printf("rolling friction: stopped after %.6g m in %.4g s, analytic %.6g m (%+.3f %%)\n",
              roll.distance, roll.time, expected, 100 * (roll.distance / expected - 1));
  EXPECT_NEAR(roll.distance / expected, 1.0, 0.01);
  EXPECT_NEAR(roll.time / (v0 / a), 1.0, 0.01);
  EXPECT_LT(roll.max_slip, 1e-3 * v0);  // it rolled, it did not slide

  // Without rolling friction the same sphere is still rolling at its initial speed.
  const Roll free =
      RollToStop(t.Require(rock, t.MaterialIndex("slab")), radius, 2600, e_star, v0, 2 * v0 / a);
  EXPECT_GT(free.distance, 3.9 * expected);
}

}  // namespace
}  // namespace seedbed::contact
