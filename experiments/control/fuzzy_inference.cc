#include "experiments/control/fuzzy_inference.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include "seedbed/core/config.h"
#include "seedbed/core/error.h"

namespace seedbed::experiments {

namespace {
constexpr std::array<std::string_view, kNumLabels> kNames = {"NB", "NM", "NS", "ZO",
                                                             "PS", "PM", "PB"};
}  // namespace

std::string_view LabelName(Label l) {
  int i = LabelIndex(l);
  SEEDBED_ASSERT(i >= 0 && i < kNumLabels);
  return kNames[static_cast<std::size_t>(i)];
}

Label ParseLabel(std::string_view text, std::string_view where) {
  for (int i = 0; i < kNumLabels; ++i) {
    if (text == kNames[static_cast<std::size_t>(i)]) return LabelAt(i);
  }
  Fail(where, ": unknown fuzzy label '", text, "' (expected one of NB NM NS ZO PS PM PB)");
}

RuleTable PaperRuleTable() {
  using enum Label;
  return {{
      // ec:  NB   NM   NS   ZO   PS   PM   PB        e:
      {{kPB, kPB, kPM, kPM, kPS, kPS, kZO}},  // NB
      {{kPB, kPM, kPM, kPM, kPS, kZO, kZO}},  // NM
      {{kPM, kPM, kPM, kZO, kZO, kNM, kNM}},  // NS
      {{kPM, kPM, kPS, kZO, kNS, kNM, kNM}},  // ZO
      {{kPS, kPS, kZO, kZO, kNS, kNM, kNM}},  // PS
      {{kZO, kZO, kNS, kNM, kNM, kNM, kNB}},  // PM
      {{kZO, kNS, kNS, kNM, kNM, kNB, kNB}},  // PB
  }};
}

RuleTable ParseRuleTable(const Config& list) {
  const std::string where = list.Origin() + ": " + list.Path();
  if (!list.IsSequence() || list.Size() == 0) {
    Fail(where, ": the rule table is empty (need 7 rows e = NB..PB of 7 labels ec = NB..PB)");
  }
  if (list.Size() != static_cast<std::size_t>(kNumLabels)) {
    Fail(where, ": the rule table has ", list.Size(), " rows, need 7 (e = NB..PB)");
  }
  RuleTable rules{};
  for (int i = 0; i < kNumLabels; ++i) {
    Config row = list.Element(static_cast<std::size_t>(i));
    const std::string row_where = StrCat(where, ".", i, " (e = ", kNames[i], ")");
    std::string text;
    try {
      text = row.As<std::string>();
    } catch (const Error&) {
      Fail(row_where, ": a row must be a string of 7 labels such as \"PB PB PM PM PS PS ZO\"");
    }
    std::istringstream in(text);
    std::vector<std::string> cells;
    for (std::string cell; in >> cell;) cells.push_back(cell);
    if (cells.size() != static_cast<std::size_t>(kNumLabels)) {
      Fail(row_where, ": '", text, "' has ", cells.size(), " labels, need 7 (ec = NB..PB)");
    }
    for (int j = 0; j < kNumLabels; ++j) {
      rules[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)] =
          ParseLabel(cells[static_cast<std::size_t>(j)], row_where);
    }
  }
  return rules;
}

std::array<std::string, kNumLabels> FormatRuleTable(const RuleTable& rules) {
  std::array<std::string, kNumLabels> rows;
  for (int i = 0; i < kNumLabels; ++i) {
    std::string& row = rows[static_cast<std::size_t>(i)];
    for (int j = 0; j < kNumLabels; ++j) {
      if (j > 0) row += ' ';
      row += LabelName(rules[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)]);
    }
  }
  return rows;
}

std::array<double, kNumLabels> Memberships(double x) {
  SEEDBED_ASSERT(std::isfinite(x));
  std::array<double, kNumLabels> mu{};
  // Saturation: the shoulders NB (x <= -3) and PB (x >= 3) are 1 beyond the universe.
  const double c = std::clamp(x, -3.0, 3.0);
  const double shifted = c + 3.0;  // 0 ... 6
  const int lo = std::min(static_cast<int>(std::floor(shifted)), kNumLabels - 2);
  const double frac = shifted - lo;
  mu[static_cast<std::size_t>(lo)] = 1.0 - frac;
  mu[static_cast<std::size_t>(lo + 1)] = frac;
  return mu;
}

Label LabelOf(double h) {
  SEEDBED_ASSERT(std::isfinite(h));
  const double a = std::min(std::abs(h), 3.0);
  // Nearest peak, ties (a = k + 0.5) towards ZO.
  const int k = static_cast<int>(std::ceil(a - 0.5));
  return static_cast<Label>(h < 0 ? -k : k);
}

Inference FuzzyInference::Evaluate(double e_n, double ec_n) const {
  const auto mu_e = Memberships(e_n);
  const auto mu_ec = Memberships(ec_n);
  double num = 0, den = 0;
  for (std::size_t i = 0; i < kNumLabels; ++i) {
    if (mu_e[i] == 0) continue;
    for (std::size_t j = 0; j < kNumLabels; ++j) {
      const double w = std::min(mu_e[i], mu_ec[j]);
      if (w == 0) continue;
      num += w * LabelCentre(rules_[i][j]);
      den += w;
    }
  }
  SEEDBED_ASSERT(den > 0);
  Inference out;
  out.value = num / den;
  out.label = LabelOf(out.value);
  out.strength_sum = den;
  return out;
}

}  // namespace seedbed::experiments
