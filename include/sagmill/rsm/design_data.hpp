#pragma once
// The runs a response surface is fitted to: factor settings and the response, read
// from a CSV table (sag_sweep's optimal-speed table or anyone's), with the coding of
// each factor onto −1…+1 over its observed range.
#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "sagmill/io/csv.hpp"
#include "sagmill/rsm/response_model.hpp"

namespace sagmill::rsm {

struct DesignData {
  std::string source;             ///< where the runs came from (file name)
  std::vector<Factor> factors;    ///< names and observed ranges (coded −1 … +1)
  std::string response;           ///< response column name
  Eigen::MatrixXd x;              ///< n × k factor settings in actual units
  Eigen::VectorXd y;              ///< n responses
  std::vector<std::size_t> line;  ///< 1-based CSV line of each run, for messages
  std::size_t rows_read = 0;      ///< data rows in the table
  std::size_t rows_excluded = 0;  ///< rows left out because their status was not "ok"

  std::size_t runs() const { return static_cast<std::size_t>(y.size()); }
  /// Settings mapped to coded units: z = (x − centre) / half-range, column by column.
  Eigen::MatrixXd coded() const;
  /// Runs grouped by identical factor settings (exact equality), in sorted order.
  std::vector<std::vector<Eigen::Index>> replicate_groups() const;
  /// Number of distinct factor settings (exactly equal rows count once).
  std::size_t distinct_points() const { return replicate_groups().size(); }
};

/// Centre and half-range of a factor's coding.
inline double coding_centre(const Factor& f) {
  return 0.5 * (f.low + f.high);
}
inline double coding_half_range(const Factor& f) {
  return 0.5 * (f.high - f.low);
}

/// Picks the factor and response columns out of `table`. When a `status` column exists,
/// rows whose status is not "ok" are left out (and counted) before any cell is parsed.
/// InputError for a missing column (naming it and listing those present), a repeated
/// name, a non-numeric or non-finite cell (with line and column), no usable row, or a
/// factor that is constant over the used rows.
DesignData design_from_table(const io::CsvTable& table, const std::vector<std::string>& factors,
                             const std::string& response);

}  // namespace sagmill::rsm
