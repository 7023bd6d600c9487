#include "sagmill/io/config.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>

#include <toml++/toml.h>

#include "sagmill/io/atomic_file.hpp"
#include "sagmill/io/csv.hpp"
#include "sagmill/io/error.hpp"

namespace sagmill::io {

struct ConfigState {
  std::string source;
  std::string text;
  toml::table table;
  // For every table path: the keys some getter asked for (present or not).
  std::map<std::string, std::set<std::string>> asked;
  // Schema recording (see Config::record_schema); entries in the order asked, merged on
  // demand, since the few hundred reads of a config are not worth merging eagerly.
  bool recording = false;
  std::vector<SchemaEntry> schema;
};

namespace {

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j)
    prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t sub = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

// The value as the message shows it. Tables, arrays and floats are never handed to toml++'s
// formatter: its width estimate casts log10 of a float to size_t, undefined behaviour for
// inf and nan (found by tests/fuzz/fuzz_config: `w = { y = [-inf] }` for a number key).
std::string describe_node(const toml::node& node) {
  if (const toml::table* t = node.as_table()) {
    return "a table of " + std::to_string(t->size()) + (t->size() == 1 ? " key" : " keys");
  }
  if (const toml::array* a = node.as_array()) {
    return "an array of " + std::to_string(a->size()) + (a->size() == 1 ? " element" : " elements");
  }
  if (const auto d = node.value_exact<double>()) return format_double(*d);
  std::ostringstream out;
  node.visit([&out](const auto& value) {
    if constexpr (toml::is_string<decltype(value)>) {
      out << '"' << value.get() << '"';
    } else if constexpr (!toml::is_container<decltype(value)> &&
                         !toml::is_floating_point<decltype(value)>) {
      out << value;
    }
  });
  return out.str();
}

std::string type_name(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::table:
      return "a table";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a number";
    case toml::node_type::boolean:
      return "a boolean";
    default:
      return "a date/time";
  }
}

thread_local SchemaCapture* active_capture = nullptr;

// "material[3].name" -> "material[].name": the schema describes every table of an array.
std::string schema_path(const std::string& path) {
  std::string out;
  out.reserve(path.size());
  for (std::size_t i = 0; i < path.size(); ++i) {
    out += path[i];
    if (path[i] == '[') {
      while (i + 1 < path.size() && path[i + 1] != ']')
        ++i;
    }
  }
  return out;
}

void add_unique(std::vector<std::string>& into, const std::string& value) {
  if (!value.empty() && std::find(into.begin(), into.end(), value) == into.end())
    into.push_back(value);
}

std::string format_int(std::int64_t v) {
  if (v == std::numeric_limits<std::int64_t>::min()) return "-inf";
  if (v == std::numeric_limits<std::int64_t>::max()) return "inf";
  return std::to_string(v);
}

std::string describe_int_range(std::int64_t min, std::int64_t max) {
  const bool lo = min != std::numeric_limits<std::int64_t>::min();
  const bool hi = max != std::numeric_limits<std::int64_t>::max();
  if (!lo && !hi) return "";
  if (lo && !hi) return ">= " + format_int(min);
  if (!lo && hi) return "<= " + format_int(max);
  return "[" + format_int(min) + ", " + format_int(max) + "]";
}

