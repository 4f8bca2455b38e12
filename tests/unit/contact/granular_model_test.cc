// The composed models (plugins/granular): pair swap, evaluation on ceres::Jet, slot compatibility
// and parameter validation of each built-in model.
#include "plugins/granular/granular_model.h"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "tests/unit/contact/contact_fixture.h"

namespace seedbed::contact {
namespace {

using testing::EvaluateOne;
using testing::SphereContact;
using testing::Table;

std::string PairYaml(const std::string& model, const std::string& extra = "") {
  return "- {materials: [soil, soil], model: " + model + extra + "}";
}

std::string DefaultParams(const std::string& model) {
  return model == "linear" ? ", params: {normal_stiffness: 1.0e4}" : "";
}

void ExpectNear(const Vec3& actual, const Vec3& expected, double scale) {
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(actual[k], expected[k], 1e-12 * scale + 1e-300);
}

TEST(GranularModel, PairSwapGivesEqualAndOppositeForcesAndSwappedHistory) {
  for (const std::string model : {"eepa", "hertz_mindlin", "linear"}) {
    SCOPED_TRACE(model);
    const InteractionTable table = Table(PairYaml(model, DefaultParams(model)));
    const ContactModel& m = table.Require(0, 0);
    std::vector<double> h_ab(static_cast<std::size_t>(m.HistorySize())), h_ba(h_ab.size());
    std::vector<std::string> branches;
    for (int step = 0; step < 600; ++step) {
      const double t = step / 600.0;
      // Loads, unloads into adhesion, reloads, with a tilting normal, sliding and spins.
      const double overlap = 1.05e-4 + 1e-4 * std::sin(11 * t);
      ContactState ab = SphereContact(overlap, h_ab.data(), 0.005, 0.003);
      ab.normal = Vec3(std::sin(0.4 * t), 0.2 * std::sin(t), std::cos(0.4 * t)).normalized();
      ab.v_rel = Vec3(0.2 * std::cos(9 * t), -0.05 * std::sin(4 * t), 2e-3 * std::sin(3 * t));
      ab.omega_a = Vec3(3 * std::sin(t), 1, -2);
      ab.omega_b = Vec3(-1, 2 * std::cos(5 * t), 0.5);
      ContactState ba = ab;
      ba.history = h_ba.data();
      ba.normal = -ab.normal;
      ba.v_rel = -ab.v_rel;
      std::swap(ba.omega_a, ba.omega_b);
      std::swap(ba.arm_a, ba.arm_b);
      std::swap(ba.radius_a, ba.radius_b);

      const ContactResult r_ab = EvaluateOne(m, ab);
      const ContactResult r_ba = EvaluateOne(m, ba);
      const double scale = r_ab.force.norm() + 1e-9;
      ExpectNear(r_ba.force, -r_ab.force, scale);
      ExpectNear(r_ba.torque_a, r_ab.torque_b, scale * 0.005);
      ExpectNear(r_ba.torque_b, r_ab.torque_a, scale * 0.005);
      EXPECT_NEAR(r_ba.rolling_a, r_ab.rolling_b, 1e-9 * std::abs(r_ab.rolling_b));
      EXPECT_NEAR(r_ba.rolling_b, r_ab.rolling_a, 1e-9 * std::abs(r_ab.rolling_a));
      EXPECT_EQ(r_ba.branch, r_ab.branch);
      if (!m.BranchNames().empty()) branches.emplace_back(m.BranchNames()[r_ab.branch]);
      int offset = 0;
      for (const HistorySlot& slot : m.HistorySlots()) {
        for (int k = offset; k < offset + slot.size; ++k) {
          const double expected = slot.on_swap == SwapRule::kKeep ? h_ab[k] : -h_ab[k];
          EXPECT_NEAR(h_ba[k], expected, 1e-12 * std::abs(h_ab[k]) + 1e-300) << slot.name;
        }
        offset += slot.size;
      }
    }
    if (model == "eepa") {  // the sequence went through every branch
      for (const char* b : {"loading", "unloading", "adhesive"}) {
        EXPECT_NE(std::find(branches.begin(), branches.end(), b), branches.end()) << b;
      }
    }
  }
}

using Jet = ceres::Jet<double, 2>;

// Loads to 0.2 mm while shearing, then moves to `final_overlap`; returns the last force.
template <class T>
kernel::Vec3T<T> RunSequence(const kernel::GranularParams<T>& p, const T& final_overlap) {
  std::vector<T> h(static_cast<std::size_t>(p.history_size), T(0));
  kernel::ContactInput<T> c;
  c.radius_a = T(0.005);
  c.radius_b = T(0.004);
  c.r_eff = T(0.005 * 0.004 / 0.009);
  c.arm_a = T(0.005);
  c.arm_b = T(0.004);
  c.m_eff = T(4e-4);
  c.dt = T(1e-5);
  c.omega_a = kernel::Vec3T<T>(T(1), T(0), T(0));
  for (int i = 1; i <= 20; ++i) {
    c.overlap = T(2e-4 * i / 20);
    c.v_rel = kernel::Vec3T<T>(T(1e-2), T(0), T(-1e-3));
    kernel::EvaluateGranular(p, c, h.data());
  }
  c.overlap = final_overlap;
  c.v_rel = kernel::Vec3T<T>(T(5e-3), T(1e-3), T(2e-3));
  return kernel::EvaluateGranular(p, c, h.data()).force;
}

TEST(GranularKernel, JetGivesTheDoubleValueAndTheDerivative) {
  const InteractionTable table = Table(PairYaml("eepa"));
  const auto& model = dynamic_cast<const GranularModel&>(table.Require(0, 0));
  const kernel::GranularParams<double>& pd = model.Params();
  for (const double final_overlap : {2.3e-4, 1.7e-4, 1.0e-4}) {  // loading, unloading, adhesive
    SCOPED_TRACE(final_overlap);
    kernel::GranularParams<Jet> pj = kernel::ConvertParams<Jet>(pd);
    pj.eepa.surface_energy.v[1] = 1;  // d/d(dgamma)
    const kernel::Vec3T<Jet> fj = RunSequence(pj, Jet(final_overlap, 0));
    const Vec3 fd = RunSequence(pd, final_overlap);

    const double h_delta = 1e-10;
    const Vec3 dfd_delta =
        (RunSequence(pd, final_overlap + h_delta) - RunSequence(pd, final_overlap - h_delta)) /
        (2 * h_delta);
    kernel::GranularParams<double> plus = pd, minus = pd;
    plus.eepa.surface_energy += 1e-3;
    minus.eepa.surface_energy -= 1e-3;
    const Vec3 dfd_gamma =
        (RunSequence(plus, final_overlap) - RunSequence(minus, final_overlap)) / 2e-3;
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(fj[k].a, fd[k], 1e-13 * fd.norm());
      EXPECT_NEAR(fj[k].v[0], dfd_delta[k], 1e-5 * dfd_delta.norm() + 1e-9);
      EXPECT_NEAR(fj[k].v[1], dfd_gamma[k], 1e-5 * dfd_gamma.norm() + 1e-12);
    }
    EXPECT_GT(dfd_delta.norm(), 0);
  }
}

TEST(GranularKernel, TangentialSpringSlidesExactlyAtTheCoulombLimit) {
  const kernel::Vec3T<double> n = Vec3::UnitZ(), v = Vec3::UnitX() * 1e-3;
  double spring[3] = {0, 0, 0};
  const double k = 1000, dt = 1e-2, limit = 0.5;  // 1e-5 m per step -> 0.01 N per step
  for (int step = 1; step <= 80; ++step) {
    const auto r = kernel::IncrementalSpring<double>(n, v, dt, k, 0.0, limit, spring);
    const double elastic = 0.01 * step;
    EXPECT_NEAR(-r.force.x(), std::min(elastic, limit), 1e-12) << step;
    EXPECT_EQ(r.sliding, elastic >= limit - 1e-12) << step;
  }
  // Reversing sticks at once: the spring unloads from the limit.
  const auto back = kernel::IncrementalSpring<double>(n, -v, dt, k, 0.0, limit, spring);
  EXPECT_FALSE(back.sliding);
  EXPECT_NEAR(-back.force.x(), limit - 0.01, 1e-12);
  // The damper adds to a sticking spring but the total stays within the limit.
  const auto damped =
      kernel::IncrementalSpring<double>(n, 0.1 * v, dt, k, 400.0, limit, spring);  // 0.491 + 0.04
  EXPECT_NEAR(damped.force.norm(), limit, 1e-12);
  EXPECT_FALSE(damped.sliding);
}

TEST(GranularKernel, StoredSpringRotatesIntoTheNewTangentPlane) {
  double spring[3] = {0.3, 0, 0};
  const double angle = 0.2;
  const kernel::Vec3T<double> n(std::sin(angle), 0, std::cos(angle));
  const auto r = kernel::IncrementalSpring<double>(n, Vec3::Zero(), 1e-5, 1000, 0, 10, spring);
  const Vec3 s(spring[0], spring[1], spring[2]);
  EXPECT_NEAR(s.dot(n), 0, 1e-15);
  EXPECT_NEAR(s.norm(), 0.3, 1e-15);
  EXPECT_NEAR(s.x(), 0.3 * std::cos(angle), 1e-15);
  EXPECT_NEAR(s.z(), -0.3 * std::sin(angle), 1e-15);
  EXPECT_NEAR((r.force - s).norm(), 0, 1e-15);
}

TEST(GranularModel, EepaCoulombLimitIncludesTheAdhesionAndVanishesOnTheAdhesiveBranch) {
  const InteractionTable table = Table(PairYaml("eepa"));
  const auto& model = dynamic_cast<const GranularModel&>(table.Require(0, 0));
  std::vector<double> h(static_cast<std::size_t>(model.HistorySize()));
  EvaluateOne(model, SphereContact(2e-4, h.data()));
  // Unloading branch, pushed sideways far beyond the limit in one step, no normal motion.
  ContactState c = SphereContact(1.7e-4, h.data());
  c.v_rel = Vec3(1.0, 0, 0);  // 10 um in one 1e-5 s step
  const ContactResult r = EvaluateOne(model, c);
  ASSERT_EQ(model.BranchNames()[r.branch], "unloading");
  const double f_hys = r.force.z();  // no normal velocity: no normal damping
  const double k_adh = h[2];
  EXPECT_NEAR(std::abs(r.force.x()), 0.33 * (f_hys + k_adh * std::pow(1.7e-4, 5)), 1e-12);
  EXPECT_NEAR(r.force.y(), 0, 1e-15);
  // Adhesive branch: f_hys + kadh d^chi - f0 = 0, so no tangential force at all.
  ContactState adhesive = SphereContact(1.0e-4, h.data());
  adhesive.v_rel = Vec3(1.0, 0, 0);
  const ContactResult ra = EvaluateOne(model, adhesive);
  ASSERT_EQ(model.BranchNames()[ra.branch], "adhesive");
  EXPECT_LT(ra.force.z(), 0);
  EXPECT_EQ(ra.force.x(), 0.0);
  EXPECT_EQ(Vec3(h[3], h[4], h[5]).norm(), 0.0);
}

TEST(GranularModel, RollingResistanceIsMuRFhysArmOfEachBody) {
  const InteractionTable table = Table(PairYaml("hertz_mindlin"));
  const ContactModel& model = table.Require(0, 0);
  std::vector<double> h(static_cast<std::size_t>(model.HistorySize()));
  ContactState c = SphereContact(1e-4, h.data());
  c.omega_a = Vec3(0, 3, 4);
  c.omega_b = Vec3(-2, 0, 0);
  c.arm_a = 0.004;
  c.arm_b = 0.007;
  const ContactResult r = EvaluateOne(model, c);
  const double e_star = 1.0 / (2 * (1 - 0.28 * 0.28) / (2 * 1e6 * 1.28));
  const double f_hys = 4.0 / 3.0 * e_star * std::sqrt(0.0025) * std::pow(1e-4, 1.5);
  EXPECT_NEAR(r.force.z(), f_hys, 1e-12);
  EXPECT_NEAR(r.rolling_a, 0.15 * f_hys * 0.004, 1e-15 * f_hys);
  EXPECT_NEAR(r.rolling_b, 0.15 * f_hys * 0.007, 1e-15 * f_hys);
  // The engine applies it against the spin (dynamics/rolling_resistance.h): no torque vector.
  EXPECT_EQ(r.torque_a.norm(), 0.0);
  EXPECT_EQ(r.torque_b.norm(), 0.0);
  c.omega_a.setZero();  // the magnitude does not depend on the spin
  EXPECT_EQ(EvaluateOne(model, c).rolling_a, r.rolling_a);
}

TEST(GranularModel, ReportsItsSlotsAndHistory) {
  const InteractionTable table =
      Table(PairYaml("eepa") + "\n" + "- {materials: [soil, steel], model: linear, " +
            "rolling_friction: 0, params: {normal_stiffness: 1.0e4}}");
  const auto& eepa = dynamic_cast<const GranularModel&>(table.Require(0, 0));
  EXPECT_EQ(eepa.HistorySize(), 6);
  EXPECT_EQ(eepa.HistorySlots()[3].on_swap, SwapRule::kNegate);
  EXPECT_EQ(eepa.Params().rolling, kernel::RollingLaw::kConstantTorque);
  const auto& linear = dynamic_cast<const GranularModel&>(table.Require(0, 1));
  EXPECT_EQ(linear.HistorySize(), 3);
  EXPECT_EQ(linear.Params().rolling, kernel::RollingLaw::kNone);  // mu_r = 0
  EXPECT_NEAR(linear.Params().tangential_stiffness, 1e4 * 2 / 7, 1e-9);
  EXPECT_TRUE(linear.BranchNames().empty());
  EXPECT_EQ(table.MaxHistorySize(), 6);
}

struct BadInput {
  std::string pair;
  std::string message;
};

class Validation : public ::testing::TestWithParam<BadInput> {};

TEST_P(Validation, NamesTheOffendingParameter) {
  try {
    Table(GetParam().pair);
    FAIL() << "accepted: " << GetParam().pair;
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(GetParam().message), std::string::npos) << e.what();
  }
}

