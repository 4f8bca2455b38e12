// Energy balance of whole worlds: the contact models' stored elastic energy
// (ContactModel::StoredEnergy) against the energy the contacts take up, which the World measures
// independently from the kinetic and potential energies and the geometry work.
//   elastic Hertz-Mindlin drop: nothing is dissipated at any instant of the bounce;
//   damped drops (Hertz-Mindlin, linear, EEPA): dissipation never decreases, and the contact of
//   the resting sphere stores the analytic spring energy under its weight (Hertz 2/5 F delta,
//   linear F^2 / 2k).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include "seedbed/core/config.h"
#include "seedbed/scenario/scene.h"
#include "tests/unit/io/temp_dir.h"

namespace seedbed {
namespace {

struct Trace {
  double max_abs_dissipated_during_contact = 0;  // [J]
  double min_dissipation_increment = 0;          // most negative step-to-step change [J]
  double max_stored = 0;                         // [J]
  double max_abs_dissipated_in_flight = 0;       // after the first contact, out of contact [J]
  double initial_mechanical = 0;
  dynamics::Energies last;
};

// One sphere of radius 6 mm dropped from 5 mm above a steel floor.
Trace Drop(const io::testing::TempDir& dir, const std::string& pair, double seconds,
           double rotation = 0) {
  const std::string csv = dir.File("sphere.csv");
  std::ofstream(csv) << "x_m,y_m,z_m,radius_m\n0.05,0.05,0.011,0.006\n";
  const std::string yaml = R"(
seed: 1
domain: {min: [0, 0, -0.01], max: [0.1, 0.1, 0.1]}
gravity: [0, 0, -9.81]
time_step: {steps_per_contact: 100}
materials:
  soil: {density: 2600, shear_modulus: 1.0e6, poisson_ratio: 0.28}
  steel: {density: 7850, youngs_modulus: 2.0e11, poisson_ratio: 0.3}
contact:
  pairs:
    - {materials: [soil, soil], model: hertz_mindlin, restitution: 0.5, friction: 0.3}
    - )" + pair + R"(
particles:
  material: soil
  import: {file: )" + csv + R"(}
geometry:
  - {name: floor, type: plane, point: [0, 0, 0], normal: [0, 0, 1], material: steel}
)";
  auto scene = scenario::Scene::FromConfig(Config::FromString(yaml, {}, "energy.yaml"));
  dynamics::World& world = scene->world();
  if (rotation != 0) {
    // Spin about x so that the tangential spring is loaded on impact.
    particles::ParticleStore& store = world.store();
    store.angular_momentum[0] = Vec3(rotation, 0, 0);
    store.angular_velocity[0] = store.angular_momentum[0].cwiseProduct(store.inv_inertia[0]);
  }
  Trace t;
  const int steps = static_cast<int>(seconds / world.options().dt);
  double previous = 0;
  for (int i = 0; i < steps; ++i) {
    world.Run(1);
    const dynamics::Energies e = world.ComputeEnergies();
    if (i == 0) t.initial_mechanical = e.Mechanical() + e.contact_absorbed - e.geometry_work;
    EXPECT_FALSE(std::isnan(e.dissipated)) << pair;
    if (e.contact_stored > 0) {
      t.max_abs_dissipated_during_contact =
          std::max(t.max_abs_dissipated_during_contact, std::abs(e.dissipated));
    }
    if (e.contact_stored == 0 && t.max_stored > 0) {
      t.max_abs_dissipated_in_flight =
          std::max(t.max_abs_dissipated_in_flight, std::abs(e.dissipated));
    }
    t.min_dissipation_increment = std::min(t.min_dissipation_increment, e.dissipated - previous);
    t.max_stored = std::max(t.max_stored, e.contact_stored);
    previous = e.dissipated;
    t.last = e;
  }
  return t;
}

TEST(EnergyBalance, ElasticHertzBounceStoresWhatItTakesUp) {
  io::testing::TempDir dir;
  const Trace t = Drop(dir,
                       "{materials: [soil, steel], model: hertz_mindlin, restitution: 1, "
                       "friction: 0}",
                       0.08);
  // Impact kinetic energy m g h = 2.35e-3 kg * 9.81 * 0.005 m = 1.15e-4 J, nearly all of it
  // stored at the deepest point of each bounce.
  EXPECT_GT(t.max_stored, 1e-4);
  // Symplectic Euler puts the velocity half a step after the position, so within a contact the
  // measured mechanical energy oscillates by about (omega dt / 2) of the stored energy
  // (omega = pi / t_c, 100 steps per contact: 1.6 %); between bounces nothing may be lost.
  EXPECT_LT(t.max_abs_dissipated_during_contact, 0.02 * t.max_stored);
  EXPECT_LT(t.max_abs_dissipated_in_flight, 1e-3 * t.max_stored);
  std::printf(
      "elastic drop: max stored %.4g J, max |dissipated| in contact %.3g J, in flight "
      "%.3g J\n",
      t.max_stored, t.max_abs_dissipated_during_contact, t.max_abs_dissipated_in_flight);
}

struct DampedCase {
  const char* name;
  std::string pair;
  // Elastic energy of the sphere resting under its weight F = m g [J], 0 if not analytic.
  double (*resting_energy)(double force);
};

constexpr double kRadius = 0.006;

double HertzResting(double force) {
  const double e_soil = 2 * 1.0e6 * 1.28;
  const double e_star = 1 / ((1 - 0.28 * 0.28) / e_soil + (1 - 0.3 * 0.3) / 2.0e11);
  const double delta = std::pow(3 * force / (4 * e_star * std::sqrt(kRadius)), 2.0 / 3.0);
  return 0.4 * force * delta;
}
double LinearResting(double force) { return force * force / (2 * 2000); }

class DampedDrop : public ::testing::TestWithParam<DampedCase> {};

TEST_P(DampedDrop, DissipationGrowsAndTheRestingContactStoresItsSpringEnergy) {
  const DampedCase& c = GetParam();
  io::testing::TempDir dir;
  const Trace t = Drop(dir, c.pair, 0.6, /*rotation=*/2e-7);
  // Dissipation can only grow, up to the integrator's in-contact energy oscillation (see above).
  EXPECT_GT(t.min_dissipation_increment, -0.02 * t.max_stored) << c.name;
  const dynamics::Energies& e = t.last;
  const double lost = t.initial_mechanical - e.Mechanical();
  EXPECT_LT(e.kinetic_translational + e.kinetic_rotational, 1e-6 * lost) << "must be at rest";
  EXPECT_GT(e.dissipated, 0.5 * lost) << c.name;
  EXPECT_GT(e.contact_stored, 0) << c.name;
  const double mass = 2600 * 4.0 / 3.0 * kPi * kRadius * kRadius * kRadius;
  if (c.resting_energy != nullptr) {
    const double expected = c.resting_energy(mass * 9.81);
    EXPECT_NEAR(e.contact_stored / expected, 1.0, 1e-3) << c.name;
  }
  std::printf("%s: lost %.4g J, dissipated %.4g J, stored at rest %.4g J\n", c.name, lost,
              e.dissipated, e.contact_stored);
}

INSTANTIATE_TEST_SUITE_P(
    Models, DampedDrop,
    ::testing::Values(
        DampedCase{"HertzMindlin",
                   "{materials: [soil, steel], model: hertz_mindlin, restitution: 0.5, "
                   "friction: 0.3}",
                   &HertzResting},
        DampedCase{"Linear",
                   "{materials: [soil, steel], model: linear, restitution: 0.5, friction: 0.3, "
                   "params: {normal_stiffness: 2000}}",
                   &LinearResting},
        DampedCase{"Eepa",
                   "{materials: [soil, steel], model: eepa, restitution: 0.5, friction: 0.3}",
                   nullptr}),
    [](const ::testing::TestParamInfo<DampedCase>& p) { return std::string(p.param.name); });

}  // namespace
}  // namespace seedbed