// toml++ 3.3 (Debian 12) reaches __builtin_unreachable() — undefined behaviour — when it asks
// whether a non-ASCII character is whitespace (upstream marzer/tomlplusplus#190 and #295; found
// here by tests/fuzz/fuzz_config). It asks wherever it reads a bare key or value, or blanks:
// everywhere but inside strings and comments, where no non-ASCII character is valid TOML. So
// the text is lexed here as TOML is (keys, = and values, headers, arrays, inline tables,
// strings, comments) and a non-ASCII character outside a string or comment is refused with
// its line and column before the parser sees it. A quote opens a string only where a key or
// value may begin; elsewhere (2["§) it is one more character of a bare token, as the parser
// reads it. Inside strings: a non-ASCII character after a backslash (never an escape) and the
// first character after a line-ending backslash (valid, but mishandled) are refused too.
void refuse_what_toml_cannot_read(std::string_view t, const std::string& source) {
  std::size_t line = 1, col = 1, i = 0;
  const auto fail = [&](const std::string& what) {
    throw InputError(source + ":" + std::to_string(line) + ":" + std::to_string(col) + ": " + what);
  };
  const auto advance = [&](std::size_t n = 1) {
    for (std::size_t k = 0; k < n && i < t.size(); ++k, ++i) {
      if (t[i] == '\n') {
        ++line;
        col = 1;
      } else if ((static_cast<unsigned char>(t[i]) & 0xC0) != 0x80) {
        ++col;  // columns count characters, not UTF-8 continuation bytes
      }
    }
  };
  const auto at = [&](std::string_view s) { return t.substr(i, s.size()) == s; };
  const auto high = [&](std::size_t k) {
    return k < t.size() && static_cast<unsigned char>(t[k]) >= 0x80;
  };
  // Basic strings: escapes, and line-ending backslashes in multi-line ones.
  const auto basic_string = [&](bool multi) {
    advance(multi ? 3 : 1);
    while (i < t.size() && !(multi ? at("\"\"\"") : (t[i] == '"' || t[i] == '\n'))) {
      if (t[i] != '\\') {
        advance();
        continue;
      }
      std::size_t j = i + 1;
      while (multi && j < t.size() && (t[j] == ' ' || t[j] == '\t'))
        ++j;
      if (high(j)) {
        advance(j - i);
        fail("a non-ASCII character after a backslash in a string (not an escape)");
      }
      if (multi && j < t.size() && (t[j] == '\n' || t[j] == '\r')) {
        advance();  // the backslash, then the blanks and line breaks it swallows
        while (i < t.size() && (t[i] == ' ' || t[i] == '\t' || t[i] == '\r' || t[i] == '\n'))
          advance();
        if (high(i)) {
          fail(
              "a non-ASCII character right after a line-ending backslash in a multi-line "
              "string (the TOML parser mishandles it); write it as a \\u escape");
        }
        continue;
      }
      advance(j < t.size() && t[j] == '\n' ? 1 : 2);
    }
    advance(multi ? 3 : (i < t.size() && t[i] == '"' ? 1 : 0));
  };
  const auto literal_string = [&](bool multi) {
    advance(multi ? 3 : 1);
    while (i < t.size() && !(multi ? at("'''") : (t[i] == '\'' || t[i] == '\n')))
      advance();
    advance(multi ? 3 : (i < t.size() && t[i] == '\'' ? 1 : 0));
  };
  // Where the lexer is: a key of a line, a [header], the value of a line, an array, a key or
  // a value of an inline table.
  enum class Ctx { line_key, header, line_value, array, inline_key, inline_value };
  std::vector<Ctx> ctx{Ctx::line_key};
  bool token_start = true;  // a key, value or string may begin here
  const auto in_key = [&] {
    return ctx.back() == Ctx::line_key || ctx.back() == Ctx::header ||
           ctx.back() == Ctx::inline_key;
  };
  while (i < t.size()) {
    const char c = t[i];
    if (c == ' ' || c == '\t' || c == '\r') {
      advance();
    } else if (c == '\n') {
      if (ctx.back() == Ctx::line_key || ctx.back() == Ctx::line_value ||
          ctx.back() == Ctx::header) {
        ctx.assign(1, Ctx::line_key);
      }
      token_start = true;
      advance();
    } else if (c == '#') {
      while (i < t.size() && t[i] != '\n')
        advance();
    } else if ((c == '"' || c == '\'') && token_start) {
      const bool multi = at(c == '"' ? "\"\"\"" : "'''");
      if (c == '"') {
        basic_string(multi);
      } else {
        literal_string(multi);
      }
      token_start = false;
    } else if ((c == '[' || c == '{') && token_start) {
      if (ctx.back() == Ctx::line_key && c == '[') {
        ctx.back() = Ctx::header;
      } else if (ctx.back() == Ctx::header && c == '[') {
        // the second bracket of [[an array of tables]]
      } else if (!in_key()) {
        ctx.push_back(c == '[' ? Ctx::array : Ctx::inline_key);
      }
      advance();
    } else if (c == ']' || c == '}') {
      if (ctx.size() > 1 &&
          (c == ']' ? ctx.back() == Ctx::array
                    : ctx.back() == Ctx::inline_key || ctx.back() == Ctx::inline_value)) {
        ctx.pop_back();
      }
      token_start = false;
      advance();
    } else if (c == '=') {
      if (ctx.back() == Ctx::line_key) ctx.back() = Ctx::line_value;
      if (ctx.back() == Ctx::inline_key) ctx.back() = Ctx::inline_value;
      token_start = true;
      advance();
    } else if (c == ',') {
      if (ctx.back() == Ctx::inline_value) ctx.back() = Ctx::inline_key;
      token_start = true;
      advance();
    } else if (c == '.' && in_key()) {
      token_start = true;
      advance();
    } else {
      // A bare token (a key, number, boolean, date, or anything else the parser reads as
      // one) up to a delimiter; quotes and brackets inside it are characters of it.
      const std::string_view stop =
          in_key() ? std::string_view(" \t\r\n=.]#,}[\"'") : std::string_view(" \t\r\n,]}#");
      // It holds at least the character here (a quote that opens no string, say).
      bool first = true;
      while (i < t.size() && (first || stop.find(t[i]) == std::string_view::npos)) {
        first = false;
        if (high(i)) {
          fail(
              "a non-ASCII character outside a string or comment (TOML allows them only in "
              "strings and comments; quote a key that needs one)");
        }
        advance();
      }
      token_start = false;
    }
  }
}

}  // namespace

