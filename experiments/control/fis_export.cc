#include "experiments/control/fis_export.h"

#include <sstream>

#include "seedbed/core/version.h"

namespace seedbed::experiments {

namespace {

constexpr double kOuter = 1e9;  // .fis shoulder vertices, far beyond any scaled input

void FllInput(std::ostringstream& out, const std::string& name, const std::string& description) {
  out << "InputVariable: " << name << "\n";
  out << "  description: " << description << "\n";
  out << "  enabled: true\n";
  out << "  range: -3.000 3.000\n";
  out << "  lock-range: false\n";
  for (int i = 0; i < kNumLabels; ++i) {
    const Label l = LabelAt(i);
    const int c = static_cast<int>(l);
    out << "  term: " << LabelName(l) << ' ';
    if (i == 0) {
      out << "Ramp -2.000 -3.000\n";
    } else if (i == kNumLabels - 1) {
      out << "Ramp 2.000 3.000\n";
    } else {
      out << "Triangle " << c - 1 << ".000 " << c << ".000 " << c + 1 << ".000\n";
    }
  }
}

void FisInput(std::ostringstream& out, int index, const std::string& name) {
  out << "[Input" << index << "]\n";
  out << "Name='" << name << "'\n";
  out << "Range=[-3 3]\n";
  out << "NumMFs=7\n";
  for (int i = 0; i < kNumLabels; ++i) {
    const Label l = LabelAt(i);
    const int c = static_cast<int>(l);
    out << "MF" << i + 1 << "='" << LabelName(l) << "':";
    if (i == 0) {
      out << "'trapmf',[" << -kOuter << " " << -kOuter << " -3 -2]\n";
    } else if (i == kNumLabels - 1) {
      out << "'trapmf',[2 3 " << kOuter << " " << kOuter << "]\n";
    } else {
      out << "'trimf',[" << c - 1 << " " << c << " " << c + 1 << "]\n";
    }
  }
  out << "\n";
}

}  // namespace

std::string ExportFll(const FuzzyOptions& options) {
  std::ostringstream out;
  out.precision(10);
  out << "# seedbed " << kVersion << ": the compact-force fuzzy controller (docs/control.md)\n";
  out << "# Inputs are normalised: e = ke * (F - F0), ec = kec * (e(t) - e(t-1)) in force units,\n";
  out << "# with ke = " << options.ke_per_N << " 1/N and kec = " << options.kec_per_N << " 1/N.\n";
  out << "# Output h > 0: press the roller deeper. Label = output set nearest to h.\n";
  out << "Engine: seedbed_compact_force\n";
  out << "description: two-input fuzzy controller of the compact force (Zhao et al. 2020, "
         "Table 1)\n";
  FllInput(out, "e", "scaled force error");
  FllInput(out, "ec", "scaled change of the force error per sample");
  out << "OutputVariable: h\n";
  out << "  description: roller depth change, + deeper\n";
  out << "  enabled: true\n";
  out << "  range: -3.000 3.000\n";
  out << "  lock-range: false\n";
  out << "  aggregation: none\n";
  out << "  defuzzifier: WeightedAverage TakagiSugeno\n";
  out << "  default: nan\n";
  out << "  lock-previous: false\n";
  for (int i = 0; i < kNumLabels; ++i) {
    const Label l = LabelAt(i);
    out << "  term: " << LabelName(l) << " Constant " << static_cast<int>(l) << ".000\n";
  }
  out << "RuleBlock: table1\n";
  out << "  enabled: true\n";
  out << "  conjunction: Minimum\n";
  out << "  disjunction: none\n";
  out << "  implication: none\n";
  out << "  activation: General\n";
  for (int i = 0; i < kNumLabels; ++i) {
    for (int j = 0; j < kNumLabels; ++j) {
      out << "  rule: if e is " << LabelName(LabelAt(i)) << " and ec is " << LabelName(LabelAt(j))
          << " then h is "
          << LabelName(options.rules[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)])
          << "\n";
    }
  }
  return out.str();
}

std::string ExportFis(const FuzzyOptions& options) {
  std::ostringstream out;
  out.precision(10);
  out << "[System]\n";
  out << "Name='seedbed_compact_force'\n";
  out << "Type='sugeno'\n";
  out << "Version=2.0\n";
  out << "NumInputs=2\n";
  out << "NumOutputs=1\n";
  out << "NumRules=" << kNumLabels * kNumLabels << "\n";
  out << "AndMethod='min'\n";
  out << "OrMethod='max'\n";
  out << "ImpMethod='prod'\n";
  out << "AggMethod='sum'\n";
  out << "DefuzzMethod='wtaver'\n\n";
  FisInput(out, 1, "e");
  FisInput(out, 2, "ec");
  out << "[Output1]\n";
  out << "Name='h'\n";
  out << "Range=[-3 3]\n";
  out << "NumMFs=7\n";
  for (int i = 0; i < kNumLabels; ++i) {
    const Label l = LabelAt(i);
    out << "MF" << i + 1 << "='" << LabelName(l) << "':'constant',[" << static_cast<int>(l)
        << "]\n";
  }
  out << "\n[Rules]\n";
  for (int i = 0; i < kNumLabels; ++i) {
    for (int j = 0; j < kNumLabels; ++j) {
      const Label h = options.rules[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)];
      out << i + 1 << " " << j + 1 << ", " << LabelIndex(h) + 1 << " (1) : 1\n";
    }
  }
  return out.str();
}

}  // namespace seedbed::experiments
