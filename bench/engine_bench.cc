// Engine micro-benchmarks on the two bench scenes (bench/README.md):
//   spheres  scene (a): the settled bed of 20 000 spheres, bench/data/bed20k_spheres.csv;
//   clumps   scene (b): the same volume of soil as clumps, bench/data/bed_clumps.csv;
// both in the 0.60 x 0.30 m box, periodic in y, of bench/bed20k_linear.yaml, re-settled for
// kWarmupSteps under the benchmark's contact law before anything is timed.
//
//   NeighborList/<scene>/<broadphase>/first    the first build: Bullet objects, every proxy
//                                              inserted, pairs expanded and sorted
//   NeighborList/<scene>/<broadphase>/rebuild  a rebuild of the settled bed (proxies stay put)
//   ForcePass/<scene>/<model>/<threads>        exact overlaps + contact model for every listed pair
//   Integrate/<scene>/<threads>                the dynamics stage (dynamics::AdvanceClumps): per-
//                                              clump sums, integration, sphere poses, checks
//   Step/<scene>/<model>/<threads>             World::Step, everything (the engine's throughput)
//   StepFrozen/<scene>/<model>/2/<percent>     World::Step with that share of the box held
//                                              (World::SetFrozen), rate over all the spheres
//
// items_per_second is in sphere-steps per second (spheres per build for NeighborList). Times
// are wall-clock (OpenMP threads). Data: SEEDBED_BENCH_DATA (a folder) or bench/data.
//   build/bin/seedbed_bench --benchmark_filter='NeighborList|ForcePass|Integrate|Step'
//       --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>
#include <omp.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "seedbed/collision/broadphase.h"
#include "seedbed/collision/neighbor_list.h"
#include "seedbed/contact/force_pass.h"
#include "seedbed/core/config.h"
#include "seedbed/core/log.h"
#include "seedbed/dynamics/integrator.h"
#include "seedbed/scenario/scene.h"

