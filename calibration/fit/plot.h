// The PNGs of `seedbed fit --plot DIR`: data, fitted curves (with their 2-standard-error band)
// and the paper's curves side by side, drawn by scripts/plot_fit.py (matplotlib, Agg backend)
// run with Debian's interpreter (PlotPython(), /usr/bin/python3 by default) through the shared
// child-process helper of core/process.h.
//
// PlotSweepFit writes DIR/plot_data.json (every curve evaluated here, so that the script only
// draws; docs/fit.md describes it), runs the script on it, and returns the PNGs written:
//   DIR/fn0_vs_depth.png  DIR/sc_vs_depth.png  DIR/fn0_vs_speed.png  DIR/sc_vs_fn0.png
// (a figure is left out when its family has no fit). Error, with the script's own output, if
// the interpreter or the script is missing or the script fails.
#pragma once

#include <string>
#include <vector>

#include "calibration/fit/sweep.h"
#include "calibration/fit/sweep_fit.h"
#include "seedbed/core/process.h"

namespace seedbed::calibration {

// The interpreter (core/process.h) and script used by PlotSweepFit.
using seedbed::PlotPython;
// The installed copy next to the executable (<prefix>/share/seedbed/plot_fit.py) if present,
// else the source tree's scripts/plot_fit.py.
std::string PlotScript();

// The plot input as JSON text (what PlotSweepFit writes to DIR/plot_data.json).
std::string PlotDataJson(const Sweep& sweep, const SweepFit& fit);

struct PlotOptions {
  std::string python = PlotPython();  // absolute path of the interpreter
  std::string script = PlotScript();
};

std::vector<std::string> PlotSweepFit(const Sweep& sweep, const SweepFit& fit,
                                      const std::string& out_dir, const PlotOptions& options = {});

}  // namespace seedbed::calibration
