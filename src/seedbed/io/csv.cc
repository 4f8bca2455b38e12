#include "seedbed/io/csv.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <set>
#include <sstream>

#include "seedbed/core/error.h"
#include "seedbed/io/atomic_file.h"

namespace seedbed::io {

namespace {

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) {
    s.remove_suffix(1);
  }
  return s;
}

// Splits one line into fields; quoted fields may hold the delimiter and "" for a quote.
std::vector<std::string> SplitFields(std::string_view line, char delimiter,
                                     const std::string& where) {
  std::vector<std::string> fields;
  std::size_t i = 0;
  while (true) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    std::string field;
    if (i < line.size() && line[i] == '"') {
      ++i;
      bool closed = false;
      while (i < line.size()) {
        if (line[i] == '"') {
          if (i + 1 < line.size() && line[i + 1] == '"') {
            field += '"';
            i += 2;
            continue;
          }
          ++i;
          closed = true;
          break;
        }
        field += line[i++];
      }
      if (!closed) Fail(where, ": unterminated quoted field");
      while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
      if (i < line.size() && line[i] != delimiter) {
        Fail(where, ": text after a closing quote");
      }
    } else {
      const std::size_t end = std::min(line.find(delimiter, i), line.size());
      field = std::string(Trim(line.substr(i, end - i)));
      i = end;
    }
    fields.push_back(std::move(field));
    if (i >= line.size()) break;
    ++i;  // the delimiter
  }
  return fields;
}

bool IsSkipped(std::string_view line) {
  const std::string_view t = Trim(line);
  return t.empty() || t.front() == '#';
}

}  // namespace

bool CsvTable::Has(std::string_view column) const {
  return numbers_.contains(column) || strings_.contains(column);
}

std::string CsvTable::HeaderText() const {
  std::string text;
  for (std::size_t i = 0; i < header_.size(); ++i) text += (i ? ", " : "") + header_[i];
  return text;
}

const std::vector<double>& CsvTable::Numbers(std::string_view column) const {
  if (auto it = numbers_.find(column); it != numbers_.end()) return it->second;
  if (strings_.contains(column)) Fail(origin_, ": column '", column, "' was read as text");
  Fail(origin_, ": missing column '", column, "' (header: ", HeaderText(), ")");
}

const std::vector<std::string>& CsvTable::Strings(std::string_view column) const {
  if (auto it = strings_.find(column); it != strings_.end()) return it->second;
  if (numbers_.contains(column)) Fail(origin_, ": column '", column, "' was read as numbers");
  Fail(origin_, ": missing column '", column, "' (header: ", HeaderText(), ")");
}

CsvTable ParseCsv(std::string_view text, const std::string& origin, const CsvOptions& options) {
  CsvTable table;
  table.origin_ = origin;
  std::size_t header_line = 0;
  std::vector<bool> is_text;
  std::vector<std::vector<double>*> number_cols;
  std::vector<std::vector<std::string>*> string_cols;

  std::size_t pos = 0;
  std::size_t line_no = 0;
  while (pos < text.size()) {
    const std::size_t nl = std::min(text.find('\n', pos), text.size());
    const std::string_view line = text.substr(pos, nl - pos);
    pos = nl + 1;
    ++line_no;
    if (IsSkipped(line)) continue;
    const std::string where = StrCat(origin, ":", line_no);
    std::vector<std::string> fields = SplitFields(line, options.delimiter, where);

    if (header_line == 0) {
      header_line = line_no;
      std::set<std::string> seen;
      for (std::size_t c = 0; c < fields.size(); ++c) {
        if (fields[c].empty()) Fail(where, ": header column ", c + 1, " has no name");
        if (!seen.insert(fields[c]).second) {
          Fail(where, ": header names column '", fields[c], "' twice");
        }
      }
      table.header_ = fields;
      for (const auto& name : table.header_) {
        const bool text_col =
            std::find(options.string_columns.begin(), options.string_columns.end(), name) !=
            options.string_columns.end();
        is_text.push_back(text_col);
        if (text_col) {
          string_cols.push_back(&table.strings_[name]);
          number_cols.push_back(nullptr);
        } else {
          number_cols.push_back(&table.numbers_[name]);
          string_cols.push_back(nullptr);
        }
      }
      for (const auto& name : options.required) {
        if (!table.Has(name)) {
          Fail(origin, ": missing column '", name, "' (header at line ", header_line, ": ",
               table.HeaderText(), ")");
        }
      }
      continue;
    }

    if (fields.size() != table.header_.size()) {
      Fail(where, ": ", fields.size(), " fields, the header (line ", header_line, ") has ",
           table.header_.size());
    }
    for (std::size_t c = 0; c < fields.size(); ++c) {
      if (is_text[c]) {
        string_cols[c]->push_back(std::move(fields[c]));
        continue;
      }
      const std::string& f = fields[c];
      const char* begin = f.data();
      const char* end = f.data() + f.size();
      if (begin != end && *begin == '+') ++begin;
      double value = 0;
      const auto [ptr, ec] = std::from_chars(begin, end, value);
      if (f.empty()) {
        Fail(where, ": column '", table.header_[c], "': empty, expected a number");
      }
      if (ec == std::errc::result_out_of_range) {
        Fail(where, ": column '", table.header_[c], "': '", f, "' is out of the range of double");
      }
      if (ec != std::errc() || ptr != end) {
        Fail(where, ": column '", table.header_[c], "': '", f, "' is not a number");
      }
      if (!options.allow_non_finite && !std::isfinite(value)) {
        Fail(where, ": column '", table.header_[c], "': '", f, "' is not a finite number");
      }
      number_cols[c]->push_back(value);
    }
    table.lines_.push_back(line_no);
  }
  if (header_line == 0) Fail(origin, ": no header line (the file is empty or all comments)");
  return table;
}

