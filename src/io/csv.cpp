#include "sagmill/io/csv.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <set>

#include "sagmill/io/atomic_file.hpp"
#include "sagmill/io/error.hpp"

namespace sagmill::io {
namespace {

// Quoted when parse_csv would not read the cell back as it is: a separator, quote or line
// break in it, blanks at either end (trimmed from unquoted cells), a '#' at the start of a
// line (a comment), or a row that would be a blank line (skipped). Found by fuzz_csv's round
// trip (tests/fuzz).
std::string quote_if_needed(std::string_view cell, bool first, bool only) {
  const bool blank_ends = !cell.empty() && (cell.front() == ' ' || cell.front() == '\t' ||
                                            cell.back() == ' ' || cell.back() == '\t');
  const bool comment = first && !cell.empty() && cell.front() == '#';
  const bool blank_line = only && cell.find_first_not_of(" \t\r") == std::string_view::npos;
  if (cell.find_first_of(",\"\n\r") == std::string_view::npos && !blank_ends && !comment &&
      !blank_line) {
    return std::string(cell);
  }
  std::string out = "\"";
  for (const char c : cell) {
    if (c == '"') out += '"';
    out += c;
  }
  out += '"';
  return out;
}

std::string trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(" \t\r");
  return std::string(s.substr(b, e - b + 1));
}

std::vector<std::string> split_line(std::string_view line, const std::string& source,
                                    std::size_t line_no) {
  std::vector<std::string> cells;
  std::string cell;
  bool quoted = false;
  bool was_quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"') {
        if (i + 1 < line.size() && line[i + 1] == '"') {
          cell += '"';
          ++i;
        } else {
          quoted = false;
        }
      } else {
        cell += c;
      }
    } else if (c == '"') {
      quoted = true;
      was_quoted = true;
    } else if (c == ',') {
      cells.push_back(was_quoted ? cell : trim(cell));
      cell.clear();
      was_quoted = false;
    } else {
      cell += c;
    }
  }
  if (quoted) {
    throw InputError(source + ":" + std::to_string(line_no) + ": unterminated quoted cell");
  }
  cells.push_back(was_quoted ? cell : trim(cell));
  return cells;
}

}  // namespace

bool CsvTable::has_column(std::string_view name) const {
  for (const auto& h : header) {
    if (h == name) return true;
  }
  return false;
}

std::size_t CsvTable::column(std::string_view name) const {
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (header[i] == name) return i;
  }
  std::string present;
  for (const auto& h : header)
    present += (present.empty() ? "" : ", ") + h;
  throw InputError(source + ": no column '" + std::string(name) + "'; columns present: " + present);
}

double CsvTable::number(std::size_t row, std::size_t col) const {
  const std::string& cell = rows.at(row).at(col);
  double value = 0.0;
  const char* first = cell.data();
  const char* last = cell.data() + cell.size();
  const auto [ptr, ec] = std::from_chars(first, last, value);
  if (cell.empty() || ec != std::errc() || ptr != last || !std::isfinite(value)) {
    throw InputError(source + ":" + std::to_string(line_of_row.at(row)) + ": column '" +
                     header.at(col) + "' (column " + std::to_string(col + 1) +
                     "): expected a finite number, got '" + cell + "'");
  }
  return value;
}

CsvTable parse_csv(std::string_view text, std::string source) {
  CsvTable table;
  table.source = std::move(source);
  std::size_t line_no = 0;
  std::size_t pos = 0;
  bool have_header = false;
  while (pos <= text.size()) {
    auto end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(pos, end - pos);
    pos = end + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (trim(line).empty() || line.front() == '#') {
      if (end == text.size()) break;
      continue;
    }
    auto cells = split_line(line, table.source, line_no);
    if (!have_header) {
      std::set<std::string> seen;
      for (std::size_t i = 0; i < cells.size(); ++i) {
        if (cells[i].empty()) {
          throw InputError(table.source + ":" + std::to_string(line_no) + ": header column " +
                           std::to_string(i + 1) + " has no name");
        }
        if (!seen.insert(cells[i]).second) {
          throw InputError(table.source + ":" + std::to_string(line_no) +
                           ": duplicate header column '" + cells[i] + "'");
        }
      }
      table.header = std::move(cells);
      have_header = true;
    } else {
      if (cells.size() != table.header.size()) {
        throw InputError(table.source + ":" + std::to_string(line_no) + ": " +
                         std::to_string(cells.size()) + " cells, but the header has " +
                         std::to_string(table.header.size()) + " columns");
      }
      table.rows.push_back(std::move(cells));
      table.line_of_row.push_back(line_no);
    }
    if (end == text.size()) break;
  }
  if (!have_header) throw InputError(table.source + ": empty table (no header row)");
  return table;
}

CsvTable read_csv(const std::filesystem::path& path) {
  return parse_csv(read_file(path, 1ull << 28), path.string());
}

CsvWriter::CsvWriter(std::vector<std::string> header) : header_(std::move(header)) {}

void CsvWriter::comment(std::string_view line) {
  std::string text(line);
  if (text.rfind('#', 0) != 0) text = "# " + text;
  comments_.push_back(std::move(text));
}

void CsvWriter::row(const std::vector<std::string>& cells) {
  if (cells.size() != header_.size()) {
    throw std::logic_error("CsvWriter: row of " + std::to_string(cells.size()) +
                           " cells for a header of " + std::to_string(header_.size()));
  }
  for (std::size_t i = 0; i < cells.size(); ++i) {
    if (i) body_ += ',';
    body_ += quote_if_needed(cells[i], i == 0, cells.size() == 1);
  }
  body_ += '\n';
}

void CsvWriter::row(const std::vector<double>& values) {
  std::vector<std::string> cells;
  cells.reserve(values.size());
  for (const double v : values)
    cells.push_back(format_double(v));
  row(cells);
}

std::string CsvWriter::str() const {
  std::string out;
  for (const auto& c : comments_)
    out += c + '\n';
  for (std::size_t i = 0; i < header_.size(); ++i) {
    if (i) out += ',';
    out += quote_if_needed(header_[i], i == 0, header_.size() == 1);
  }
  out += '\n';
  return out + body_;
}

std::string format_double(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buf[64];
  const auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, value);
  if (ec != std::errc()) {
    std::snprintf(buf, sizeof buf, "%.17g", value);
    return buf;
  }
  return std::string(buf, ptr);
}

}  // namespace sagmill::io
