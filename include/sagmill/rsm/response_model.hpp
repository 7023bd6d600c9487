#pragma once
// A fitted polynomial response surface as stored in a model file (JSON), and its
// evaluation. This is the contract between sag_fit (which writes model files) and
// its readers (sag_fit predict, sag_control's target speed, outside tools).
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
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
/// "number^2"); InputError for an unknown factor or malformed key (exponents 1…kMaxPower).
Term parse_term(const std::string& key, const std::vector<Factor>& factors);

/// The model file's format name and the one version this build reads.
inline constexpr const char* kModelFormat = "sagmill-rsm-model";
inline constexpr int kModelFormatVersion = 1;
/// Limits on an untrusted model file (docs/security.md): factors, the exponent of a term.
inline constexpr std::size_t kMaxFactors = 32;
inline constexpr int kMaxPower = 2;

/// InputError unless `name` can be a factor of a model file: not empty, no '*' or '^' (they
/// build the term keys a*b, a^2) nor surrounding spaces, and not "intercept".
void check_factor_name(const std::string& name);

/// Reads a model from its JSON document; `source` names it in error messages. Refused: another
/// `format` than kModelFormat or `format_version` than kModelFormatVersion; factors without a
/// unique valid name and finite low < high; a `model_order` (linear, 2fi, quadratic) whose
/// terms are not exactly the keys of `coefficients` (a term missing, extra or given twice);
/// a coefficient that is not a finite number.
ResponseModel model_from_json(const nlohmann::json& document, const std::string& source);

/// Parses a model file's text: JSON with no key repeated in any object (the parser would keep
/// one silently), then model_from_json. InputError naming `source` and the problem.
ResponseModel parse_model(std::string_view text, const std::string& source);

/// Reads a model file (size-limited). InputError naming the file and the problem.
ResponseModel load_model(const std::filesystem::path& path);

}  // namespace sagmill::rsm
