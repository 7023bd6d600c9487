#pragma once
// A fitted polynomial response surface as stored in a model file (JSON), and its
// evaluation. This is the contract between sag_fit (which writes model files) and
// its readers (sag_fit predict, sag_control's target speed, outside tools).
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace sagmill::rsm {

struct Factor {
  std::string name;   ///< column name, with its unit (e.g. "size_mm", "number")
  double low = 0.0;   ///< design range in actual units; coded −1
  double high = 0.0;  ///< coded +1
};

/// One term of the polynomial in actual units: the product of factors[i]^power[i].
struct Term {
  std::string key;          ///< "intercept", "a", "a*b", "a^2" (factor names)
  std::vector<int> powers;  ///< one exponent per factor
  double coefficient = 0.0;
};

struct ResponseModel {
  std::vector<Factor> factors;
  std::string response;  ///< name of the response column (e.g. "v_op_rad_s")
  std::vector<Term> terms;
  nlohmann::json document;  ///< the whole file, for keys other readers need

  /// Index of a factor by name; InputError listing the factors when absent.
  std::size_t factor_index(const std::string& name) const;

  /// The response at `values` (factor name → actual value). Every factor must be
  /// given; extra names are an InputError.
  double predict(const std::map<std::string, double>& values) const;

  /// True when every value lies inside its factor's design range.
  bool inside_design_region(const std::map<std::string, double>& values) const;
};

/// Parses a term key against the factor names ("intercept", "number", "size_mm*number",
/// "number^2"); InputError for an unknown factor or malformed key.
Term parse_term(const std::string& key, const std::vector<Factor>& factors);

/// Reads a model from its JSON document; `source` names it in error messages.
ResponseModel model_from_json(const nlohmann::json& document, const std::string& source);

/// Reads a model file (size-limited). InputError naming the file and the problem.
ResponseModel load_model(const std::filesystem::path& path);

}  // namespace sagmill::rsm
