// A sweep of compaction runs over forward speed and compaction depth, one row per run: the
// input of `seedbed fit` (docs/fit.md, "Input").
//
// Two file formats carry the same columns:
//   CSV   header speed_mps,depth_mm,Fn0_N,SC_kPa[,SC_std_kPa][,Fn0_std_N]; other columns ignored
//   HDF5  group /results with 1-D float64 datasets of one length: speed_mps, depth_mm, Fn0_N,
//         SC_kPa, and optionally SC_std_kPa and Fn0_std_N
// Units: speed in m/s, depth in mm (initial soil surface to roller bottom), Fn0 in N for the
// 1100 mm roller, SC in kPa. The optional *_std columns are the 1-sigma uncertainty of Fn0 and SC
// at each run; when present they weight the fits of that quantity.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace seedbed::calibration {

struct Sweep {
  std::string origin;  // file the sweep came from, for messages
  std::vector<double> speed_mps;
  std::vector<double> depth_mm;
  std::vector<double> fn0_N;
  std::vector<double> sc_kPa;
  std::vector<double> sc_std_kPa;  // empty, or one value > 0 per row
  std::vector<double> fn0_std_N;   // empty, or one value > 0 per row
  // Where row i came from ("sweep.csv:7", "sweep.h5: /results index 3"); empty for built sweeps.
  std::vector<std::string> row_origin;

  std::size_t Size() const { return speed_mps.size(); }
  // "sweep.csv:7" for messages: row_origin[i], or "<origin> row i".
  std::string Where(std::size_t row) const;
};

// Checks lengths, finiteness and ranges (speed > 0, depth >= 0, std > 0); Error naming the row
// and column otherwise.
void ValidateSweep(const Sweep& sweep);

// Readers; each validates what it read. Errors name the file, line or index, and column.
Sweep ReadSweepCsv(const std::string& path);
Sweep ReadSweepH5(const std::string& path);
// HDF5 when the file starts with the HDF5 signature, CSV otherwise.
Sweep ReadSweep(const std::string& path);
// True when the file starts with the HDF5 signature; Error if it cannot be opened.
bool IsHdf5File(const std::string& path);

}  // namespace seedbed::calibration