namespace seedbed {
namespace {

constexpr int kWarmupSteps = 200;

std::string DataFile(const std::string& name) {
  const char* dir = std::getenv("SEEDBED_BENCH_DATA");
  return (std::filesystem::path(dir ? dir : SEEDBED_BENCH_DATA_DIR) / name).string();
}

// The pair entries of bench/bed20k_linear.yaml with another model (no params of its own: the
// paper's EEPA parameters, Hertz-Mindlin has none).
std::vector<std::string> ModelOverrides(const std::string& model) {
  if (model == "linear") return {};
  return {"contact.pairs.0={materials: [soil, soil], model: " + model +
              ", restitution: 0.55, friction: 0.33, rolling_friction: 0.15}",
          "contact.pairs.1={materials: [soil, steel], model: " + model +
              ", restitution: 0.45, friction: 0.33, rolling_friction: 0.15}"};
}

struct Bed {
  std::unique_ptr<scenario::Scene> scene;
  std::string error;  // why there is no scene
};

// One settled world per (scene, model, broadphase), built on first use and kept.
Bed& CachedBed(const std::string& scene, const std::string& model,
               const std::string& broadphase = "sweep_and_prune") {
  static std::map<std::string, Bed> cache;
  Bed& bed = cache[scene + "/" + model + "/" + broadphase];
  if (bed.scene || !bed.error.empty()) return bed;
  const bool spheres = scene == "spheres";
  const std::string data = DataFile(spheres ? "bed20k_spheres.csv" : "bed_clumps.csv");
  if (!std::filesystem::exists(data)) {
    bed.error = data + " not found (set SEEDBED_BENCH_DATA to the folder holding it)";
    return bed;
  }
  std::vector<std::string> overrides = ModelOverrides(model);
  overrides.push_back("particles.import.file=" + data);
  overrides.push_back("collision.broadphase=" + broadphase);
  const std::string config =
      std::string(SEEDBED_BENCH_DIR) + (spheres ? "/bed20k_linear.yaml" : "/bed20k_clumps.yaml");
  try {
    log::SetLevel(log::Level::kWarning);
    bed.scene = scenario::Scene::FromConfig(Config::LoadFile(config, overrides));
    omp_set_num_threads(2);
    bed.scene->world().Run(kWarmupSteps);
  } catch (const Error& e) {
    bed.scene.reset();
    bed.error = e.what();
  }
  return bed;
}

std::vector<std::string> MaterialNames(const dynamics::World& w) {
  std::vector<std::string> names;
  for (const auto& m : w.contact_setup().materials) names.push_back(m.name);
  return names;
}

void BM_NeighborList(benchmark::State& state, const std::string& scene,
                     const std::string& algorithm, bool first) {
  Bed& bed = CachedBed(scene, "linear", algorithm);
  if (!bed.scene) return state.SkipWithError(bed.error.c_str());
  omp_set_num_threads(1);
  const dynamics::World& w = bed.scene->world();
  const auto names = MaterialNames(w);
  collision::Broadphase::Options bo;
  bo.algorithm = algorithm == "dynamic_tree" ? collision::BroadphaseAlgorithm::kDynamicTree
                                             : collision::BroadphaseAlgorithm::kSweepAndPrune;
  bo.world = w.options().domain;
  bo.periodic = w.options().periodic;
  const collision::NeighborList::Options lo{w.options().skin, w.options().proxy_slack};
  std::size_t pairs = 0;
  if (first) {
    for (auto _ : state) {
      collision::Broadphase broadphase(bo);
      collision::NeighborList list(lo);
      broadphase.SyncBodies(w.store());
      list.Build(w.store(), w.geometries(), broadphase, w.contact_setup().classes, names);
      pairs = list.sphere_pairs().size();
      benchmark::DoNotOptimize(pairs);
    }
  } else {
    collision::Broadphase broadphase(bo);
    collision::NeighborList list(lo);
    broadphase.SyncBodies(w.store());
    list.Build(w.store(), w.geometries(), broadphase, w.contact_setup().classes, names);
    for (auto _ : state) {
      list.Build(w.store(), w.geometries(), broadphase, w.contact_setup().classes, names);
      pairs = list.sphere_pairs().size();
      benchmark::DoNotOptimize(pairs);
    }
  }
  const std::size_t spheres = w.store().NumSpheres();
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(spheres));
  state.counters["spheres"] = static_cast<double>(spheres);
  state.counters["pairs_per_sphere"] = static_cast<double>(pairs) / spheres;
}

void BM_ForcePass(benchmark::State& state, const std::string& scene, const std::string& model) {
  Bed& bed = CachedBed(scene, model);
  if (!bed.scene) return state.SkipWithError(bed.error.c_str());
  omp_set_num_threads(static_cast<int>(state.range(0)));
  dynamics::World& w = bed.scene->world();
  // Copies: the passes below load the tangential springs, which must not leak into Step.
  contact::HistoryStore sphere_history = w.sphere_history();
  contact::HistoryStore geometry_history = w.geometry_history();
  const contact::ForcePass pass(w.contact_setup().models);
  contact::SphereForces sphere_forces;
  contact::GeometryForces geometry_forces;
  contact::ForcePassStats stats;
  for (auto _ : state) {
    stats = pass.Run(w.store(), w.geometries(), w.neighbor_list(), w.dt(), sphere_history,
                     geometry_history, sphere_forces, geometry_forces);
    benchmark::DoNotOptimize(sphere_forces.slot.data());
  }
  const std::size_t spheres = w.store().NumSpheres();
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(spheres));
  state.counters["contacts_per_sphere"] = 2.0 * stats.sphere_contacts / spheres;
  state.counters["pairs_per_sphere"] =
      static_cast<double>(w.neighbor_list().sphere_pairs().size()) / spheres;
}

void BM_Integrate(benchmark::State& state, const std::string& scene) {
  Bed& bed = CachedBed(scene, "linear");
  if (!bed.scene) return state.SkipWithError(bed.error.c_str());
  omp_set_num_threads(static_cast<int>(state.range(0)));
  dynamics::World& w = bed.scene->world();
  particles::ParticleStore store = w.store();  // a copy: the loop moves it
  contact::HistoryStore sphere_history = w.sphere_history();
  contact::HistoryStore geometry_history = w.geometry_history();
  contact::SphereForces sphere_forces;
  contact::GeometryForces geometry_forces;
  contact::ForcePass(w.contact_setup().models)
      .Run(store, w.geometries(), w.neighbor_list(), w.dt(), sphere_history, geometry_history,
           sphere_forces, geometry_forces);
  dynamics::AdvanceChecks checks;
  checks.sphere_reference = &w.neighbor_list().sphere_reference();
  checks.limit2 = 0.25 * w.options().skin * w.options().skin;
  checks.domain = w.options().domain;
  checks.periodic_axis = w.options().periodic.axis;
  dynamics::PairRuns runs;
  for (auto _ : state) {
    const dynamics::AdvanceFlags flags = dynamics::AdvanceClumps(
        w.neighbor_list().sphere_pairs(), w.neighbor_list().geometry_pairs(), sphere_forces,
        geometry_forces, w.options().gravity, w.dt(), checks, store, &runs);
    benchmark::DoNotOptimize(flags);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(store.NumSpheres()));
}

