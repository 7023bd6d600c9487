#include "sagmill/rsm/response_model.hpp"

#include <cmath>
#include <sstream>

#include "sagmill/io/atomic_file.hpp"
#include "sagmill/io/error.hpp"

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
  std::stringstream parts(key);
  std::string part;
  while (std::getline(parts, part, '*')) {
    int power = 1;
    std::string name = part;
    if (const auto caret = part.find('^'); caret != std::string::npos) {
      name = part.substr(0, caret);
      const std::string exp = part.substr(caret + 1);
      if (exp.empty() || exp.find_first_not_of("0123456789") != std::string::npos) {
        throw InputError("term '" + key + "': bad exponent '" + exp + "'");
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
  return term;
}

ResponseModel model_from_json(const nlohmann::json& doc, const std::string& source) {
  auto fail = [&](const std::string& what) { throw InputError(source + ": " + what); };
  if (!doc.is_object()) fail("a model file is a JSON object");
  ResponseModel m;
  m.document = doc;
  if (!doc.contains("factors") || !doc["factors"].is_array() || doc["factors"].empty()) {
    fail("key 'factors' must be a non-empty array of {name, low, high}");
  }
  for (const auto& f : doc["factors"]) {
    if (!f.is_object() || !f.contains("name") || !f["name"].is_string() || !f.contains("low") ||
        !f["low"].is_number() || !f.contains("high") || !f["high"].is_number()) {
      fail("each entry of 'factors' needs a string 'name' and numbers 'low' and 'high'");
    }
    Factor factor{f["name"].get<std::string>(), f["low"].get<double>(), f["high"].get<double>()};
    if (!(factor.high > factor.low)) fail("factor '" + factor.name + "': 'high' must exceed 'low'");
    m.factors.push_back(factor);
  }
  if (doc.contains("response") && doc["response"].is_string()) {
    m.response = doc["response"].get<std::string>();
  }
  if (!doc.contains("coefficients") || !doc["coefficients"].is_object() ||
      doc["coefficients"].empty()) {
    fail("key 'coefficients' must be an object of term → number");
  }
  for (const auto& [key, value] : doc["coefficients"].items()) {
    if (!value.is_number()) fail("coefficient '" + key + "' is not a number");
    try {
      Term t = parse_term(key, m.factors);
      t.coefficient = value.get<double>();
      m.terms.push_back(std::move(t));
    } catch (const InputError& e) {
      fail(e.what());
    }
  }
  return m;
}

ResponseModel load_model(const std::filesystem::path& path) {
  const std::string text = io::read_file(path, 64u << 20);
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(path.string() + ": not valid JSON: " + e.what());
  }
  return model_from_json(doc, path.string());
}

}  // namespace sagmill::rsm
