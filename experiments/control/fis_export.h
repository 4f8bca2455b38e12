// Exports of the fuzzy inference to other engines, so that it can be checked independently and
// reused: a fuzzylite .fll file and a MATLAB Fuzzy Logic Toolbox .fis file. Both describe the
// inference of fuzzy_inference.h exactly, on the normalised universes (inputs e and ec, output
// h; the scaling factors ke, kec are applied outside and recorded in the .fll header):
//   - inputs: NB and PB are saturating shoulders (.fll: Ramp; .fis: trapmf with outer vertices
//     at -/+1e9), NM ... PM triangles;
//   - output: seven constants -3 ... 3 (the centroids of the output triangles), weighted-average
//     defuzzification (.fll: WeightedAverage TakagiSugeno; .fis: Sugeno, wtaver), which is the
//     strength-weighted mean of the centroids;
//   - AND = minimum, one rule per table cell, weight 1.
// The output label (nearest set) and the statistical layer are not part of either format.
#pragma once

#include <string>

#include "experiments/control/fuzzy_controller.h"

namespace seedbed::experiments {

std::string ExportFll(const FuzzyOptions& options);
std::string ExportFis(const FuzzyOptions& options);

}  // namespace seedbed::experiments
