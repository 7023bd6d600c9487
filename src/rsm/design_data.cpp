#include "sagmill/rsm/design_data.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "sagmill/io/csv.hpp"
#include "sagmill/io/error.hpp"

namespace sagmill::rsm {

Eigen::MatrixXd DesignData::coded() const {
  Eigen::MatrixXd z(x.rows(), x.cols());
  for (Eigen::Index j = 0; j < x.cols(); ++j) {
    const auto& f = factors[static_cast<std::size_t>(j)];
    z.col(j) = (x.col(j).array() - coding_centre(f)) / coding_half_range(f);
  }
  return z;
}

std::vector<std::vector<Eigen::Index>> DesignData::replicate_groups() const {
  std::map<std::vector<double>, std::vector<Eigen::Index>> groups;
  for (Eigen::Index i = 0; i < x.rows(); ++i) {
    std::vector<double> point(static_cast<std::size_t>(x.cols()));
    for (Eigen::Index j = 0; j < x.cols(); ++j)
      point[static_cast<std::size_t>(j)] = x(i, j);
    groups[point].push_back(i);
  }
  std::vector<std::vector<Eigen::Index>> out;
  for (auto& [point, rows] : groups)
    out.push_back(std::move(rows));
  return out;
}

DesignData design_from_table(const io::CsvTable& table, const std::vector<std::string>& factors,
                             const std::string& response) {
  if (factors.empty()) throw InputError("no factors given (e.g. --factors size_mm,number)");
  std::set<std::string> names;
  for (const auto& f : factors) {
    if (f.empty()) throw InputError("an empty factor name in the factor list");
    check_factor_name(f);
    if (!names.insert(f).second) throw InputError("factor '" + f + "' is listed twice");
  }
  if (names.count(response)) {
    throw InputError("column '" + response + "' cannot be both a factor and the response");
  }
  std::vector<std::size_t> cols;
  for (const auto& f : factors)
    cols.push_back(table.column(f));
  const std::size_t ycol = table.column(response);

  DesignData d;
  d.source = table.source;
  d.response = response;
  d.rows_read = table.rows.size();
  std::vector<std::size_t> used;
  const bool has_status = table.has_column("status");
  const std::size_t scol = has_status ? table.column("status") : 0;
  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    if (has_status && table.rows[r][scol] != "ok") {
      ++d.rows_excluded;
      continue;
    }
    used.push_back(r);
  }
  if (used.empty()) {
    throw InputError(table.source + ": no usable rows (" + std::to_string(d.rows_read) +
                     " data rows, " + std::to_string(d.rows_excluded) +
                     " left out because their status is not 'ok')");
  }
  const auto n = static_cast<Eigen::Index>(used.size());
  const auto k = static_cast<Eigen::Index>(factors.size());
  d.x.resize(n, k);
  d.y.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const std::size_t r = used[static_cast<std::size_t>(i)];
    for (Eigen::Index j = 0; j < k; ++j)
      d.x(i, j) = table.number(r, cols[static_cast<std::size_t>(j)]);
    d.y(i) = table.number(r, ycol);
    d.line.push_back(table.line_of_row[r]);
  }
  for (Eigen::Index j = 0; j < k; ++j) {
    Factor f{factors[static_cast<std::size_t>(j)], d.x.col(j).minCoeff(), d.x.col(j).maxCoeff()};
    if (!std::isfinite(f.high - f.low)) {
      throw InputError(table.source + ": factor '" + f.name + "' spans " +
                       io::format_double(f.low) + " to " + io::format_double(f.high) +
                       ", a range that overflows a double; rescale the column (another unit)");
    }
    if (!(f.high > f.low)) {
      throw InputError(table.source + ": factor '" + f.name + "' is constant (" +
                       io::format_double(f.low) + " in all " + std::to_string(n) +
                       " used rows); a constant factor cannot be coded or estimated");
    }
    d.factors.push_back(f);
  }
  return d;
}

}  // namespace sagmill::rsm
