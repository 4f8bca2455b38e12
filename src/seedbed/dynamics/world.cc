#include "seedbed/dynamics/world.h"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "seedbed/core/error.h"
#include "seedbed/core/log.h"
#include "seedbed/dynamics/integrator.h"

namespace seedbed::dynamics {

namespace {
using Clock = std::chrono::steady_clock;
double Since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}
}  // namespace

int ContactSetup::HistoryStride() const {
  int stride = 0;
  for (const auto* m : models) stride = std::max(stride, m->HistorySize());
  return stride;
}

World::World(const WorldOptions& options, ContactSetup setup)
    : options_(options),
      setup_(std::move(setup)),
      list_({options.skin, options.proxy_slack}),
      force_pass_(setup_.models) {
  if (!(options_.dt > 0) || !std::isfinite(options_.dt)) {
    Fail("time step = ", options_.dt, " s: must be > 0");
  }
  if (!(options_.skin > 0)) Fail("collision.skin = ", options_.skin, " m: must be > 0");
  for (int i = 0; i < 3; ++i) {
    if (!(options_.domain.hi[i] > options_.domain.lo[i])) {
      Fail("domain: max must exceed min on every axis (axis ", i, ")");
    }
  }
  if (setup_.classes.num_materials != static_cast<int>(setup_.materials.size())) {
    throw InternalError("ContactSetup: class table and material list disagree");
  }
  for (auto cls : setup_.classes.cls) {
    if (cls >= static_cast<int>(setup_.models.size())) {
      throw InternalError("ContactSetup: class without a model");
    }
  }
  collision::Broadphase::Options bo;
  bo.algorithm = options_.broadphase;
  bo.world = options_.domain;
  bo.periodic = options_.periodic;
  broadphase_ = std::make_unique<collision::Broadphase>(bo);
  const int stride = setup_.HistoryStride();
  sphere_history_.SetStride(stride);
  geometry_history_.SetStride(stride);
}

World::~World() = default;

int World::AddClump(const particles::ClumpSpec& spec) {
  if (spec.material < 0 || spec.material >= static_cast<int>(setup_.materials.size())) {
    Fail("clump material index ", spec.material, " is not a defined material");
  }
  topology_changed_ = true;
  const int i = store_.AddClump(spec);
  if (!frozen_.empty()) {
    frozen_.push_back(0);
    sphere_frozen_.resize(store_.NumSpheres(), 0);
  }
  return i;
}

void World::SetFrozen(std::span<const std::uint8_t> frozen) {
  const std::size_t n = store_.NumClumps();
  if (!frozen.empty() && frozen.size() != n) {
    throw InternalError("World::SetFrozen: one flag per clump");
  }
  if (frozen_.empty()) {
    frozen_.assign(n, 0);
    sphere_frozen_.assign(store_.NumSpheres(), 0);
  }
  // Called at every step as a zone moves: only the clumps that change are touched, and the
  // count comes from the same walk.
  std::int64_t count = 0;
  for (std::size_t i = 0; i < frozen.size(); ++i) {
    const std::uint8_t f = frozen[i] ? 1 : 0;
    count += f;
    if (f == frozen_[i]) continue;
    frozen_[i] = f;
    if (f) {
      store_.velocity[i].setZero();
      store_.angular_momentum[i].setZero();
      store_.angular_velocity[i].setZero();
    }
    for (int s = store_.first_sphere[i]; s < store_.first_sphere[i + 1]; ++s) sphere_frozen_[s] = f;
  }
  num_frozen_ = count;
  if (count == 0) {  // none held: the step takes its unflagged path
    frozen_.clear();
    sphere_frozen_.clear();
  }
}

void World::RemoveClumps(const std::function<bool(int)>& remove) {
  // The sphere keys are computed from the spheres the list was built with: the history sets its
  // entries aside while they still are those.
  sphere_history_.Detach(list_.SphereKeys(store_));
  std::vector<int> map = store_.RemoveIf(remove);
  if (!frozen_.empty()) {
    std::vector<std::uint8_t> kept(store_.NumClumps());
    for (std::size_t i = 0; i < map.size(); ++i) {
      if (map[i] >= 0) kept[map[i]] = frozen_[i];
    }
    frozen_.clear();
    SetFrozen(kept);
  }
  broadphase_->RemoveClumps(map);
  list_.RemoveClumps(map);
  topology_changed_ = true;
}

