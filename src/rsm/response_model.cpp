#include "sagmill/rsm/response_model.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

#include "sagmill/io/atomic_file.hpp"
#include "sagmill/io/error.hpp"
#include "sagmill/rsm/model_terms.hpp"

namespace sagmill::rsm {

std::size_t ResponseModel::factor_index(const std::string& name) const {
  for (std::size_t i = 0; i < factors.size(); ++i) {
    if (factors[i].name == name) return i;
  }
  std::string list;
  for (const auto& f : factors)
    list += (list.empty() ? "" : ", ") + f.name;
  throw InputError("the model has no factor '" + name + "'; its factors are: " + list);
}

double ResponseModel::predict(const std::map<std::string, double>& values) const {
  std::vector<double> x(factors.size(), 0.0);
  std::vector<bool> given(factors.size(), false);
  for (const auto& [name, value] : values) {
    const std::size_t i = factor_index(name);
    if (!std::isfinite(value)) throw InputError("factor '" + name + "' is not finite");
    x[i] = value;
    given[i] = true;
  }
  for (std::size_t i = 0; i < factors.size(); ++i) {
    if (!given[i]) throw InputError("no value given for factor '" + factors[i].name + "'");
  }
  double y = 0.0;
  for (const auto& t : terms) {
    double p = t.coefficient;
    for (std::size_t i = 0; i < factors.size(); ++i) {
      for (int k = 0; k < t.powers[i]; ++k)
        p *= x[i];
    }
    y += p;
  }
  if (!std::isfinite(y)) {
    throw InputError(
        "the model's value at this point is not a finite number (it overflows): "
        "the point lies far outside the design region");
  }
  return y;
}

bool ResponseModel::inside_design_region(const std::map<std::string, double>& values) const {
  for (const auto& [name, value] : values) {
    const auto& f = factors[factor_index(name)];
    if (value < f.low || value > f.high) return false;
  }
  return true;
}

Term parse_term(const std::string& key, const std::vector<Factor>& factors) {
  Term term;
  term.key = key;
  term.powers.assign(factors.size(), 0);
  if (key == "intercept") return term;
  if (key.empty() || key.back() == '*') throw InputError("term '" + key + "': malformed key");
  std::stringstream parts(key);
  std::string part;
  while (std::getline(parts, part, '*')) {
    int power = 1;
    std::string name = part;
    if (const auto caret = part.find('^'); caret != std::string::npos) {
      name = part.substr(0, caret);
      const std::string exp = part.substr(caret + 1);
      if (exp.empty() || exp.size() > 2 ||
          exp.find_first_not_of("0123456789") != std::string::npos || std::stoi(exp) < 1 ||
          std::stoi(exp) > kMaxPower) {
        throw InputError("term '" + key + "': bad exponent '" + exp + "' (allowed: 1 to " +
                         std::to_string(kMaxPower) + ")");
      }
      power = std::stoi(exp);
    }
    bool found = false;
    for (std::size_t i = 0; i < factors.size(); ++i) {
      if (factors[i].name == name) {
        term.powers[i] += power;
        found = true;
      }
    }
    if (!found) throw InputError("term '" + key + "' names an unknown factor '" + name + "'");
  }
  for (const int p : term.powers) {
    if (p > kMaxPower) {
      throw InputError("term '" + key + "': a factor's power above " + std::to_string(kMaxPower));
    }
  }
  return term;
}

void check_factor_name(const std::string& name) {
  if (name.empty()) throw InputError("a factor has an empty name");
  if (name.find_first_of("*^") != std::string::npos || name == "intercept" || name.front() == ' ' ||
      name.back() == ' ') {
    throw InputError("factor '" + name +
                     "': a factor's name must not contain '*' or '^', nor be 'intercept' (they "
                     "build the model file's term keys such as a*b and a^2, which could then not "
                     "be read back); rename the column");
  }
}

ResponseModel model_from_json(const nlohmann::json& doc, const std::string& source) {
  auto fail = [&](const std::string& what) { throw InputError(source + ": " + what); };
  if (!doc.is_object()) fail("a model file is a JSON object");
  if (!doc.contains("format") || !doc["format"].is_string() || doc["format"] != kModelFormat) {
    fail(std::string("not a sagmill model file: key 'format' must be \"") + kModelFormat +
         "\" (got " + (doc.contains("format") ? doc["format"].dump() : std::string("none")) + ")");
  }
  if (!doc.contains("format_version") || !doc["format_version"].is_number_integer() ||
      doc["format_version"] != kModelFormatVersion) {
    fail("key 'format_version' is " +
         (doc.contains("format_version") ? doc["format_version"].dump() : std::string("missing")) +
         ": this build reads version " + std::to_string(kModelFormatVersion));
  }
  ResponseModel m;
  m.document = doc;
  if (!doc.contains("factors") || !doc["factors"].is_array() || doc["factors"].empty()) {
    fail("key 'factors' must be a non-empty array of {name, low, high}");
  }
  if (doc["factors"].size() > kMaxFactors) {
    fail("key 'factors' has " + std::to_string(doc["factors"].size()) + " factors, more than the " +
         std::to_string(kMaxFactors) + " a model file may have");
  }
  for (const auto& f : doc["factors"]) {
    if (!f.is_object() || !f.contains("name") || !f["name"].is_string() || !f.contains("low") ||
        !f["low"].is_number() || !f.contains("high") || !f["high"].is_number()) {
      fail("each entry of 'factors' needs a string 'name' and numbers 'low' and 'high'");
    }
    Factor factor{f["name"].get<std::string>(), f["low"].get<double>(), f["high"].get<double>()};
    try {
      check_factor_name(factor.name);
    } catch (const InputError& e) {
      fail(e.what());
    }
    for (const auto& other : m.factors) {
      if (other.name == factor.name) fail("factor '" + factor.name + "' is listed twice");
    }
    if (!std::isfinite(factor.low) || !std::isfinite(factor.high) ||
        !std::isfinite(factor.high - factor.low) || !(factor.high > factor.low)) {
      fail("factor '" + factor.name + "': 'low' and 'high' must be finite with high > low");
    }
    m.factors.push_back(factor);
  }
  if (doc.contains("response") && doc["response"].is_string()) {
    m.response = doc["response"].get<std::string>();
  }
  if (!doc.contains("model_order") || !doc["model_order"].is_string()) {
    fail("key 'model_order' (linear, 2fi or quadratic) is missing");
  }
  ModelOrder order = ModelOrder::linear;
  try {
    order = parse_order(doc["model_order"].get<std::string>());
  } catch (const InputError& e) {
    fail(std::string("key 'model_order': ") + e.what());
  }
  if (!doc.contains("coefficients") || !doc["coefficients"].is_object() ||
      doc["coefficients"].empty()) {
    fail("key 'coefficients' must be an object of term → number");
  }
  for (const auto& [key, value] : doc["coefficients"].items()) {
    if (!value.is_number() || !std::isfinite(value.get<double>())) {
      fail("coefficient '" + key + "' is not a finite number");
    }
    try {
      Term t = parse_term(key, m.factors);
      t.coefficient = value.get<double>();
      m.terms.push_back(std::move(t));
    } catch (const InputError& e) {
      fail(e.what());
    }
  }
  // Exactly the terms of the order, each once: a term left out would silently be zero.
  const auto expected = model_terms(m.factors.size(), order);
  for (std::size_t i = 0; i < m.terms.size(); ++i) {
    const auto& t = m.terms[i];
    if (std::find(expected.begin(), expected.end(), t.powers) == expected.end()) {
      fail("coefficient '" + t.key + "' is not a term of a " + order_name(order) + " model");
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (m.terms[j].powers == t.powers) {
        fail("coefficients '" + m.terms[j].key + "' and '" + t.key + "' are the same term");
      }
    }
  }
  for (const auto& e : expected) {
    const bool present =
        std::any_of(m.terms.begin(), m.terms.end(), [&](const Term& t) { return t.powers == e; });
    if (!present) {
      fail("coefficients: the term '" + term_key(e, m.factors) + "' of a " + order_name(order) +
           " model is missing");
    }
  }
  return m;
}

ResponseModel parse_model(std::string_view text, const std::string& source) {
  // Objects being parsed, each with the keys seen so far: a repeated key is an error (the
  // parser itself keeps the last value and says nothing).
  std::vector<std::set<std::string>> open;
  std::string duplicate;
  const nlohmann::json::parser_callback_t check = [&](int, nlohmann::json::parse_event_t event,
                                                      nlohmann::json& parsed) {
    using E = nlohmann::json::parse_event_t;
    if (event == E::object_start) {
      open.emplace_back();
    } else if (event == E::object_end) {
      if (!open.empty()) open.pop_back();
    } else if (event == E::key && !open.empty() && duplicate.empty()) {
      const std::string key = parsed.get<std::string>();
      if (!open.back().insert(key).second) duplicate = key;
    }
    return true;
  };
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(text.begin(), text.end(), check);
  } catch (const nlohmann::json::exception& e) {
    // parse_error, and out_of_range for a number beyond a double (1e400): found by fuzz_model.
    throw InputError(source + ": not valid JSON: " + e.what());
  }
  if (!duplicate.empty()) {
    throw InputError(source + ": duplicate key '" + duplicate +
                     "' in an object (a JSON reader would keep one of the values silently)");
  }
  return model_from_json(doc, source);
}

ResponseModel load_model(const std::filesystem::path& path) {
  return parse_model(io::read_file(path, 64u << 20), path.string());
}

}  // namespace sagmill::rsm