std::string_view value_type_name(ValueType type) {
  switch (type) {
    case ValueType::number:
      return "number";
    case ValueType::integer:
      return "integer";
    case ValueType::boolean:
      return "boolean";
    case ValueType::string:
      return "string";
    case ValueType::number_array:
      return "array of numbers";
    case ValueType::table:
      return "table";
    case ValueType::table_array:
      return "array of tables";
  }
  return "?";
}

void merge_schema(std::vector<SchemaEntry>& into, const std::vector<SchemaEntry>& from) {
  const auto less = [](const SchemaEntry& a, const SchemaEntry& b) {
    return a.key != b.key ? a.key < b.key : a.type < b.type;
  };
  for (const SchemaEntry& e : from) {
    auto it = std::lower_bound(into.begin(), into.end(), e, less);
    if (it == into.end() || it->key != e.key || it->type != e.type) {
      it = into.insert(it, SchemaEntry{e.key, e.type, {}, {}, false, false});
    }
    for (const auto& d : e.defaults)
      add_unique(it->defaults, d);
    for (const auto& a : e.allowed)
      add_unique(it->allowed, a);
    it->required = it->required || e.required;
    it->optional = it->optional || e.optional;
  }
}

bool Range::contains(double v) const {
  if (!std::isfinite(v)) return false;
  if (min_open ? v <= min : v < min) return false;
  if (max_open ? v >= max : v > max) return false;
  return true;
}

std::string Range::describe() const {
  const bool lo = std::isfinite(min), hi = std::isfinite(max);
  if (!lo && !hi) return "a finite number";
  if (lo && !hi) return std::string(min_open ? "> " : ">= ") + format_double(min);
  if (!lo && hi) return std::string(max_open ? "< " : "<= ") + format_double(max);
  return std::string(min_open ? "(" : "[") + format_double(min) + ", " + format_double(max) +
         (max_open ? ")" : "]");
}

