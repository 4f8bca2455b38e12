#include "calibration/calibrate/measurements.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "calibration/fit/response_surface.h"
#include "seedbed/io/csv.h"

namespace seedbed::calibration {

const char* QuantityName(Quantity q) { return q == Quantity::kSC ? "SC_kPa" : "Fn0_N"; }
const char* QuantityUnit(Quantity q) { return q == Quantity::kSC ? "kPa" : "N"; }

std::string Condition::Label() const {
  return setpoint ? StrCat("v = ", speed_mps, " m/s, F0 = ", force_setpoint_N, " N")
                  : StrCat("v = ", speed_mps, " m/s, h = ", depth_mm, " mm");
}

bool Measurements::AllStdGiven() const {
  return std::all_of(observations.begin(), observations.end(),
                     [](const Observation& o) { return o.std_given; });
}

std::string Measurements::Label(const Observation& o) const {
  return StrCat(QuantityName(o.quantity), " at ", conditions.at(o.condition).Label());
}

std::vector<PassCondition> Measurements::Passes() const {
  std::vector<PassCondition> out;
  auto add = [&](PassCondition p) {
    if (std::find(out.begin(), out.end(), p) == out.end()) out.push_back(p);
  };
  for (const auto& c : conditions) {
    if (!c.setpoint) add({c.speed_mps, c.depth_mm});
  }
  for (const auto& c : conditions) {
    if (!c.setpoint) continue;
    for (double h : setpoint_depths_mm) add({c.speed_mps, h});
  }
  return out;
}

namespace {

std::string Resolve(const Config& node, const std::string& key, const std::string& path) {
  std::filesystem::path p(path);
  std::error_code ec;
  const std::filesystem::path origin(node.OriginOf(key));
  if (p.is_relative() && std::filesystem::is_regular_file(origin, ec)) {
    p = origin.parent_path() / p;
  }
  return p.string();
}

int AddCondition(Measurements& m, const Condition& c) {
  for (std::size_t i = 0; i < m.conditions.size(); ++i) {
    const Condition& o = m.conditions[i];
    if (o.setpoint == c.setpoint && o.speed_mps == c.speed_mps &&
        (c.setpoint ? o.force_setpoint_N == c.force_setpoint_N : o.depth_mm == c.depth_mm)) {
      return static_cast<int>(i);
    }
  }
  m.conditions.push_back(c);
  return static_cast<int>(m.conditions.size()) - 1;
}

void ReadCsvRows(Measurements& m, const std::string& path, double relative_std) {
  io::CsvOptions options;
  options.required = {"speed_mps", "SC_kPa"};
  options.allow_non_finite = true;
  const io::CsvTable t = io::ReadCsv(path, options);
  const bool has_depth = t.Has("depth_mm"), has_force = t.Has("force_setpoint_N");
  if (!has_depth && !has_force) {
    std::string header;
    for (const auto& h : t.Header()) header += (header.empty() ? "" : ", ") + h;
    Fail(path, ": missing column 'depth_mm' or 'force_setpoint_N' (header: ", header, ")");
  }
  if (t.Rows() == 0) Fail(path, ": no data rows");
  auto column = [&](const char* name) -> const std::vector<double>* {
    return t.Has(name) ? &t.Numbers(name) : nullptr;
  };
  const auto* depth = column("depth_mm");
  const auto* force = column("force_setpoint_N");
  const auto* sc_std = column("SC_std_kPa");
  const auto* fn0 = column("Fn0_N");
  const auto* fn0_std = column("Fn0_std_N");
  const auto& speed = t.Numbers("speed_mps");
  const auto& sc = t.Numbers("SC_kPa");
  for (std::size_t r = 0; r < t.Rows(); ++r) {
    const std::string where = StrCat(path, ":", t.LineOf(r));
    auto finite = [&](const char* name, double v) {
      if (!std::isfinite(v)) Fail(where, ": ", name, " = ", v, ": must be a finite number");
      return v;
    };
    Condition c;
    c.speed_mps = finite("speed_mps", speed[r]);
    if (!(c.speed_mps > 0)) Fail(where, ": speed_mps = ", c.speed_mps, ": must be > 0");
    const bool d = depth && std::isfinite((*depth)[r]);
    const bool f = force && std::isfinite((*force)[r]);
    if (d == f) {
      Fail(where, ": give exactly one of depth_mm and force_setpoint_N (the other nan)");
    }
    if (d) {
      c.depth_mm = (*depth)[r];
      if (!(c.depth_mm >= 0)) Fail(where, ": depth_mm = ", c.depth_mm, ": must be >= 0");
    } else {
      c.setpoint = true;
      c.force_setpoint_N = (*force)[r];
      if (!(c.force_setpoint_N > 0)) {
        Fail(where, ": force_setpoint_N = ", c.force_setpoint_N, ": must be > 0");
      }
    }
    const int ci = AddCondition(m, c);
    auto add = [&](Quantity q, double value, const std::vector<double>* stds,
                   const char* std_name) {
      Observation o;
      o.condition = ci;
      o.quantity = q;
      o.value = finite(QuantityName(q), value);
      o.where = where;
      if (stds && std::isfinite((*stds)[r])) {
        o.std = (*stds)[r];
        o.std_given = true;
        if (!(o.std > 0)) Fail(where, ": ", std_name, " = ", o.std, ": must be > 0");
      } else {
        o.std = relative_std * std::abs(o.value);
        if (!(o.std > 0)) {
          Fail(where, ": ", QuantityName(q), " = ", o.value, " has no ", std_name,
               " and relative_std x |value| is 0: give a std");
        }
      }
      m.observations.push_back(o);
    };
    add(Quantity::kSC, sc[r], sc_std, "SC_std_kPa");
    if (fn0 && std::isfinite((*fn0)[r])) {
      if (c.setpoint) {
        Fail(where, ": Fn0_N on a force_setpoint_N row: the force is the set point (leave nan)");
      }
      add(Quantity::kFn0, (*fn0)[r], fn0_std, "Fn0_std_N");
    }
  }
}

void ReadCurves(Measurements& m, const Config& node, double relative_std) {
  const std::string source = node.Get<std::string>("curves", "paper");
  const ResponseSurface surface =
      source == "paper" ? ResponseSurface::Paper()
                        : ResponseSurface::FromFitJson(Resolve(node, "curves", source));
  m.origin = source == "paper" ? "paper curves" : source;
  const auto speeds = node.Get<std::vector<double>>("speeds_mps", {0.6, 1.0, 1.4});
  const auto depths = node.Get<std::vector<double>>("depths_mm", {20, 40, 60, 80, 100});
  const auto observe = node.Get<std::vector<std::string>>("observe", {"SC_kPa", "Fn0_N"});
  const std::string where = StrCat(node.OriginOf("curves"), ": ", node.Path());
  if (speeds.empty() || depths.empty()) Fail(where, ": speeds_mps and depths_mm must not be empty");
  std::vector<Quantity> quantities;
  for (const auto& q : observe) {
    if (q == "SC_kPa") {
      quantities.push_back(Quantity::kSC);
    } else if (q == "Fn0_N") {
      quantities.push_back(Quantity::kFn0);
    } else {
      Fail(where, ".observe: '", q, "': must be SC_kPa or Fn0_N");
    }
  }
  if (quantities.empty()) Fail(where, ".observe: empty list");
  for (double v : speeds) {
    if (!(v > 0)) Fail(where, ".speeds_mps: ", v, ": must be > 0");
    for (double h : depths) {
      if (!(h > 0)) Fail(where, ".depths_mm: ", h, ": must be > 0 (both curves are 0 at h = 0)");
      Condition c;
      c.speed_mps = v;
      c.depth_mm = h;
      const int ci = AddCondition(m, c);
      for (Quantity q : quantities) {
        Observation o;
        o.condition = ci;
        o.quantity = q;
        o.value = q == Quantity::kSC ? surface.SC_kPa(h, v) : surface.Fn0_N(h, v);
        o.std = relative_std * std::abs(o.value);
        o.where = StrCat(m.origin, " at v = ", v, " m/s, h = ", h, " mm");
        m.observations.push_back(o);
      }
    }
  }
}

}  // namespace

Measurements ReadMeasurements(const Config& root) {
  const Config node = root.Child("measurements");
  Measurements m;
  const double relative_std = node.Positive("relative_std", 0.05);
  m.sc = node.OneOf("sc", "max_of_mean", {"max_of_mean", "mean_of_max"}) == "mean_of_max"
             ? ScDefinition::kMeanOfMax
             : ScDefinition::kMaxOfMean;
  if (node.Has("setpoint_depths_mm")) {
    m.setpoint_depths_mm = node.Require<std::vector<double>>("setpoint_depths_mm");
    std::sort(m.setpoint_depths_mm.begin(), m.setpoint_depths_mm.end());
    for (std::size_t i = 0; i < m.setpoint_depths_mm.size(); ++i) {
      const double h = m.setpoint_depths_mm[i];
      if (!(h > 0) || (i > 0 && h == m.setpoint_depths_mm[i - 1])) {
        Fail(node.OriginOf("setpoint_depths_mm"), ": ", node.KeyPath("setpoint_depths_mm"),
             ": depths must be distinct and > 0");
      }
    }
  }
  if (node.Has("csv") == node.Has("curves")) {
    Fail(root.OriginOf("measurements"),
         ": measurements: give either csv (field data) or curves (target curves)");
  }
  if (node.Has("csv")) {
    const std::string csv = node.Require<std::string>("csv");
    m.origin = Resolve(node, "csv", csv);
    ReadCsvRows(m, m.origin, relative_std);
  } else {
    ReadCurves(m, node, relative_std);
  }
  const bool any_setpoint = std::any_of(m.conditions.begin(), m.conditions.end(),
                                        [](const Condition& c) { return c.setpoint; });
  if (any_setpoint && m.setpoint_depths_mm.size() < 2) {
    Fail(node.OriginOf("setpoint_depths_mm"), ": ", node.KeyPath("setpoint_depths_mm"),
         ": force_setpoint_N rows need at least two depths to find the depth of the set point");
  }
  return m;
}

}  // namespace seedbed::calibration