CsvTable ReadCsv(const std::string& path, const CsvOptions& options) {
  std::ifstream in(path, std::ios::binary);
  if (!in) Fail(path, ": cannot open CSV file");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) Fail(path, ": read error");
  return ParseCsv(text, path, options);
}

std::string FormatDouble(double value) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", value);
  return buf;
}

struct CsvWriter::Impl {
  explicit Impl(const std::string& path) : atomic(path) {}
  AtomicFile atomic;
  std::ofstream out;
  std::size_t columns = 0;
  bool closed = false;
};

CsvWriter::CsvWriter(const std::string& path, const std::vector<std::string>& header,
                     const std::vector<std::string>& comments)
    : impl_(std::make_unique<Impl>(path)) {
  if (header.empty()) Fail(path, ": CSV header must name at least one column");
  impl_->columns = header.size();
  impl_->out.open(impl_->atomic.TempPath(), std::ios::binary | std::ios::trunc);
  if (!impl_->out) Fail(path, ": cannot create '", impl_->atomic.TempPath(), "'");
  for (const auto& c : comments) {
    if (c.find('\n') != std::string::npos) Fail(path, ": a CSV comment must be one line");
    impl_->out << "# " << c << '\n';
  }
  TextRow(header);
}

CsvWriter::~CsvWriter() = default;

void CsvWriter::Row(std::span<const double> values) {
  if (values.size() != impl_->columns) {
    Fail(impl_->atomic.TargetPath(), ": row of ", values.size(), " values, the header has ",
         impl_->columns);
  }
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i) impl_->out << ',';
    impl_->out << FormatDouble(values[i]);
  }
  impl_->out << '\n';
}

void CsvWriter::TextRow(const std::vector<std::string>& cells) {
  if (cells.size() != impl_->columns) {
    Fail(impl_->atomic.TargetPath(), ": row of ", cells.size(), " cells, the header has ",
         impl_->columns);
  }
  for (std::size_t i = 0; i < cells.size(); ++i) {
    if (i) impl_->out << ',';
    const std::string& c = cells[i];
    if (c.find('\n') != std::string::npos) {
      Fail(impl_->atomic.TargetPath(), ": a CSV cell must not contain a line break");
    }
    const bool quote = c.find_first_of(",\"#") != std::string::npos ||
                       (!c.empty() && (c.front() == ' ' || c.back() == ' '));
    if (!quote) {
      impl_->out << c;
      continue;
    }
    impl_->out << '"';
    for (char ch : c) impl_->out << (ch == '"' ? "\"\"" : std::string(1, ch));
    impl_->out << '"';
  }
  impl_->out << '\n';
}

void CsvWriter::Close() {
  if (impl_->closed) return;
  impl_->out.close();
  if (!impl_->out) Fail(impl_->atomic.TargetPath(), ": write error");
  impl_->atomic.Commit();
  impl_->closed = true;
}

}  // namespace seedbed::io