const std::string kP = "test.yaml: contact.pairs.0.";

INSTANTIATE_TEST_SUITE_P(
    Eepa, Validation,
    ::testing::Values(
        BadInput{PairYaml("eepa", ", params: {plasticity_ratio: 1}"),
                 kP + "params.plasticity_ratio = 1: must be in [0, 1)"},
        BadInput{PairYaml("eepa", ", params: {surface_energy: -5}"),
                 kP + "params.surface_energy = -5: must be >= 0"},
        BadInput{PairYaml("eepa", ", params: {slope_exponent: 0}"),
                 kP + "params.slope_exponent = 0: must be > 0"},
        BadInput{PairYaml("eepa", ", params: {adhesion_exponent: -1}"),
                 kP + "params.adhesion_exponent = -1: must be > 0"},
        BadInput{PairYaml("eepa", ", params: {pull_off_force: 0.1}"),
                 kP + "params.pull_off_force = 0.1: must be <= 0"},
        BadInput{PairYaml("eepa", ", params: {adhesion: direct}"),
                 kP + "params.adhesion_stiffness: missing (required)"},
        BadInput{PairYaml("eepa", ", params: {adhesion: glue}"),
                 kP + "params.adhesion = glue: must be one of surface_energy, direct"},
        BadInput{PairYaml("eepa", ", params: {surface_energi: 30}"),
                 "unknown key 'contact.pairs.0.params.surface_energi' (did you mean "
                 "'contact.pairs.0.params.surface_energy'?)"},
        BadInput{PairYaml("eepa",
                          ", params: {adhesion: direct, adhesion_stiffness: 1e17, "
                          "surface_energy: 30}"),
                 "unknown key 'contact.pairs.0.params.surface_energy'"},
        BadInput{PairYaml("eepa", ", restitution: 0"), kP + "restitution = 0: must be in (0, 1]"},
        BadInput{PairYaml("eepa", ", restitution: 1.2"),
                 kP + "restitution = 1.2: must be in (0, 1]"},
        BadInput{PairYaml("eepa", ", params: {normal: hertz}"),
                 kP + "params.tangential = eepa: the eepa tangential stiffness"},
        BadInput{PairYaml("eepa", ", params: {damping: linear}"),
                 kP + "params.damping = linear: the linear damping is exact only for normal: "
                      "linear"}));

