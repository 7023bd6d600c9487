#pragma once
// The terms of linear, two-factor-interaction and full quadratic polynomial models, and
// the change of basis between coded (−1…+1) and actual units.
#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "sagmill/rsm/response_model.hpp"

namespace sagmill::rsm {

enum class ModelOrder { linear, two_factor_interaction, quadratic };

/// "linear", "2fi", "quadratic".
std::string order_name(ModelOrder order);
/// Design-Expert's names: "Linear", "2FI", "Quadratic".
std::string order_title(ModelOrder order);
/// Parses "linear", "2fi" or "quadratic"; InputError listing them otherwise.
ModelOrder parse_order(const std::string& name);

/// One exponent per factor; all zero is the intercept.
using Powers = std::vector<int>;

/// Terms of a model over k factors in the order intercept, A, B, …, AB, AC, …, BC, …,
/// A², B², … (as Design-Expert and R rsm's SO() list them).
std::vector<Powers> model_terms(std::size_t k, ModelOrder order);

/// Total degree of a term (0 for the intercept).
int degree(const Powers& p);
/// "FO", "TWI" or "PQ" (R rsm's groups) for a non-intercept term.
std::string rsm_group(const Powers& p);

/// Key in the model file: "intercept", "a", "a*b", "a^2" with the factor names.
std::string term_key(const Powers& p, const std::vector<Factor>& factors);
/// Letter label as in Design-Expert: "Intercept", "A", "AB", "A^2" (factors A, B, …).
std::string term_letters(const Powers& p);

/// Model matrix: one row per run of `z`, one column per term, ∏ z_ij^p_j.
Eigen::MatrixXd model_matrix(const Eigen::MatrixXd& z, const std::vector<Powers>& terms);
/// The term values at one point.
Eigen::VectorXd term_vector(const Eigen::VectorXd& z, const std::vector<Powers>& terms);

/// The matrix T with β_actual = T · β_coded, for coding z_j = (x_j − c_j)/h_j. The term
/// set must be hierarchical (every term's divisors present), as the three orders are.
Eigen::MatrixXd coded_to_actual(const std::vector<Powers>& terms,
                                const std::vector<Factor>& factors);

}  // namespace sagmill::rsm
