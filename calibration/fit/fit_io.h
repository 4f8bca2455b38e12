// Reading and writing fit results: fit.json (schema "seedbed.fit/1") and the HDF5 group /fit.
// docs/fit.md lists every key. Both writers replace their target atomically where they can:
// WriteFitJson always; WriteFitH5 for a new file (an existing file, e.g. the input sweep, gets
// its /fit group replaced in place and its other groups left untouched).
#pragma once

#include <string>

#include "calibration/fit/sweep_fit.h"

namespace seedbed::calibration {

inline constexpr const char* kFitSchema = "seedbed.fit/1";

// The JSON text of a sweep fit (two-space indent, numbers that read back to the same double).
std::string FitJsonText(const SweepFit& fit);
// Parses FitJsonText output; Error naming the origin and the key for a missing or mistyped key,
// another schema, or malformed JSON.
SweepFit ParseFitJson(const std::string& text, const std::string& origin);

void WriteFitJson(const SweepFit& fit, const std::string& path);
SweepFit ReadFitJson(const std::string& path);

// Writes the group /fit into `path`: a new file if it does not exist, otherwise the existing
// HDF5 file opened read-write with any earlier /fit replaced.
void WriteFitH5(const SweepFit& fit, const std::string& path);

}  // namespace seedbed::calibration