INSTANTIATE_TEST_SUITE_P(
    HertzMindlin, Validation,
    ::testing::Values(
        BadInput{PairYaml("hertz_mindlin", ", params: {rolling: spring}"),
                 kP + "params.rolling = spring: must be one of none, constant_torque"},
        BadInput{PairYaml("hertz_mindlin", ", params: {tangential: eepa}"),
                 kP + "params.tangential = eepa: the eepa tangential stiffness xi_tm n k1 d^(n-1) "
                      "needs normal: eepa (this pair has normal: hertz)"},
        BadInput{PairYaml("hertz_mindlin", ", friction: -0.1"),
                 kP + "friction = -0.1: must be >= 0"},
        BadInput{PairYaml("hertz_mindlin", ", params: {tangential: linear}"),
                 kP + "params.tangential_stiffness: missing (required)"},
        BadInput{PairYaml("hertz_mindlin", ", params: {surface_energy: 30}"),
                 "unknown key 'contact.pairs.0.params.surface_energy'"}));

INSTANTIATE_TEST_SUITE_P(
    Linear, Validation,
    ::testing::Values(
        BadInput{PairYaml("linear"), kP + "params.normal_stiffness: missing (required)"},
        BadInput{PairYaml("linear", ", params: {normal_stiffness: -1}"),
                 kP + "params.normal_stiffness = -1: must be > 0"},
        BadInput{PairYaml("linear", ", params: {normal_stiffness: 1e4, tangential_stiffness: -1}"),
                 kP + "params.tangential_stiffness = -1: must be >= 0"},
        BadInput{PairYaml("linear", ", params: {normal_stiffness: 1e4, damping: edem}"),
                 kP + "params.damping = edem: the edem damping uses the Hertzian stiffness"},
        BadInput{PairYaml("linear", ", rolling_friction: -1, params: {normal_stiffness: 1e4}"),
                 kP + "rolling_friction = -1: must be >= 0"}));

