// Helpers shared by the contact-model tests (unit and physics tiers): the paper's materials and a
// table built from a YAML pair entry.
#pragma once

#include <string>

#include "seedbed/contact/interaction_table.h"
#include "seedbed/core/config.h"

namespace seedbed::contact::testing {

// Soil and roller steel, SPEC section 2.
inline const char* const kMaterials = R"(
materials:
  soil:  {density: 2600, shear_modulus: 1.0e6, poisson_ratio: 0.28}
  steel: {density: 7850, youngs_modulus: 2.0e11, poisson_ratio: 0.3}
)";

// `pairs` is the YAML list below contact.pairs, e.g.
//   "- {materials: [soil, soil], model: eepa}"
inline std::string ContactYaml(const std::string& pairs) {
  std::string indented;
  std::size_t start = 0;
  while (start < pairs.size()) {
    std::size_t end = pairs.find('\n', start);
    if (end == std::string::npos) end = pairs.size();
    indented += "    " + pairs.substr(start, end - start) + "\n";
    start = end + 1;
  }
  return std::string(kMaterials) + "contact:\n  pairs:\n" + indented;
}

inline InteractionTable Table(const std::string& pairs) {
  return InteractionTable::FromConfig(Config::FromString(ContactYaml(pairs), {}, "test.yaml"));
}

// A touching contact of two soil spheres along z with the given history buffer.
inline ContactState SphereContact(double overlap, double* history, double ra = 0.005,
                                  double rb = 0.005) {
  ContactState c{};
  c.overlap = overlap;
  c.normal = Vec3::UnitZ();
  c.v_rel = Vec3::Zero();
  c.omega_a = Vec3::Zero();
  c.omega_b = Vec3::Zero();
  c.radius_a = ra;
  c.radius_b = rb;
  c.arm_a = ra - overlap / 2;
  c.arm_b = rb - overlap / 2;
  c.r_eff = ra * rb / (ra + rb);
  const double ma = 2600 * 4.0 / 3.0 * kPi * ra * ra * ra;
  const double mb = 2600 * 4.0 / 3.0 * kPi * rb * rb * rb;
  c.m_eff = ma * mb / (ma + mb);
  c.dt = 1e-5;
  c.history = history;
  return c;
}

inline ContactResult EvaluateOne(const ContactModel& model, const ContactState& c) {
  ContactResult r{};
  model.Evaluate({&c, 1}, {&r, 1});
  return r;
}

}  // namespace seedbed::contact::testing