std::optional<std::string> nearest_word(std::string_view word,
                                        const std::vector<std::string>& candidates) {
  std::optional<std::string> best;
  std::size_t best_d = std::numeric_limits<std::size_t>::max();
  for (const auto& c : candidates) {
    const std::size_t d = edit_distance(word, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  if (!best) return std::nullopt;
  const std::size_t limit = std::max<std::size_t>(2, word.size() / 3);
  if (best_d > limit) return std::nullopt;
  return best;
}

ConfigSection::ConfigSection(std::shared_ptr<ConfigState> state, const toml::table* table,
                             std::string path)
    : state_(std::move(state)), table_(table), path_(std::move(path)) {}

const std::string& ConfigSection::source() const {
  return state_->source;
}

std::string ConfigSection::full_key(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

std::string ConfigSection::where(std::string_view key) const {
  return state_->source + ": key '" + full_key(key) + "'";
}

void ConfigSection::note(std::string_view key) const {
  state_->asked[path_].insert(std::string(key));
}

void ConfigSection::record(std::string_view key, ValueType type, std::string fallback,
                           std::string allowed, bool required) const {
  if (!state_->recording) return;
  SchemaEntry e;
  e.key = schema_path(full_key(key));
  e.type = type;
  if (!required) add_unique(e.defaults, fallback);
  add_unique(e.allowed, allowed);
  e.required = required;
  e.optional = !required;
  state_->schema.push_back(std::move(e));
}

bool ConfigSection::has(std::string_view key) const {
  note(key);
  return table_ && table_->contains(key);
}

double ConfigSection::get_double(std::string_view key, double fallback, Range range) const {
  record(key, ValueType::number, format_double(fallback), range.describe(), false);
  return read_double(key, fallback, range);
}

double ConfigSection::read_double(std::string_view key, double fallback, Range range) const {
  note(key);
  const toml::node* node = table_ ? table_->get(key) : nullptr;
  double value = fallback;
  if (node) {
    if (auto v = node->value_exact<double>()) {
      value = *v;
    } else if (auto i = node->value_exact<std::int64_t>()) {
      value = static_cast<double>(*i);
    } else {
      throw InputError(where(key) + ": expected a number, got " + type_name(*node) + " (" +
                       describe_node(*node) + ")");
    }
  }
  if (!range.contains(value)) {
    throw InputError(where(key) + ": value " + format_double(value) + " is not allowed; expected " +
                     range.describe());
  }
  return value;
}

double ConfigSection::require_double(std::string_view key, Range range) const {
  record(key, ValueType::number, "", range.describe(), true);
  if (!has(key)) throw InputError(where(key) + ": required key is missing");
  return read_double(key, 0.0, range);
}

std::int64_t ConfigSection::get_int(std::string_view key, std::int64_t fallback, std::int64_t min,
                                    std::int64_t max) const {
  record(key, ValueType::integer, format_int(fallback), describe_int_range(min, max), false);
  note(key);
  const toml::node* node = table_ ? table_->get(key) : nullptr;
  std::int64_t value = fallback;
  if (node) {
    if (auto i = node->value_exact<std::int64_t>()) {
      value = *i;
    } else {
      throw InputError(where(key) + ": expected an integer, got " + type_name(*node) + " (" +
                       describe_node(*node) + ")");
    }
  }
  if (value < min || value > max) {
    throw InputError(where(key) + ": value " + std::to_string(value) +
                     " is not allowed; expected [" + std::to_string(min) + ", " +
                     std::to_string(max) + "]");
  }
  return value;
}

bool ConfigSection::get_bool(std::string_view key, bool fallback) const {
  record(key, ValueType::boolean, fallback ? "true" : "false", "", false);
  note(key);
  const toml::node* node = table_ ? table_->get(key) : nullptr;
  if (!node) return fallback;
  if (auto b = node->value_exact<bool>()) return *b;
  throw InputError(where(key) + ": expected true or false, got " + type_name(*node) + " (" +
                   describe_node(*node) + ")");
}

namespace {
std::string quoted_list(const std::vector<std::string>& allowed) {
  std::string list;
  for (const auto& a : allowed)
    list += (list.empty() ? "\"" : ", \"") + a + "\"";
  return list;
}
}  // namespace

std::string ConfigSection::require_string(std::string_view key,
                                          const std::vector<std::string>& allowed) const {
  record(key, ValueType::string, "", quoted_list(allowed), true);
  if (!has(key)) throw InputError(where(key) + ": required key is missing");
  return read_string(key, "", allowed);
}

std::string ConfigSection::get_string(std::string_view key, std::string fallback,
                                      const std::vector<std::string>& allowed) const {
  if (state_->recording) {
    record(key, ValueType::string, "\"" + fallback + "\"", quoted_list(allowed), false);
  }
  return read_string(key, std::move(fallback), allowed);
}

std::string ConfigSection::read_string(std::string_view key, std::string fallback,
                                       const std::vector<std::string>& allowed) const {
  note(key);
  const toml::node* node = table_ ? table_->get(key) : nullptr;
  std::string value = std::move(fallback);
  if (node) {
    if (auto s = node->value_exact<std::string>()) {
      value = *s;
    } else {
      throw InputError(where(key) + ": expected a string, got " + type_name(*node) + " (" +
                       describe_node(*node) + ")");
    }
  }
  if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), value) == allowed.end()) {
    std::string list;
    for (const auto& a : allowed)
      list += (list.empty() ? "" : ", ") + a;
    std::string msg =
        where(key) + ": value \"" + value + "\" is not allowed; expected one of: " + list;
    if (auto near = nearest_word(value, allowed)) msg += " (did you mean \"" + *near + "\"?)";
    throw InputError(msg);
  }
  return value;
}