int World::AddGeometry(geometry::Geometry g) {
  if (FindGeometry(g.name) >= 0) Fail("geometry '", g.name, "' is defined twice");
  if (g.material < 0 || g.material >= static_cast<int>(setup_.materials.size())) {
    Fail("geometry '", g.name, "': material index ", g.material, " is not defined");
  }
  g.rotation = g.orientation.normalized().toRotationMatrix();
  g.position = g.motion.PositionAt(time());
  g.velocity = g.motion.VelocityAt(time());
  if (g.shape.kind() != geometry::Shape::Kind::kPlane && g.motion.spin.squaredNorm() > 0) {
    const Vec3 axis = g.rotation.col(2);
    if (g.motion.spin.cross(axis).norm() > 1e-9 * g.motion.spin.norm()) {
      Fail("geometry '", g.name, "': spin must be about the shape's symmetry axis");
    }
  }
  geometries_.push_back(std::move(g));
  topology_changed_ = true;
  return static_cast<int>(geometries_.size()) - 1;
}

int World::FindGeometry(const std::string& name) const {
  for (std::size_t i = 0; i < geometries_.size(); ++i) {
    if (geometries_[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

void World::SetTimeStep(double dt) {
  if (step_ != 0) throw InternalError("World::SetTimeStep after the first step");
  if (!(dt > 0) || !std::isfinite(dt)) Fail("time step = ", dt, " s: must be > 0");
  options_.dt = dt;
}

void World::ChangeTimeStep(double dt) {
  if (!(dt > 0) || !std::isfinite(dt)) Fail("time step = ", dt, " s: must be > 0");
  const double t = time();
  options_.dt = dt;
  start_time_ = t - static_cast<double>(step_) * dt;
}

void World::RestoreClock(double start_time, std::int64_t step) {
  start_time_ = start_time;
  step_ = step;
  topology_changed_ = true;
}

void World::UpdateGeometry(double t) {
  for (auto& g : geometries_) {
    g.position = g.motion.PositionAt(t);
    g.velocity = g.motion.VelocityAt(t);
  }
}

void World::HandleExits() {
  const auto& d = options_.domain;
  const int per = options_.periodic.axis;
  const int n = static_cast<int>(store_.NumClumps());
  auto outside = [&](int i) {
    const Vec3& x = store_.position[i];
    for (int ax = 0; ax < 3; ++ax) {
      if (ax != per && (x[ax] < d.lo[ax] || x[ax] > d.hi[ax])) return true;
    }
    return false;
  };
  int any = 0;
#pragma omp parallel for schedule(static) reduction(| : any) if (n > 4000)
  for (int i = 0; i < n; ++i) any |= outside(i) ? 1 : 0;
  if (!any) return;
  std::vector<int> out;
  for (int i = 0; i < n; ++i) {
    if (outside(i)) out.push_back(i);
  }
  if (options_.on_exit == WorldOptions::OnExit::kError) {
    const int i = out.front();
    Fail("clump id ", store_.id[i], " left the domain at t = ", time(), " s (position ",
         store_.position[i].transpose(), ")");
  }
  std::vector<char> flag(store_.NumClumps(), 0);
  for (int i : out) flag[i] = 1;
  RemoveClumps([&](int i) { return flag[i] != 0; });
  num_removed_ += static_cast<std::int64_t>(out.size());
  log::Debug("removed ", out.size(), " clumps that left the domain at t = ", time(), " s");
}

std::vector<int> World::MovedClumps() const {
  const auto& ref = list_.sphere_reference();
  const int n = static_cast<int>(store_.NumClumps());
  std::vector<int> moved;
  if (ref.size() != store_.NumSpheres()) {
    moved.resize(n);
    for (int i = 0; i < n; ++i) moved[i] = i;
    return moved;
  }
  // Half the trigger distance: the clumps about to trigger are re-referenced with the one that
  // did, so rebuilds stay bunched (docs/architecture.md).
  const double limit2 = 0.25 * 0.25 * options_.skin * options_.skin;
  std::vector<char> flag(n, 0);
#pragma omp parallel for schedule(static) if (n > 4000)
  for (int i = 0; i < n; ++i) {
    for (int s = store_.first_sphere[i]; s < store_.first_sphere[i + 1]; ++s) {
      if ((store_.sphere_world[s].centre - ref[s]).squaredNorm() > limit2) {
        flag[i] = 1;
        break;
      }
    }
  }
  for (int i = 0; i < n; ++i) {
    if (flag[i]) moved.push_back(i);
  }
  return moved;
}

void World::Rebuild(collision::NeighborList::Rebuild kind) {
  spheres_moved_ = false;
  std::vector<std::string> names;
  for (const auto& m : setup_.materials) names.push_back(m.name);
  // The histories set their active entries aside while the lists are rebuilt, except that a
  // partial rebuild takes the sphere history along (HistoryStore::Follower).
  geometry_history_.Detach(list_.geometry_keys());
  if (kind == collision::NeighborList::Rebuild::kFull) {
    const bool follow = sphere_history_.CanFollow(list_.sphere_pairs().size());
    if (!follow) sphere_history_.Detach(list_.SphereKeys(store_));
    bool partial = false;
    if (options_.partial_rebuild && !topology_changed_) {
      const std::vector<int> moved = MovedClumps();
      if (4 * moved.size() <= store_.NumClumps()) {
        contact::HistoryStore::Follower follower(sphere_history_);
        partial = list_.BuildPartial(store_, geometries_, *broadphase_, setup_.classes, names,
                                     moved, follow ? &follower : nullptr);
      }
    }
    if (!partial) {
      if (follow) sphere_history_.Detach(list_.SphereKeys(store_));
      broadphase_->SyncBodies(store_);
      list_.Build(store_, geometries_, *broadphase_, setup_.classes, names);
    }
    if (!partial || !follow) sphere_history_.Remap(list_.SphereKeys(store_));
  } else {
    list_.BuildGeometry(store_, geometries_, setup_.classes, names);
  }
  geometry_history_.Remap(list_.geometry_keys());
  topology_changed_ = false;
}

void World::Step() {
  const double t = time();
  UpdateGeometry(t);
  if (!ledger_.started) {
    const Energies e = ComputeEnergies();
    ledger_.started = true;
    ledger_.initial_mechanical = e.Mechanical();
    ledger_.initial_stored = e.contact_stored;
  }

  auto t0 = Clock::now();
  using Kind = collision::NeighborList::Rebuild;
  const Kind rebuild = topology_changed_ || spheres_moved_ ? Kind::kFull
                       : list_.GeometryMoved(geometries_)  ? Kind::kGeometry
                                                           : Kind::kNone;
  if (rebuild != Kind::kNone) Rebuild(rebuild);
  if (rebuild == Kind::kFull) {
    shares_.Rebalance(omp_get_max_threads(), static_cast<std::int32_t>(store_.NumClumps()));
  }
  times_.broadphase += Since(t0);

  t0 = Clock::now();
  contact::FrozenView frozen;
  if (!frozen_.empty()) {
    geometry_moves_.resize(geometries_.size());
    for (std::size_t g = 0; g < geometries_.size(); ++g) {
      geometry_moves_[g] =
          geometries_[g].velocity.squaredNorm() > 0 || geometries_[g].motion.spin.squaredNorm() > 0;
    }
    frozen = {sphere_frozen_, geometry_moves_};
  }
  stats_ = force_pass_.Run(store_, geometries_, list_, options_.dt, sphere_history_,
                           geometry_history_, sphere_forces_, geometry_forces_, &shares_, &frozen);
  const double pass = Since(t0);
  const double busy = stats_.narrowphase_s + stats_.model_s;
  const double model_share = busy > 0 ? stats_.model_s / busy : 0;
  times_.forces += pass * model_share;
  times_.narrowphase += pass * (1 - model_share);

  t0 = Clock::now();
  for (auto& g : geometries_) g.wrench = geometry::Wrench{};
  const auto& gpairs = list_.geometry_pairs();
  double power = 0;
  for (std::size_t k = 0; k < gpairs.size(); ++k) {
    const contact::GeometryResult* res = geometry_forces_.Of(k);
    if (!res) continue;
    geometry::Wrench& w = geometries_[gpairs[k].geometry].wrench;
    w.force += res->force;
    w.torque += res->torque_b;
    ++w.contacts;
    power += res->power;
  }
  ledger_.geometry_work += power * options_.dt;
  times_.accumulate += Since(t0);

  t0 = Clock::now();
  AdvanceChecks checks;
  checks.sphere_reference = &list_.sphere_reference();
  checks.limit2 = 0.25 * options_.skin * options_.skin;
  checks.domain = options_.domain;
  checks.periodic_axis = options_.periodic.axis;
  const AdvanceFlags flags =
      AdvanceClumps(list_.sphere_pairs(), list_.geometry_pairs(), sphere_forces_, geometry_forces_,
                    options_.gravity, options_.dt, checks, store_, &pair_runs_, &shares_,
                    frozen_.empty() ? nullptr : frozen_.data());
  spheres_moved_ = flags.moved;
  if (flags.exited) HandleExits();
  ++step_;
  times_.integrate += Since(t0);
}

void World::Run(std::int64_t steps, const std::function<void(World&)>& after_step) {
  for (std::int64_t i = 0; i < steps; ++i) {
    Step();
    if (after_step) after_step(*this);
  }
}

std::vector<char> World::SupportedClumps() const {
  const int n = static_cast<int>(store_.NumClumps());
  // Contacts of the last step with geometry: resting geometry supports, moving geometry carries.
  std::vector<char> seed(n, 0), carried(n, 0);
  // A frozen clump is held like resting geometry (its pairs with frozen neighbours have no
  // result, so it supports itself).
  for (std::size_t i = 0; i < frozen_.size(); ++i) seed[i] = frozen_[i] ? 1 : 0;
  const auto& gpairs = list_.geometry_pairs();
  if (geometry_forces_.size() == gpairs.size()) {
    for (std::size_t k = 0; k < gpairs.size(); ++k) {
      const contact::GeometryResult* res = geometry_forces_.Of(k);
      if (!res || res->force.squaredNorm() == 0) continue;
      const geometry::Geometry& g = geometries_[gpairs[k].geometry];
      const bool rests = g.velocity.squaredNorm() == 0 && g.motion.spin.squaredNorm() == 0;
      (rests ? seed : carried)[gpairs[k].clump] = 1;
    }
  }
  // Connected components of the clump-clump contacts, without the carried clumps.
  std::vector<int> parent(n);
  for (int i = 0; i < n; ++i) parent[i] = i;
  auto find = [&](int i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  const auto& pairs = list_.sphere_pairs();
  if (sphere_forces_.size() == pairs.size()) {
    for (std::size_t k = 0; k < pairs.size(); ++k) {
      const int a = store_.sphere_clump[pairs[k].sphere_a];
      const int b = store_.sphere_clump[pairs[k].sphere_b];
      const contact::SphereResult* res = sphere_forces_.Of(k);
      if (!res || res->force.squaredNorm() == 0 || carried[a] || carried[b]) continue;
      const int ra = find(a), rb = find(b);
      if (ra != rb) parent[std::max(ra, rb)] = std::min(ra, rb);
    }
  }
  std::vector<char> supported_root(n, 0);
  for (int i = 0; i < n; ++i) {
    if (seed[i] && !carried[i]) supported_root[find(i)] = 1;
  }
  std::vector<char> supported(n, 0);
  for (int i = 0; i < n; ++i) supported[i] = !carried[i] && supported_root[find(i)];
  return supported;
}

Energies World::ComputeEnergies() const {
  Energies e;
  for (std::size_t i = 0; i < store_.NumClumps(); ++i) {
    e.kinetic_translational += 0.5 * store_.mass[i] * store_.velocity[i].squaredNorm();
    e.kinetic_rotational += 0.5 * store_.angular_velocity[i].dot(store_.angular_momentum[i]);
    e.potential -= store_.mass[i] * options_.gravity.dot(store_.position[i]);
  }
  e.geometry_work = ledger_.geometry_work;
  e.contact_stored = force_pass_.StoredEnergy(store_, geometries_, list_, sphere_history_,
                                              geometry_history_, options_.dt);
  if (ledger_.started) {
    e.contact_absorbed = e.geometry_work - (e.Mechanical() - ledger_.initial_mechanical);
    e.dissipated = e.contact_absorbed - (e.contact_stored - ledger_.initial_stored);
  }
  return e;
}

}  // namespace seedbed::dynamics
