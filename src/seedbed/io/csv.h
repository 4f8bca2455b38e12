// CSV input and output for packings, measured penetrometer curves and fit results.
//
// Reading: the first line that is neither blank nor a comment ('#' as its first non-blank
// character) is the header; every later non-comment, non-blank line is a row with exactly as many
// fields. Fields are trimmed; a field may be double-quoted ("a, b" with "" for a quote). Columns
// are numeric unless listed in CsvOptions::string_columns. Errors name the file, line and column:
//   "bed.csv:17: column 'radius_m': 'abc' is not a number"
//   "bed.csv: missing column 'radius_m' (header: x_m, y_m, z_m, r_m)"
//
// Writing: numbers are written with "%.17g", which reads back to the identical double.
#pragma once

#include <cstddef>
#include <fstream>
#include <initializer_list>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace seedbed::io {

struct CsvOptions {
  // Columns kept as text; all other columns must hold numbers.
  std::vector<std::string> string_columns{};
  // Columns that must be present; a missing one is an error naming the header found.
  std::vector<std::string> required{};
  char delimiter = ',';
  // Accept "nan"/"inf" in numeric columns (rejected by default: a packing with NaN is bad input).
  bool allow_non_finite = false;
};

class CsvTable {
 public:
  const std::string& Origin() const { return origin_; }
  const std::vector<std::string>& Header() const { return header_; }
  std::size_t Rows() const { return lines_.size(); }
  bool Has(std::string_view column) const;
  // Error naming the header if the column is missing or of the other kind.
  const std::vector<double>& Numbers(std::string_view column) const;
  const std::vector<std::string>& Strings(std::string_view column) const;
  // Line number (1-based) in the source of data row `row`, for messages from later checks:
  // StrCat(t.Origin(), ":", t.LineOf(i), ": radius_m = -1: must be > 0").
  std::size_t LineOf(std::size_t row) const { return lines_.at(row); }

 private:
  friend CsvTable ParseCsv(std::string_view, const std::string&, const CsvOptions&);
  std::string HeaderText() const;

  std::string origin_;
  std::vector<std::string> header_;
  std::map<std::string, std::vector<double>, std::less<>> numbers_;
  std::map<std::string, std::vector<std::string>, std::less<>> strings_;
  std::vector<std::size_t> lines_;
};

// Parses CSV text; `origin` names it in messages (usually the file name).
CsvTable ParseCsv(std::string_view text, const std::string& origin, const CsvOptions& options = {});
// Reads a CSV file; Error if it cannot be read.
CsvTable ReadCsv(const std::string& path, const CsvOptions& options = {});

// "%.17g": the shortest printf form that always reads back to the same double.
std::string FormatDouble(double value);

// Writes a CSV file atomically: rows go to a temporary file that Close() renames over `path`.
// Destroying the writer without Close() (an exception unwinding) discards the temporary and
// leaves any earlier file at `path` untouched.
class CsvWriter {
 public:
  // Writes each comment as a "# ..." line, then the header.
  CsvWriter(const std::string& path, const std::vector<std::string>& header,
            const std::vector<std::string>& comments = {});
  ~CsvWriter();
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;

  // A row of numbers, one per header column.
  void Row(std::span<const double> values);
  void Row(std::initializer_list<double> values) {
    Row(std::span<const double>(values.begin(), values.size()));
  }
  // A row of preformatted cells (quoted when they contain the delimiter, a quote or '#').
  void TextRow(const std::vector<std::string>& cells);
  // Flushes, closes and renames into place; Error if any write failed.
  void Close();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace seedbed::io
