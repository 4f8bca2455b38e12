// The controller interface of the closed-loop experiments (DESIGN decision 7: pure controllers).
// A controller knows nothing of the simulator: once per sample period it receives the measured
// compact force and the set point and answers with an optional rod drive command.
//
// Sign convention: a positive drive means "press the roller deeper". Force below the set point
// (e = F - F0 < 0) therefore leads, sooner or later, to a positive drive. The actuator maps
// "deeper" onto the rod direction through its linkage (actuator.h).
#pragma once

#include <limits>
#include <memory>
#include <optional>
#include <string>

namespace seedbed {
class Config;
}
namespace seedbed::io {
class Group;
}

namespace seedbed::experiments {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct ControlInput {
  double time_s = 0;      // sample time [s]
  double force_N = 0;     // measured compact force F(t) (sum of the sensors) [N]
  double setpoint_N = 0;  // F0 at this sample [N]
};

struct ControlOutput {
  // A new drive to start now: signed seconds at full rod speed, + = deeper. It replaces any
  // drive still in progress. nullopt: leave the actuator as it is.
  std::optional<double> drive_s;
  // What the controller saw and decided, for the time series (NaN where it does not apply).
  double e_N = kNaN;       // e = F - F0
  double ec_N = kNaN;      // ec = e(t) - e(t - 1)
  double e_norm = kNaN;    // scaled e on the normalised universe
  double ec_norm = kNaN;   // scaled ec
  double output = kNaN;    // fuzzy: defuzzified value in [-3, 3]; PID: duty in [-1, 1]
  int label = 0;           // fuzzy: output label -3 (NB) ... 3 (PB); 0 otherwise
  double weight_s = kNaN;  // fuzzy: this sample's weight C
  double c0_s = kNaN;      // fuzzy: rolling C0
};

class Controller {
 public:
  virtual ~Controller() = default;
  // "fuzzy", "pid", "constant".
  virtual std::string Name() const = 0;
  // The sample period the controller was designed for [s]; the closed loop calls Update at it.
  virtual double SamplePeriod_s() const = 0;
  // One sample. The first call after construction or Reset has no previous error: ec = 0.
  virtual ControlOutput Update(const ControlInput& input) = 0;
  virtual void Reset() = 0;
  // Checkpoints: the state that Update carries from sample to sample (previous error, windows,
  // integrals), written into and read back from `group`, so that a resumed run continues to the
  // bit. Restore throws seedbed::Error if the group holds another controller's state.
  virtual void Save(io::Group& group) const = 0;
  virtual void Restore(const io::Group& group) = 0;
};

// Never moves the rod: the paper's constant-position (constant compaction depth) method. It still
// reports e against the set point when one is given.
class ConstantPositionController final : public Controller {
 public:
  explicit ConstantPositionController(double sample_period_s);
  std::string Name() const override { return "constant"; }
  double SamplePeriod_s() const override { return dt_; }
  ControlOutput Update(const ControlInput& input) override;
  void Reset() override { have_previous_ = false; }
  void Save(io::Group& group) const override;
  void Restore(const io::Group& group) override;

 private:
  double dt_;
  double previous_e_ = 0;
  bool have_previous_ = false;
};

// Builds the controller a `controller:` mapping describes:
//   type: fuzzy | pid | constant, sample_period_s, and the `fuzzy:` or `pid:` options.
// Unknown types and bad values throw seedbed::Error naming the key.
std::unique_ptr<Controller> MakeController(const Config& node);

// Throws seedbed::Error unless `group` holds the state of a controller called `name`.
void CheckControllerState(const io::Group& group, const std::string& name);

}  // namespace seedbed::experiments