std::vector<double> ConfigSection::get_double_array(std::string_view key,
                                                    std::vector<double> fallback,
                                                    Range range) const {
  if (state_->recording) {
    std::string list;
    for (double v : fallback)
      list += (list.empty() ? "" : ", ") + format_double(v);
    record(key, ValueType::number_array, "[" + list + "]", "each " + range.describe(), false);
  }
  note(key);
  const toml::node* node = table_ ? table_->get(key) : nullptr;
  std::vector<double> values = std::move(fallback);
  if (node) {
    const toml::array* arr = node->as_array();
    if (!arr) {
      throw InputError(where(key) + ": expected an array of numbers, got " + type_name(*node));
    }
    values.clear();
    for (std::size_t i = 0; i < arr->size(); ++i) {
      const toml::node& el = *arr->get(i);
      if (auto v = el.value_exact<double>()) {
        values.push_back(*v);
      } else if (auto n = el.value_exact<std::int64_t>()) {
        values.push_back(static_cast<double>(*n));
      } else {
        throw InputError(where(key) + "[" + std::to_string(i) + "]: expected a number, got " +
                         type_name(el));
      }
    }
  }
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!range.contains(values[i])) {
      throw InputError(where(key) + "[" + std::to_string(i) + "]: value " +
                       format_double(values[i]) + " is not allowed; expected " + range.describe());
    }
  }
  return values;
}

ConfigSection ConfigSection::section(std::string_view key) const {
  record(key, ValueType::table, "", "", false);
  note(key);
  const toml::node* node = table_ ? table_->get(key) : nullptr;
  if (node && !node->is_table()) {
    throw InputError(where(key) + ": expected a table ([" + full_key(key) + "]), got " +
                     type_name(*node));
  }
  return ConfigSection(state_, node ? node->as_table() : nullptr, full_key(key));
}

std::vector<ConfigSection> ConfigSection::section_array(std::string_view key) const {
  record(key, ValueType::table_array, "", "", false);
  note(key);
  std::vector<ConfigSection> out;
  const toml::node* node = table_ ? table_->get(key) : nullptr;
  if (!node) return out;
  const toml::array* arr = node->as_array();
  if (!arr || !arr->is_array_of_tables()) {
    throw InputError(where(key) + ": expected an array of tables ([[" + full_key(key) + "]])");
  }
  for (std::size_t i = 0; i < arr->size(); ++i) {
    out.push_back(ConfigSection(state_, arr->get(i)->as_table(),
                                full_key(key) + "[" + std::to_string(i) + "]"));
  }
  return out;
}

