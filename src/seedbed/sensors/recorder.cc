#include "seedbed/sensors/recorder.h"

#include <cmath>

namespace seedbed::sensors {

RecorderOptions RecorderOptions::FromConfig(const Config& node) {
  RecorderOptions o;
  o.rate_hz = node.Positive("rate_hz", o.rate_hz);
  o.mean = node.OneOf("mode", "mean", {"mean", "instant"}) == "mean";
  return o;
}

Recorder::Recorder(const RecorderOptions& options, const dynamics::World& world)
    : options_(options) {
  const std::size_t n = world.geometries().size();
  sum_force_.assign(n, Vec3::Zero());
  sum_torque_.assign(n, Vec3::Zero());
  sum_contacts_.assign(n, 0);
  for (const auto& g : world.geometries()) wrenches_.push_back({g.name, {}, {}, {}, {}, {}});
  if (1.0 / options_.rate_hz < world.dt()) {
    Fail("sensors.rate_hz = ", options_.rate_hz,
         ": faster than one sample per time step (dt = ", world.dt(), " s)");
  }
  // The first sample is the first multiple of the period after the current time.
  next_sample_ = static_cast<std::int64_t>(std::floor(world.time() * options_.rate_hz + 1e-9)) + 1;
}

const WrenchSeries& Recorder::Wrench(const std::string& geometry) const {
  for (const auto& w : wrenches_) {
    if (w.geometry == geometry) return w;
  }
  Fail("no sensor series for geometry '", geometry, "'");
}

void Recorder::AfterStep(const dynamics::World& world) {
  const auto& geoms = world.geometries();
  for (std::size_t g = 0; g < geoms.size(); ++g) {
    sum_force_[g] += geoms[g].wrench.force;
    sum_torque_[g] += geoms[g].wrench.torque;
    sum_contacts_[g] += geoms[g].wrench.contacts;
  }
  ++steps_in_interval_;
  const double t_next = static_cast<double>(next_sample_) / options_.rate_hz;
  // Sample when this step reached t_next (within half a step, so the times stay on the grid).
  if (world.time() + 0.5 * world.dt() < t_next) return;
  for (std::size_t g = 0; g < geoms.size(); ++g) {
    WrenchSeries& w = wrenches_[g];
    w.time.push_back(t_next);
    if (options_.mean) {
      w.force.push_back(sum_force_[g] / steps_in_interval_);
      w.torque.push_back(sum_torque_[g] / steps_in_interval_);
      w.contacts.push_back(static_cast<std::int32_t>(
          std::lround(static_cast<double>(sum_contacts_[g]) / steps_in_interval_)));
    } else {
      w.force.push_back(geoms[g].wrench.force);
      w.torque.push_back(geoms[g].wrench.torque);
      w.contacts.push_back(geoms[g].wrench.contacts);
    }
    w.position.push_back(geoms[g].position);
    sum_force_[g].setZero();
    sum_torque_[g].setZero();
    sum_contacts_[g] = 0;
  }
  const dynamics::Energies e = world.ComputeEnergies();
  energy_.time.push_back(t_next);
  energy_.kinetic.push_back(e.kinetic_translational);
  energy_.rotational.push_back(e.kinetic_rotational);
  energy_.potential.push_back(e.potential);
  energy_.geometry_work.push_back(e.geometry_work);
  energy_.contact_absorbed.push_back(e.contact_absorbed);
  energy_.contact_stored.push_back(e.contact_stored);
  energy_.dissipated.push_back(e.dissipated);
  energy_.contacts.push_back(world.last_stats().sphere_contacts);
  steps_in_interval_ = 0;
  ++next_sample_;
}

namespace {

std::vector<double> Flatten(const std::vector<Vec3>& v) {
  std::vector<double> out;
  out.reserve(3 * v.size());
  for (const auto& x : v) out.insert(out.end(), {x.x(), x.y(), x.z()});
  return out;
}

std::vector<Vec3> Unflatten(const io::Matrix<double>& m) {
  std::vector<Vec3> out(m.rows);
  for (std::size_t i = 0; i < m.rows; ++i) out[i] = Vec3(m(i, 0), m(i, 1), m(i, 2));
  return out;
}

void WriteSeries(io::Group& group, const std::vector<WrenchSeries>& wrenches,
                 const EnergySeries& energy) {
  for (const auto& w : wrenches) {
    io::Group g = group.RequireGroup(w.geometry);
    g.WriteVector("time", w.time).SetAttribute("unit", "s");
    g.WriteMatrix("force", Flatten(w.force), w.force.size(), 3).SetAttribute("unit", "N");
    g.WriteMatrix("torque", Flatten(w.torque), w.torque.size(), 3).SetAttribute("unit", "N m");
    g.WriteMatrix("position", Flatten(w.position), w.position.size(), 3).SetAttribute("unit", "m");
    g.WriteVector("contacts", w.contacts);
  }
  io::Group e = group.RequireGroup("energy");
  e.WriteVector("time", energy.time).SetAttribute("unit", "s");
  e.WriteVector("kinetic_translational", energy.kinetic).SetAttribute("unit", "J");
  e.WriteVector("kinetic_rotational", energy.rotational).SetAttribute("unit", "J");
  e.WriteVector("potential", energy.potential).SetAttribute("unit", "J");
  e.WriteVector("geometry_work", energy.geometry_work).SetAttribute("unit", "J");
  e.WriteVector("contact_absorbed", energy.contact_absorbed).SetAttribute("unit", "J");
  e.WriteVector("contact_stored", energy.contact_stored).SetAttribute("unit", "J");
  e.WriteVector("dissipated", energy.dissipated).SetAttribute("unit", "J");
  e.WriteVector("particle_contacts", energy.contacts);
}

}  // namespace

void Recorder::Write(io::Group& group) const {
  group.SetAttribute("rate_hz", options_.rate_hz);
  group.SetAttribute("mode", options_.mean ? "mean" : "instant");
  WriteSeries(group, wrenches_, energy_);
}

void Recorder::Save(io::Group& group) const {
  Write(group);
  group.WriteScalar<std::int64_t>("next_sample", next_sample_);
  group.WriteScalar<std::int64_t>("steps_in_interval", steps_in_interval_);
  group.WriteMatrix("sum_force", Flatten(sum_force_), sum_force_.size(), 3);
  group.WriteMatrix("sum_torque", Flatten(sum_torque_), sum_torque_.size(), 3);
  group.WriteVector("sum_contacts", sum_contacts_);
}

void Recorder::Restore(const io::Group& group) {
  next_sample_ = group.ReadScalar<std::int64_t>("next_sample");
  steps_in_interval_ = static_cast<int>(group.ReadScalar<std::int64_t>("steps_in_interval"));
  const std::size_t n = wrenches_.size();
  sum_force_ = Unflatten(group.ReadMatrix<double>("sum_force", 3, n));
  sum_torque_ = Unflatten(group.ReadMatrix<double>("sum_torque", 3, n));
  sum_contacts_ = group.ReadVector<std::int64_t>("sum_contacts", n);
  for (auto& w : wrenches_) {
    io::Group g = group.OpenGroup(w.geometry);
    w.time = g.ReadVector<double>("time");
    const std::size_t rows = w.time.size();
    w.force = Unflatten(g.ReadMatrix<double>("force", 3, rows));
    w.torque = Unflatten(g.ReadMatrix<double>("torque", 3, rows));
    w.position = Unflatten(g.ReadMatrix<double>("position", 3, rows));
    w.contacts = g.ReadVector<std::int32_t>("contacts", rows);
  }
  io::Group e = group.OpenGroup("energy");
  energy_.time = e.ReadVector<double>("time");
  energy_.kinetic = e.ReadVector<double>("kinetic_translational");
  energy_.rotational = e.ReadVector<double>("kinetic_rotational");
  energy_.potential = e.ReadVector<double>("potential");
  energy_.geometry_work = e.ReadVector<double>("geometry_work");
  energy_.contact_absorbed = e.ReadVector<double>("contact_absorbed");
  energy_.contact_stored = e.ReadVector<double>("contact_stored");
  energy_.dissipated = e.ReadVector<double>("dissipated");
  energy_.contacts = e.ReadVector<std::int64_t>("particle_contacts");
}

}  // namespace seedbed::sensors
