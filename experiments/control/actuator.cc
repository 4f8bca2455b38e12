#include "experiments/control/actuator.h"

#include <algorithm>
#include <cmath>

#include "seedbed/core/config.h"
#include "seedbed/core/error.h"
#include "seedbed/io/h5.h"

namespace seedbed::experiments {

CylinderOptions CylinderOptions::FromConfig(const Config& node) {
  CylinderOptions o;
  o.rod_speed_mmps = node.Positive("rod_speed_mmps", o.rod_speed_mmps);
  o.drive_force_N = node.Positive("drive_force_N", o.drive_force_N);
  o.rod_min_mm = node.Get<double>("rod_min_mm", o.rod_min_mm);
  o.rod_max_mm = node.Get<double>("rod_max_mm", o.rod_max_mm);
  Config linkage = node.ChildOrEmpty("linkage");
  o.rod_ref_mm = linkage.Get<double>("rod_ref_mm", o.rod_ref_mm);
  o.height_at_ref_mm = linkage.Get<double>("height_at_ref_mm", o.height_at_ref_mm);
  o.height_per_rod_mm = linkage.Get<double>("height_per_rod_mm", o.height_per_rod_mm);
  try {
    o.Validate();
  } catch (const Error& e) {
    Fail(node.Origin(), ": ", node.Path(), ": ", e.what());
  }
  return o;
}

void CylinderOptions::Validate() const {
  if (!(rod_speed_mmps > 0)) Fail("rod_speed_mmps = ", rod_speed_mmps, ": must be > 0");
  if (!(drive_force_N > 0)) Fail("drive_force_N = ", drive_force_N, ": must be > 0");
  if (!(rod_max_mm > rod_min_mm)) {
    Fail("rod_max_mm = ", rod_max_mm, ": must be > rod_min_mm = ", rod_min_mm);
  }
  if (height_per_rod_mm == 0 || !std::isfinite(height_per_rod_mm)) {
    Fail("linkage.height_per_rod_mm = ", height_per_rod_mm, ": must be nonzero");
  }
}

ElectricCylinder::ElectricCylinder(const CylinderOptions& options, double initial_rod_mm)
    : options_(options), rod_mm_(initial_rod_mm) {
  options_.Validate();
  if (!(initial_rod_mm >= options_.rod_min_mm && initial_rod_mm <= options_.rod_max_mm)) {
    Fail("initial rod position ", initial_rod_mm, " mm lies outside the rod limits [",
         options_.rod_min_mm, ", ", options_.rod_max_mm, "] mm");
  }
}

void ElectricCylinder::Command(double drive_s) {
  SEEDBED_ASSERT(std::isfinite(drive_s));
  remaining_s_ = drive_s;
}

bool ElectricCylinder::AtLimit() const {
  return rod_mm_ <= options_.rod_min_mm || rod_mm_ >= options_.rod_max_mm;
}

void ElectricCylinder::Advance(double dt_s, double load_N) {
  stalled_ = false;
  if (remaining_s_ == 0 || dt_s <= 0) return;
  const double run_s = std::min(std::abs(remaining_s_), dt_s);
  const bool deeper = remaining_s_ > 0;
  remaining_s_ = deeper ? remaining_s_ - run_s : remaining_s_ + run_s;
  if (std::abs(remaining_s_) < 1e-12) remaining_s_ = 0;
  if (deeper && load_N > options_.drive_force_N) {
    stalled_ = true;
    return;
  }
  const int direction = deeper ? options_.DeeperRodDirection() : -options_.DeeperRodDirection();
  rod_mm_ = std::clamp(rod_mm_ + direction * options_.rod_speed_mmps * run_s, options_.rod_min_mm,
                       options_.rod_max_mm);
}

void ElectricCylinder::Save(io::Group& group) const {
  group.SetAttribute("rod_mm", rod_mm_);
  group.SetAttribute("remaining_s", remaining_s_);
  group.SetAttribute("stalled", static_cast<std::int64_t>(stalled_));
}

void ElectricCylinder::Restore(const io::Group& group) {
  rod_mm_ = group.Attribute<double>("rod_mm");
  remaining_s_ = group.Attribute<double>("remaining_s");
  stalled_ = group.Attribute<std::int64_t>("stalled") != 0;
  if (!(rod_mm_ >= options_.rod_min_mm && rod_mm_ <= options_.rod_max_mm)) {
    Fail(group.FileName(), ": ", group.Path(), ": rod position ", rod_mm_,
         " mm outside the configured limits");
  }
}

}  // namespace seedbed::experiments
