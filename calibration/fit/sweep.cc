#include "calibration/fit/sweep.h"

#include <cmath>
#include <cstring>
#include <fstream>

#include "seedbed/core/error.h"
#include "seedbed/io/csv.h"
#include "seedbed/io/h5.h"

namespace seedbed::calibration {

namespace {

constexpr const char* kResultsGroup = "/results";

}  // namespace

std::string Sweep::Where(std::size_t row) const {
  if (row < row_origin.size()) return row_origin[row];
  return StrCat(origin.empty() ? "sweep" : origin, " row ", row);
}

void ValidateSweep(const Sweep& s) {
  const std::size_t n = s.Size();
  const std::string name = s.origin.empty() ? "sweep" : s.origin;
  auto check_size = [&](const std::vector<double>& v, const char* column, bool optional) {
    if (optional && v.empty()) return;
    if (v.size() != n) {
      Fail(name, ": column ", column, " has ", v.size(), " values but speed_mps has ", n);
    }
  };
  check_size(s.depth_mm, "depth_mm", false);
  check_size(s.fn0_N, "Fn0_N", false);
  check_size(s.sc_kPa, "SC_kPa", false);
  check_size(s.sc_std_kPa, "SC_std_kPa", true);
  check_size(s.fn0_std_N, "Fn0_std_N", true);
  if (n == 0) Fail(name, ": the sweep has no rows");
  for (std::size_t i = 0; i < n; ++i) {
    auto finite = [&](const std::vector<double>& v, const char* column) {
      if (!v.empty() && !std::isfinite(v[i])) {
        Fail(s.Where(i), ": ", column, " = ", v[i], ": must be a finite number");
      }
    };
    finite(s.speed_mps, "speed_mps");
    finite(s.depth_mm, "depth_mm");
    finite(s.fn0_N, "Fn0_N");
    finite(s.sc_kPa, "SC_kPa");
    finite(s.sc_std_kPa, "SC_std_kPa");
    finite(s.fn0_std_N, "Fn0_std_N");
    if (!(s.speed_mps[i] > 0)) Fail(s.Where(i), ": speed_mps = ", s.speed_mps[i], ": must be > 0");
    if (!(s.depth_mm[i] >= 0)) {
      Fail(s.Where(i), ": depth_mm = ", s.depth_mm[i], ": must be >= 0");
    }
    if (!s.sc_std_kPa.empty() && !(s.sc_std_kPa[i] > 0)) {
      Fail(s.Where(i), ": SC_std_kPa = ", s.sc_std_kPa[i], ": must be > 0");
    }
    if (!s.fn0_std_N.empty() && !(s.fn0_std_N[i] > 0)) {
      Fail(s.Where(i), ": Fn0_std_N = ", s.fn0_std_N[i], ": must be > 0");
    }
  }
}

Sweep ReadSweepCsv(const std::string& path) {
  io::CsvOptions options;
  options.required = {"speed_mps", "depth_mm", "Fn0_N", "SC_kPa"};
  const io::CsvTable table = io::ReadCsv(path, options);
  Sweep s;
  s.origin = path;
  s.speed_mps = table.Numbers("speed_mps");
  s.depth_mm = table.Numbers("depth_mm");
  s.fn0_N = table.Numbers("Fn0_N");
  s.sc_kPa = table.Numbers("SC_kPa");
  if (table.Has("SC_std_kPa")) s.sc_std_kPa = table.Numbers("SC_std_kPa");
  if (table.Has("Fn0_std_N")) s.fn0_std_N = table.Numbers("Fn0_std_N");
  for (std::size_t i = 0; i < table.Rows(); ++i) {
    s.row_origin.push_back(StrCat(path, ":", table.LineOf(i)));
  }
  ValidateSweep(s);
  return s;
}

Sweep ReadSweepH5(const std::string& path) {
  io::H5File file = io::H5File::OpenRead(path);
  if (!file.IsGroup(kResultsGroup)) {
    Fail(path, ": no group ", kResultsGroup,
         " (a sweep file holds /results/{speed_mps, depth_mm, Fn0_N, SC_kPa}; see docs/fit.md)");
  }
  const io::Group results = file.OpenGroup(kResultsGroup);
  Sweep s;
  s.origin = path;
  s.speed_mps = results.ReadVector<double>("speed_mps");
  const std::size_t n = s.speed_mps.size();
  s.depth_mm = results.ReadVector<double>("depth_mm", n);
  s.fn0_N = results.ReadVector<double>("Fn0_N", n);
  s.sc_kPa = results.ReadVector<double>("SC_kPa", n);
  if (results.Exists("SC_std_kPa")) s.sc_std_kPa = results.ReadVector<double>("SC_std_kPa", n);
  if (results.Exists("Fn0_std_N")) s.fn0_std_N = results.ReadVector<double>("Fn0_std_N", n);
  for (std::size_t i = 0; i < n; ++i) {
    s.row_origin.push_back(StrCat(path, ": ", kResultsGroup, " index ", i));
  }
  ValidateSweep(s);
  return s;
}

bool IsHdf5File(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) Fail(path, ": cannot open the file (", std::strerror(errno), ")");
  char head[8] = {};
  in.read(head, sizeof head);
  static constexpr char kSignature[8] = {'\x89', 'H', 'D', 'F', '\r', '\n', '\x1a', '\n'};
  return in.gcount() == 8 && std::memcmp(head, kSignature, 8) == 0;
}

Sweep ReadSweep(const std::string& path) {
  return IsHdf5File(path) ? ReadSweepH5(path) : ReadSweepCsv(path);
}

}  // namespace seedbed::calibration
