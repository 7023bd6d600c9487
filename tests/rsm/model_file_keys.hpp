#pragma once
// The top-level keys every sag_fit model file must have (issue 6, "The JSON model"),
// shared by the unit and integration tests.
#include <array>

namespace sagmill::rsm::testdata {

// clang-format off
inline constexpr std::array<const char*, 22> kModelFileKeys{
    "factors", "response", "n", "coefficients", "coded_coefficients", "std_errors",
    "p_values", "r2", "adj_r2", "pred_r2", "press", "model", "anova", "residual",
    "lack_of_fit", "pure_error", "stationary_point", "optimum", "version", "generator",
    "covariance", "fit_summary"};
// clang-format on

}  // namespace sagmill::rsm::testdata
