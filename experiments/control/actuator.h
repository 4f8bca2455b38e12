// The electric cylinder that sets the roller height (paper section 2.1, SPEC section 5), and the
// linkage from its rod position to the roller height.
//
// - Rod position z [mm]: distance from the cylinder base to the rod top (the paper's coordinate),
//   kept within [rod_min_mm, rod_max_mm]; the rod stops at a limit.
// - The rod moves at rod_speed_mmps (5 mm/s) while a drive is in progress; a drive is a signed
//   time in seconds at full speed (+ = deeper), and a new command replaces the remaining time.
// - Driving force drive_force_N (5000 N): while pushing the roller deeper against a measured soil
//   force above it, the rod stalls (the motor runs, the drive time elapses, the rod stays).
// - Linkage: roller height y = height_at_ref_mm + height_per_rod_mm * (z - rod_ref_mm), y the
//   height of the roller bottom above the nominal soil surface [mm] (negative: below it; -y is
//   the nominal compaction depth h). In the field trials larger z gave lower compactness
//   (Table 2: z = 310 mm gives the lowest SC) and z = 260 ... 310 mm spans 50 mm of depth, so
//   the default height_per_rod_mm is +1: larger z -> roller higher -> shallower.
#pragma once

namespace seedbed {
class Config;
}
namespace seedbed::io {
class Group;
}

namespace seedbed::experiments {

struct CylinderOptions {
  double rod_speed_mmps = 5.0;    // [mm/s], > 0
  double drive_force_N = 5000.0;  // [N], > 0
  double rod_min_mm = 200.0;      // [mm]
  double rod_max_mm = 360.0;      // [mm], > rod_min_mm
  double rod_ref_mm = 285.0;      // rod position at which the linkage is referenced [mm]
  // Roller-bottom height at rod_ref_mm [mm]; the default is the Table 2 fit (docs/control.md).
  double height_at_ref_mm = -49.8;
  double height_per_rod_mm = 1.0;  // dy/dz [-], nonzero

  // Reads the `actuator:` mapping (keys as above, the linkage under `linkage:`).
  static CylinderOptions FromConfig(const Config& node);
  void Validate() const;  // throws seedbed::Error naming the option

  double RollerHeight_mm(double rod_mm) const {
    return height_at_ref_mm + height_per_rod_mm * (rod_mm - rod_ref_mm);
  }
  double RodForHeight_mm(double height_mm) const {
    return rod_ref_mm + (height_mm - height_at_ref_mm) / height_per_rod_mm;
  }
  // Rod direction (+1: z grows, -1: z shrinks) that lowers the roller.
  int DeeperRodDirection() const { return height_per_rod_mm > 0 ? -1 : 1; }
};

class ElectricCylinder {
 public:
  // Throws seedbed::Error if initial_rod_mm lies outside the rod limits.
  ElectricCylinder(const CylinderOptions& options, double initial_rod_mm);

  // Starts a drive of |drive_s| seconds (+ deeper, - shallower), replacing any in progress.
  void Command(double drive_s);
  // Advances time by dt_s. `load_N` is the measured soil force on the roller (stall check).
  void Advance(double dt_s, double load_N);

  double Rod_mm() const { return rod_mm_; }
  double RollerHeight_mm() const { return options_.RollerHeight_mm(rod_mm_); }
  // Remaining drive time, signed [s].
  double RemainingDrive_s() const { return remaining_s_; }
  bool Stalled() const { return stalled_; }
  bool AtLimit() const;
  const CylinderOptions& Options() const { return options_; }
  // Checkpoints: rod position, remaining drive and stall flag.
  void Save(io::Group& group) const;
  void Restore(const io::Group& group);

 private:
  CylinderOptions options_;
  double rod_mm_;
  double remaining_s_ = 0;
  bool stalled_ = false;
};

}  // namespace seedbed::experiments
