// The paper's two-input fuzzy inference (paper section 2.3, SPEC section 5), on normalised
// universes. Pure: no state, no I/O.
//
// Inputs e_N and ec_N are the force error and its change after scaling (FuzzyController applies
// the scaling factors). Each input has seven fuzzy sets NB, NM, NS, ZO, PS, PM, PB: triangles with
// peaks at -3, -2, ..., 3 and half-width 1 (neighbours cross at 0.5), so the memberships of any
// value sum to 1. The outer sets are shoulders: NB is 1 for every x <= -3 and PB is 1 for every
// x >= 3, so inputs beyond the universe saturate.
//
// Inference, exactly:
//   1. memberships mu_e[i] = mu_i(e_N), mu_ec[j] = mu_j(ec_N), i, j over the seven sets;
//   2. rule strength w_ij = min(mu_e[i], mu_ec[j]) (min for AND) for every cell of the 7 x 7
//      rule table "if e is i and ec is j then h is rule(i, j)";
//   3. weighted-average defuzzification: h = sum_ij w_ij * centre(rule(i, j)) / sum_ij w_ij, where
//      centre(label) is the peak (= centroid) of the output triangle, -3 ... 3. Rules sharing an
//      output set add their strengths (no max-aggregation). sum w_ij > 0 for every input, since at
//      least one set of each input has membership >= 0.5;
//   4. the output label is the output set in which h has the highest membership (output sets are
//      the same seven triangles on [-3, 3]): the nearest peak; at an exact tie (|h - k| = 0.5) the
//      set nearer ZO, so that ties never move the roller more.
// Positive output means "press deeper" (force below the set point gives e < 0 and, through the
// table, a positive output).
#pragma once

#include <array>
#include <string>
#include <string_view>

namespace seedbed {
class Config;
}

namespace seedbed::experiments {

// The seven linguistic labels, valued by their peak on the normalised universe.
enum class Label : int { kNB = -3, kNM = -2, kNS = -1, kZO = 0, kPS = 1, kPM = 2, kPB = 3 };
inline constexpr int kNumLabels = 7;

// 0 for NB ... 6 for PB.
constexpr int LabelIndex(Label l) { return static_cast<int>(l) + 3; }
constexpr Label LabelAt(int index) { return static_cast<Label>(index - 3); }
constexpr double LabelCentre(Label l) { return static_cast<double>(static_cast<int>(l)); }
std::string_view LabelName(Label l);
// "NB" ... "PB" (exact, upper case); throws seedbed::Error naming `where` otherwise.
Label ParseLabel(std::string_view text, std::string_view where);

// rule[i][j]: output for e in set i and ec in set j (rows e, columns ec, NB ... PB).
using RuleTable = std::array<std::array<Label, kNumLabels>, kNumLabels>;

// The paper's Table 1 (SPEC section 5), asymmetries included.
RuleTable PaperRuleTable();
// A rule table from a config list of seven rows, each a string of seven labels separated by
// spaces ("PB PB PM PM PS PS ZO"), rows e = NB ... PB, columns ec = NB ... PB. An empty list, a
// row count or row length other than 7, or an unknown label throws seedbed::Error naming the row.
RuleTable ParseRuleTable(const Config& list);
// The table as seven such strings (for the resolved config and the exports).
std::array<std::string, kNumLabels> FormatRuleTable(const RuleTable& rules);

// Memberships of x in the seven input sets (index 0 = NB), with saturating shoulders.
std::array<double, kNumLabels> Memberships(double x);

// The output set with the highest membership of a defuzzified value (rule 4 above).
Label LabelOf(double h);

struct Inference {
  double value = 0;          // defuzzified output h in [-3, 3]
  Label label = Label::kZO;  // its label
  double strength_sum = 0;   // sum of rule strengths (> 0)
};

class FuzzyInference {
 public:
  explicit FuzzyInference(const RuleTable& rules) : rules_(rules) {}
  // Normalised inputs; any finite value (beyond +-3 saturates).
  Inference Evaluate(double e_n, double ec_n) const;
  const RuleTable& Rules() const { return rules_; }

 private:
  RuleTable rules_;
};

}  // namespace seedbed::experiments
