// Recorder: samples the sensors of a world at a fixed rate (default 100 Hz, SPEC section 4).
//
// Every geometry has a force/torque sensor (the sum of its contacts, geometry::Wrench). A sample
// at t_k = k / rate is, by default, the mean over the steps since the previous sample — what a
// real load cell behind a low-pass filter reports, and far less noisy than one step's value;
// `mode: instant` keeps the value of the step that reaches t_k. Energies and contact counts are
// sampled at the same times (instantaneous).
//
// Series are kept in memory (they are small: 100 samples per second of simulated time) and
// written to HDF5 by Write(); checkpoints carry them together with the partial averages, so a
// resumed run produces the same series bit for bit.
#pragma once

#include <string>
#include <vector>

#include "seedbed/core/config.h"
#include "seedbed/dynamics/world.h"
#include "seedbed/io/h5.h"

namespace seedbed::sensors {

struct RecorderOptions {
  double rate_hz = 100;  // [Hz]
  bool mean = true;      // mean over the interval (true) or the instantaneous value
  static RecorderOptions FromConfig(const Config& node);
};

struct WrenchSeries {
  std::string geometry;
  std::vector<double> time;    // [s]
  std::vector<Vec3> force;     // on the geometry [N]
  std::vector<Vec3> torque;    // about the geometry's position [N m]
  std::vector<Vec3> position;  // geometry position at the sample [m]
  std::vector<std::int32_t> contacts;
};

struct EnergySeries {
  std::vector<double> time, kinetic, rotational, potential, geometry_work, contact_absorbed,
      contact_stored, dissipated;
  std::vector<std::int64_t> contacts;  // particle-particle contacts
};

class Recorder {
 public:
  Recorder(const RecorderOptions& options, const dynamics::World& world);

  // Call after every World::Step().
  void AfterStep(const dynamics::World& world);

  const std::vector<WrenchSeries>& wrenches() const { return wrenches_; }
  const WrenchSeries& Wrench(const std::string& geometry) const;
  const EnergySeries& energy() const { return energy_; }
  const RecorderOptions& options() const { return options_; }

  // Writes <group>/<geometry>/{time, force, torque, position, contacts} and <group>/energy/...
  void Write(io::Group& group) const;
  // Checkpoint: the series and the running sums.
  void Save(io::Group& group) const;
  void Restore(const io::Group& group);

 private:
  RecorderOptions options_;
  std::int64_t next_sample_ = 1;  // index k of the next sample time k / rate
  int steps_in_interval_ = 0;
  std::vector<Vec3> sum_force_, sum_torque_;
  std::vector<std::int64_t> sum_contacts_;
  std::vector<WrenchSeries> wrenches_;
  EnergySeries energy_;
};

}  // namespace seedbed::sensors
