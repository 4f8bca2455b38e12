// The figures of the compaction scenario (PNG, matplotlib with the Agg backend), drawn by
// scripts/plot_pass.py and scripts/plot_sweep.py run with Debian's interpreter through
// core/process.h. Each figure shows the paper's fitted curves (SPEC section 4) for comparison.
//
//   PlotPass (a `seedbed compact` file):  fig6_fn.png            Fn(t), window t0..t3, Fn0
//                                         fig8_probe_force.png   Fp(t) of one probe and the mean
//   PlotSweep (a `seedbed sweep` file):   fig7a_fn0_vs_depth.png fig7b_fn0_vs_speed.png
//                                         fig9a_sc_vs_depth.png  fig9b_sc_vs_speed.png
//                                         fig10_sc_vs_fn0.png
//
// Both create `out_dir` and return the PNGs written. Error, with the script's own output, if
// the interpreter or script is missing, the script fails, or a figure was not written; also if
// the input has nothing to draw (a pass without its /compaction group, a sweep without finished
// points).
#pragma once

#include <string>
#include <vector>

namespace seedbed::scenario {

std::vector<std::string> PlotPass(const std::string& pass_h5, const std::string& out_dir);
std::vector<std::string> PlotSweep(const std::string& sweep_h5, const std::string& out_dir);

inline constexpr const char* kPassFigures[] = {"fig6_fn.png", "fig8_probe_force.png"};
inline constexpr const char* kSweepFigures[] = {"fig7a_fn0_vs_depth.png", "fig7b_fn0_vs_speed.png",
                                                "fig9a_sc_vs_depth.png", "fig9b_sc_vs_speed.png",
                                                "fig10_sc_vs_fn0.png"};

}  // namespace seedbed::scenario
