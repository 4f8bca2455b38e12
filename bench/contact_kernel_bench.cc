// Contact-model evaluations per second through ContactModel::Evaluate, on one block of realistic
// contacts between soil spheres (radius 3-7.5 mm, SPEC section 2 materials): after a loading pass,
// 90 % of the contacts sit on the unloading/reloading branch below their d_max and 10 % keep
// loading; all carry tangential springs, slide slowly and spin (rolling friction on).
//   build-*/bin/seedbed_bench --benchmark_filter=Contact
#include <benchmark/benchmark.h>

#include <random>
#include <string>
#include <vector>

#include "seedbed/contact/interaction_table.h"
#include "seedbed/core/config.h"

namespace seedbed::contact {
namespace {

constexpr int kBlock = 4096;

const char* const kYaml = R"(
materials:
  soil: {density: 2600, shear_modulus: 1.0e6, poisson_ratio: 0.28}
contact:
  pairs:
    - {materials: [soil, soil], model: MODEL, restitution: 0.55, friction: 0.33,
       rolling_friction: 0.15PARAMS}
)";

struct Block {
  InteractionTable table;
  std::vector<ContactState> contacts;
  std::vector<ContactResult> results;
  std::vector<double> history;
};

Block MakeBlock(const std::string& model, const std::string& params) {
  std::string yaml = kYaml;
  yaml.replace(yaml.find("MODEL"), 5, model);
  yaml.replace(yaml.find("PARAMS"), 6, params);
  Block b{InteractionTable::FromConfig(Config::FromString(yaml)), {}, {}, {}};
  const ContactModel& m = b.table.Require(0, 0);
  const auto stride = static_cast<std::size_t>(m.HistorySize());
  b.history.assign(stride * kBlock, 0.0);
  b.contacts.resize(kBlock);
  b.results.resize(kBlock);
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<double> d_max(kBlock);
  for (int i = 0; i < kBlock; ++i) {
    ContactState& c = b.contacts[static_cast<std::size_t>(i)];
    const double ra = 0.003 + 0.0045 * u(rng), rb = 0.003 + 0.0045 * u(rng);
    const double ma = 2600 * 4.18879 * ra * ra * ra, mb = 2600 * 4.18879 * rb * rb * rb;
    c.normal = Vec3(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5).normalized();
    c.v_rel = 1e-3 * Vec3(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5);
    c.omega_a = Vec3(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5);
    c.omega_b = Vec3(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5);
    c.radius_a = ra;
    c.radius_b = rb;
    c.r_eff = ra * rb / (ra + rb);
    c.m_eff = ma * mb / (ma + mb);
    c.dt = 5e-5;
    c.history = b.history.data() + stride * static_cast<std::size_t>(i);
    d_max[static_cast<std::size_t>(i)] = (0.02 + 0.03 * u(rng)) * c.r_eff;  // 2-5 % of R*
    c.overlap = d_max[static_cast<std::size_t>(i)];
    c.arm_a = ra - c.overlap / 2;
    c.arm_b = rb - c.overlap / 2;
  }
  m.Evaluate(b.contacts, b.results);  // the loading pass sets d_max and the springs
  for (int i = 0; i < kBlock; ++i) {
    const double frac = i % 10 == 0 ? 1.0 : 0.8 + 0.19 * u(rng);
    b.contacts[static_cast<std::size_t>(i)].overlap = frac * d_max[static_cast<std::size_t>(i)];
  }
  return b;
}

void Evaluate(benchmark::State& state, const std::string& model, const std::string& params) {
  Block b = MakeBlock(model, params);
  const ContactModel& m = b.table.Require(0, 0);
  for (auto _ : state) {
    m.Evaluate(b.contacts, b.results);
    benchmark::DoNotOptimize(b.results.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * kBlock);
}

void BM_ContactEepa(benchmark::State& s) { Evaluate(s, "eepa", ""); }
void BM_ContactHertzMindlin(benchmark::State& s) { Evaluate(s, "hertz_mindlin", ""); }
void BM_ContactLinear(benchmark::State& s) {
  Evaluate(s, "linear", ", params: {normal_stiffness: 2.0e4}");
}
BENCHMARK(BM_ContactEepa);
BENCHMARK(BM_ContactHertzMindlin);
BENCHMARK(BM_ContactLinear);

}  // namespace
}  // namespace seedbed::contact