TEST(GranularModel, FactoryRejectsBadMaterialsAndCoefficientsWithoutAConfig) {
  struct NoParams final : ParamReader {
    bool Has(std::string_view) const override { return false; }
    double Number(std::string_view, double d) const override { return d; }
    double RequireNumber(std::string_view name) const override { Fail(name, ": missing"); }
    bool Flag(std::string_view, bool d) const override { return d; }
    std::string Text(std::string_view, std::string_view d) const override { return std::string(d); }
    void Reject(std::string_view name, std::string_view why) const override {
      Fail(name, ": ", why);
    }
  } none;
  Material soil{"soil", 2600, 2.56e6, 0.28};
  PairContext ctx{soil, soil, {1.5, 0.3, 0.1}, &none};
  const GranularPreset preset{"eepa", kernel::NormalLaw::kEepa, kernel::DampingLaw::kEdem,
                              kernel::TangentialLaw::kEepa, kernel::RollingLaw::kConstantTorque};
  try {
    MakeGranularModel(preset, ctx);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("for materials (soil, soil): restitution = 1.5: must be "
                                         "in (0, 1]"),
              std::string::npos)
        << e.what();
  }
  ctx.coefficients.restitution = 0.5;
  ctx.b.youngs_modulus = 0;
  ctx.b.name = "mud";
  try {
    MakeGranularModel(preset, ctx);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("material 'mud': youngs_modulus = 0: must be > 0"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace seedbed::contact
