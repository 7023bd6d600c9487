#pragma once
// Validated access to TOML configuration files.
//
// Every value is read through a ConfigSection getter that states its type, default
// and allowed range, so a bad value is reported with the file, the full key, the
// value and what is allowed. After reading, Config::reject_unknown_keys() turns any
// key that no getter asked for into an error that suggests the nearest known key:
// a misspelt key never silently falls back to a default.
//
// Because the getters state type, default and range, they are also the schema: with
// recording on (Config::record_schema() or a SchemaCapture in scope) each getter notes
// what it was asked, and tools/config_reference.cpp turns that into
// docs/config-reference.md, so the reference cannot drift from the validators.
#include <cstdint>
#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace toml {
inline namespace v3 {
class table;
}
}  // namespace toml

namespace sagmill::io {

/// An allowed interval for a number; bounds are inclusive unless marked open.
struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_open = false;
  bool max_open = false;

  static Range positive() { return {0.0, std::numeric_limits<double>::infinity(), true, false}; }
  static Range non_negative() { return {0.0, std::numeric_limits<double>::infinity()}; }
  static Range closed(double lo, double hi) { return {lo, hi}; }
  static Range any() { return {}; }
  bool contains(double v) const;
  std::string describe() const;
};

/// The type a getter reads, as the configuration reference names it.
enum class ValueType { number, integer, boolean, string, number_array, table, table_array };
/// "number", "integer", "boolean", "string", "array of numbers", "table", "array of tables".
std::string_view value_type_name(ValueType type);

/// What the getters were asked about one key. A key read in several places (or under
/// several modes) merges into one entry: its defaults and constraints list each distinct
/// one seen, since a fallback may depend on other keys (e.g. a mode).
struct SchemaEntry {
  std::string key;  ///< full dotted key; tables of an array of tables appear as "name[]"
  ValueType type = ValueType::number;
  std::vector<std::string> defaults;  ///< the fallbacks as given, formatted (none if required)
  std::vector<std::string> allowed;   ///< Range::describe(), "[min, max]", or "a, b, c"
  bool required = false;              ///< some read had no fallback (require_double)
  bool optional = false;              ///< some read had a fallback
};

/// Merges `from` into `into` by (key, type) and keeps `into` sorted by key, then type.
void merge_schema(std::vector<SchemaEntry>& into, const std::vector<SchemaEntry>& from);

struct ConfigState;  // shared bookkeeping of which keys were read

class ConfigSection {
 public:
  /// Full dotted key of this section ("" for the root).
  const std::string& path() const { return path_; }
  const std::string& source() const;
  bool has(std::string_view key) const;

  double get_double(std::string_view key, double fallback, Range range = Range::any()) const;
  double require_double(std::string_view key, Range range = Range::any()) const;
  std::int64_t get_int(std::string_view key, std::int64_t fallback,
                       std::int64_t min = std::numeric_limits<std::int64_t>::min(),
                       std::int64_t max = std::numeric_limits<std::int64_t>::max()) const;
  bool get_bool(std::string_view key, bool fallback) const;
  /// A string; when `allowed` is not empty the value must be one of them.
  std::string get_string(std::string_view key, std::string fallback,
                         const std::vector<std::string>& allowed = {}) const;
  /// A string that must be present (recorded as required in the schema).
  std::string require_string(std::string_view key,
                             const std::vector<std::string>& allowed = {}) const;
  std::vector<double> get_double_array(std::string_view key, std::vector<double> fallback,
                                       Range range = Range::any()) const;

  /// A sub-table; an absent key gives an empty section (all getters use defaults).
  ConfigSection section(std::string_view key) const;
  /// An array of tables ([[key]]); absent gives an empty vector.
  std::vector<ConfigSection> section_array(std::string_view key) const;

  /// "file: key 'a.b'" for error messages.
  std::string where(std::string_view key) const;

 private:
  friend class Config;
  ConfigSection(std::shared_ptr<ConfigState> state, const toml::table* table, std::string path);
  std::string full_key(std::string_view key) const;
  void note(std::string_view key) const;
  // Schema recording; a no-op unless recording is on, so readers pay one branch.
  void record(std::string_view key, ValueType type, std::string fallback, std::string allowed,
              bool required) const;
  double read_double(std::string_view key, double fallback, Range range) const;
  std::string read_string(std::string_view key, std::string fallback,
                          const std::vector<std::string>& allowed) const;

  std::shared_ptr<ConfigState> state_;
  const toml::table* table_;  // null for an absent section
  std::string path_;
};

class Config {
 public:
  /// Parses a TOML file; syntax errors are InputErrors with line and column.
  static Config load_file(const std::filesystem::path& path);
  static Config parse(std::string_view text, std::string source);

  ConfigSection root() const;
  const std::string& source() const;
  /// The exact text parsed, for hashing into the output's provenance.
  const std::string& text() const;
  /// InputError for the first key present in the file that no getter asked for.
  void reject_unknown_keys() const;

  /// From now on every getter on this config records what it asks (off by default).
  void record_schema() const;
  /// The keys asked so far while recording, merged and sorted by key.
  std::vector<SchemaEntry> schema() const;

 private:
  friend class SchemaCapture;
  std::shared_ptr<ConfigState> state_;
};

/// While alive, every Config parsed on this thread records its schema and is kept here.
/// Readers that open their own files (a sweep's base DEM config, a scenario) are
/// captured without changing their signatures. Captures nest; the innermost collects.
class SchemaCapture {
 public:
  SchemaCapture();
  ~SchemaCapture();
  SchemaCapture(const SchemaCapture&) = delete;
  SchemaCapture& operator=(const SchemaCapture&) = delete;

  struct Captured {
    std::string source;
    std::vector<SchemaEntry> schema;
  };
  /// One entry per source (configs parsed twice from one file merge), sorted by source.
  std::vector<Captured> configs() const;
  /// The merged schema of the configs parsed from `source` (empty if none).
  std::vector<SchemaEntry> schema_of(const std::string& source) const;

 private:
  friend class Config;
  std::vector<std::shared_ptr<ConfigState>> states_;
  SchemaCapture* outer_;
};

/// The candidate closest to `word` by edit distance, if it is close enough to be a
/// plausible typo; used for "did you mean" hints.
std::optional<std::string> nearest_word(std::string_view word,
                                        const std::vector<std::string>& candidates);

}  // namespace sagmill::io