void BM_Step(benchmark::State& state, const std::string& scene, const std::string& model) {
  Bed& bed = CachedBed(scene, model);
  if (!bed.scene) return state.SkipWithError(bed.error.c_str());
  omp_set_num_threads(static_cast<int>(state.range(0)));
  dynamics::World& w = bed.scene->world();
  w.ResetStageTimes();
  const std::int64_t builds = w.neighbor_list().num_builds();
  for (auto _ : state) w.Step();
  const std::size_t spheres = w.store().NumSpheres();
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(spheres));
  const dynamics::StageTimes& t = w.stage_times();
  const double total = t.Total() > 0 ? t.Total() : 1;
  state.counters["broadphase_%"] = 100 * t.broadphase / total;
  state.counters["narrowphase_%"] = 100 * t.narrowphase / total;
  state.counters["forces_%"] = 100 * t.forces / total;
  state.counters["sums_%"] = 100 * t.accumulate / total;
  state.counters["integration_%"] = 100 * t.integrate / total;
  state.counters["builds"] = static_cast<double>(w.neighbor_list().num_builds() - builds);
  state.counters["contacts_per_sphere"] = 2.0 * w.last_stats().sphere_contacts / spheres;
}

// World::Step with the clumps beyond a cut along x held (World::SetFrozen, as the active zone
// of a compaction pass holds them): range(1) percent of the box's length frozen. Items are all
// the spheres, held or not, so the rate shows what holding saves.
void BM_StepFrozen(benchmark::State& state, const std::string& scene, const std::string& model) {
  Bed& bed = CachedBed(scene, model);
  if (!bed.scene) return state.SkipWithError(bed.error.c_str());
  omp_set_num_threads(static_cast<int>(state.range(0)));
  dynamics::World& w = bed.scene->world();
  const particles::ParticleStore& store = w.store();
  double lo = 1e300, hi = -1e300;
  for (const Vec3& x : store.position) lo = std::min(lo, x.x()), hi = std::max(hi, x.x());
  const double cut = hi - (hi - lo) * static_cast<double>(state.range(1)) / 100.0;
  std::vector<std::uint8_t> frozen(store.NumClumps());
  for (std::size_t i = 0; i < frozen.size(); ++i) frozen[i] = store.position[i].x() > cut;
  w.SetFrozen(frozen);
  for (auto _ : state) w.Step();
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(store.NumSpheres()));
  state.counters["frozen_%"] =
      100.0 * static_cast<double>(w.num_frozen()) / static_cast<double>(store.NumClumps());
  w.SetFrozen({});  // the cached bed is shared
}

// Names as in the header: NeighborList/spheres/sweep_and_prune/first, Step/clumps/linear/2, ...
[[maybe_unused]] const bool kRegistered = [] {
  auto ms = [](benchmark::internal::Benchmark* b) {
    return b->UseRealTime()->Unit(benchmark::kMillisecond);
  };
  auto threads = [&](benchmark::internal::Benchmark* b) { ms(b)->Arg(1)->Arg(2); };
  const std::vector<std::string> scenes = {"spheres", "clumps"};
  for (const std::string& scene : scenes) {
    for (const char* algorithm : {"sweep_and_prune", "dynamic_tree"}) {
      for (const bool first : {true, false}) {
        ms(benchmark::RegisterBenchmark(
            ("NeighborList/" + scene + "/" + algorithm + (first ? "/first" : "/rebuild")).c_str(),
            BM_NeighborList, scene, algorithm, first));
      }
    }
  }
  for (const std::string& scene : scenes) {
    for (const char* model : {"linear", "hertz_mindlin", "eepa"}) {
      if (scene == "clumps" && std::string(model) != "linear") continue;
      threads(benchmark::RegisterBenchmark(("ForcePass/" + scene + "/" + model).c_str(),
                                           BM_ForcePass, scene, model));
    }
  }
  for (const std::string& scene : scenes) {
    threads(benchmark::RegisterBenchmark(("Integrate/" + scene).c_str(), BM_Integrate, scene));
  }
  for (const std::string& scene : scenes) {
    for (const char* model : {"linear", "hertz_mindlin", "eepa"}) {
      if (scene == "clumps" && std::string(model) != "linear") continue;
      threads(benchmark::RegisterBenchmark(("Step/" + scene + "/" + model).c_str(), BM_Step, scene,
                                           model));
    }
  }
  for (const std::string& scene : scenes) {
    const std::string model = scene == "clumps" ? "linear" : "eepa";
    ms(benchmark::RegisterBenchmark(("StepFrozen/" + scene + "/" + model).c_str(), BM_StepFrozen,
                                    scene, model))
        ->Args({2, 0})
        ->Args({2, 50})
        ->Args({2, 75});
  }
  return true;
}();

}  // namespace
}  // namespace seedbed
