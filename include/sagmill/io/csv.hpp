#pragma once
// Comma-separated tables with a header row. Lines starting with '#' are comments
// (provenance lines); quoted cells ("a,b" and "" escapes) are supported. Every
// error names the source, the line and the column.
#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace sagmill::io {

class CsvTable {
 public:
  std::string source;                          ///< file name (or label) for messages
  std::vector<std::string> header;             ///< column names
  std::vector<std::vector<std::string>> rows;  ///< cells, each row header.size() long
  std::vector<std::size_t> line_of_row;        ///< 1-based source line of each row

  bool has_column(std::string_view name) const;
  /// Index of a column; InputError naming the column and listing those present.
  std::size_t column(std::string_view name) const;
  /// The cell as a finite number; InputError with line and column otherwise.
  double number(std::size_t row, std::size_t col) const;
};

/// Parses CSV text. Rows with a different cell count than the header, and a missing
/// or duplicate header name, are InputErrors. Blank lines are skipped.
CsvTable parse_csv(std::string_view text, std::string source);

/// Reads and parses a CSV file (size-limited, see read_file).
CsvTable read_csv(const std::filesystem::path& path);

/// Builds CSV text: provenance comment lines, a header, then rows of cells.
class CsvWriter {
 public:
  explicit CsvWriter(std::vector<std::string> header);
  void comment(std::string_view line);  ///< adds "# line" before the header
  void row(const std::vector<std::string>& cells);
  void row(const std::vector<double>& values);  ///< shortest round-trip format
  std::string str() const;

 private:
  std::vector<std::string> comments_;
  std::vector<std::string> header_;
  std::string body_;
};

/// The shortest decimal text that reads back as exactly the same double.
std::string format_double(double value);

}  // namespace sagmill::io