Config Config::load_file(const std::filesystem::path& path) {
  return parse(read_file(path, 16u << 20), path.string());
}

Config Config::parse(std::string_view text, std::string source) {
  Config cfg;
  cfg.state_ = std::make_shared<ConfigState>();
  cfg.state_->source = std::move(source);
  cfg.state_->text = std::string(text);
  if (active_capture) {
    cfg.state_->recording = true;
    active_capture->states_.push_back(cfg.state_);
  }
  refuse_what_toml_cannot_read(cfg.state_->text, cfg.state_->source);
  try {
    cfg.state_->table = toml::parse(cfg.state_->text, cfg.state_->source);
  } catch (const toml::parse_error& e) {
    const auto& where = e.source().begin;
    throw InputError(cfg.state_->source + ":" + std::to_string(where.line) + ":" +
                     std::to_string(where.column) +
                     ": TOML syntax error: " + std::string(e.description()));
  }
  return cfg;
}

ConfigSection Config::root() const {
  return ConfigSection(state_, &state_->table, "");
}
const std::string& Config::source() const {
  return state_->source;
}
const std::string& Config::text() const {
  return state_->text;
}

namespace {

void check_table(const ConfigState& state, const toml::table& table, const std::string& path) {
  const auto it = state.asked.find(path);
  const std::set<std::string> none;
  const std::set<std::string>& asked = it == state.asked.end() ? none : it->second;
  for (const auto& [k, node] : table) {
    const std::string key(k.str());
    const std::string full = path.empty() ? key : path + "." + key;
    if (!asked.count(key)) {
      std::string msg = state.source + ": unknown key '" + full + "'";
      const std::vector<std::string> known(asked.begin(), asked.end());
      if (auto near = nearest_word(key, known)) {
        msg += " (did you mean '" + (path.empty() ? *near : path + "." + *near) + "'?)";
      } else if (!known.empty()) {
        std::string list;
        for (const auto& a : known)
          list += (list.empty() ? "" : ", ") + a;
        msg += "; known keys here: " + list;
      }
      throw InputError(msg);
    }
    if (const toml::table* sub = node.as_table()) {
      check_table(state, *sub, full);
    } else if (const toml::array* arr = node.as_array(); arr && arr->is_array_of_tables()) {
      for (std::size_t i = 0; i < arr->size(); ++i) {
        check_table(state, *arr->get(i)->as_table(), full + "[" + std::to_string(i) + "]");
      }
    }
  }
}

}  // namespace

void Config::reject_unknown_keys() const {
  check_table(*state_, state_->table, "");
}

void Config::record_schema() const {
  state_->recording = true;
}

std::vector<SchemaEntry> Config::schema() const {
  std::vector<SchemaEntry> out;
  merge_schema(out, state_->schema);
  return out;
}

SchemaCapture::SchemaCapture() : outer_(active_capture) {
  active_capture = this;
}

SchemaCapture::~SchemaCapture() {
  active_capture = outer_;
}

std::vector<SchemaCapture::Captured> SchemaCapture::configs() const {
  std::map<std::string, std::vector<SchemaEntry>> by_source;
  for (const auto& st : states_)
    merge_schema(by_source[st->source], st->schema);
  std::vector<Captured> out;
  for (auto& [source, schema] : by_source)
    out.push_back({source, std::move(schema)});
  return out;
}

std::vector<SchemaEntry> SchemaCapture::schema_of(const std::string& source) const {
  std::vector<SchemaEntry> out;
  for (const auto& st : states_)
    if (st->source == source) merge_schema(out, st->schema);
  return out;
}

}  // namespace sagmill::io
