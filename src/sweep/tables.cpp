#include "sagmill/sweep/tables.hpp"

#include <algorithm>
#include <cstddef>

#include "sagmill/io/atomic_file.hpp"
#include "sagmill/io/csv.hpp"
#include "sagmill/io/provenance.hpp"

namespace sagmill::sweep {
namespace {

using io::format_double;

// Plan order; ties (which a consistent sweep does not have) broken by the parameters so
// the order never depends on the input order.
std::vector<const CaseResult*> in_plan_order(const std::vector<CaseResult>& results) {
  std::vector<const CaseResult*> order;
  order.reserve(results.size());
  for (const auto& r : results)
    order.push_back(&r);
  std::stable_sort(order.begin(), order.end(), [](const CaseResult* a, const CaseResult* b) {
    if (a->c.index != b->c.index) return a->c.index < b->c.index;
    if (a->c.size_mm != b->c.size_mm) return a->c.size_mm < b->c.size_mm;
    return a->c.number < b->c.number;
  });
  return order;
}

std::vector<const SpeedPoint*> by_speed(const CaseResult& r) {
  std::vector<const SpeedPoint*> points;
  for (const auto& p : r.points)
    points.push_back(&p);
  std::stable_sort(points.begin(), points.end(), [](const SpeedPoint* a, const SpeedPoint* b) {
    return a->omega_rad_s < b->omega_rad_s;
  });
  return points;
}

// One line of text (a reason or note with newlines would break the line-based reader).
std::string one_line(std::string s) {
  for (char& c : s) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  return s;
}

std::string count(std::size_t n) {
  return std::to_string(n);
}

io::CsvWriter writer(std::vector<std::string> columns, const std::string& config_hash) {
  io::CsvWriter w(std::move(columns));
  w.comment(io::provenance_comment("sag_sweep", config_hash));
  return w;
}

}  // namespace

std::vector<std::string> optimal_speeds_columns() {
  return {"index",
          "size_mm",
          "number",
          "seed",
          "status",
          "optimal_speed_rad_s",
          "optimal_speed_err_rad_s",
          "nz_max",
          "nz_max_err",
          "power_kw",
          "power_kw_err",
          "torque_kn_m",
          "torque_kn_m_err",
          "nz_max_full",
          "nz_max_full_err",
          "power_full_kw",
          "power_full_kw_err",
          "torque_full_kn_m",
          "torque_full_kn_m_err",
          "full_drum_factor",
          "argmax_omega_rad_s",
          "nz_in_contact_max",
          "speeds_run",
          "points_used",
          "particles",
          "steps",
          "fill_seconds",
          "dem_seconds",
          "strategy",
          "reason"};
}

std::string optimal_speeds_csv(const std::vector<CaseResult>& results,
                               const std::string& config_hash) {
  io::CsvWriter w = writer(optimal_speeds_columns(), config_hash);
  for (const CaseResult* r : in_plan_order(results)) {
    const Optimum& o = r->optimum;
    const double f = r->full_drum_factor;
    const bool ok = r->status == CaseStatus::ok;
    auto cell = [ok](double v) { return ok ? format_double(v) : std::string(); };
    const double p_kw = r->power_at_optimum_w.mean / 1000.0;
    const double p_kw_err = r->power_at_optimum_w.err / 1000.0;
    const double t_kn_m = r->torque_at_optimum_n_m.mean / 1000.0;
    const double t_kn_m_err = r->torque_at_optimum_n_m.err / 1000.0;
    const std::string argmax = o.argmax_index < r->points.size()
                                   ? format_double(r->points[o.argmax_index].omega_rad_s)
                                   : std::string();
    // The largest share of the zone's particles in contact at any speed: ~0 when the zone
    // holds falling particles only, large when it cuts into the bed (docs/sweep.md).
    double in_contact = 0.0;
    for (const auto& p : r->points) {
      if (p.nz.mean > 0.0) in_contact = std::max(in_contact, 1.0 - p.nz_free.mean / p.nz.mean);
    }
    w.row(std::vector<std::string>{count(r->c.index),
                                   format_double(r->c.size_mm),
                                   count(r->c.number),
                                   std::to_string(r->c.seed),
                                   to_string(r->status),
                                   cell(o.omega_rad_s),
                                   cell(o.omega_err_rad_s),
                                   cell(o.nz_max),
                                   cell(o.nz_max_err),
                                   cell(p_kw),
                                   cell(p_kw_err),
                                   cell(t_kn_m),
                                   cell(t_kn_m_err),
                                   cell(o.nz_max * f),
                                   cell(o.nz_max_err * f),
                                   cell(p_kw * f),
                                   cell(p_kw_err * f),
                                   cell(t_kn_m * f),
                                   cell(t_kn_m_err * f),
                                   format_double(f),
                                   argmax,
                                   r->points.empty() ? std::string() : format_double(in_contact),
                                   count(r->points.size()),
                                   ok ? count(o.points_used) : std::string(),
                                   count(r->particles),
                                   std::to_string(r->steps),
                                   format_double(r->fill_seconds),
                                   format_double(r->dem_seconds),
                                   one_line(r->strategy),
                                   one_line(r->reason)});
  }
  return w.str();
}

std::string nz_curves_csv(const std::vector<CaseResult>& results, const std::string& config_hash) {
  std::size_t bins = 0;
  for (const auto& r : results) {
    for (const auto& p : r.points)
      bins = std::max(bins, p.nz_bins.size());
  }
  std::vector<std::string> columns = {
      "index", "size_mm", "number", "status", "omega_rad_s", "nz", "nz_err", "nz_free",
      "nz_free_err", "power_kw", "power_kw_err", "torque_kn_m", "torque_kn_m_err", "steady",
      "settle_s", "average_s", "dem_seconds",
      // The full drum's equivalents of the extensive columns (of a slice: × the factor),
      // which a drive reads as the mill's load (docs/control.md).
      "full_drum_factor", "nz_full", "nz_full_err", "power_full_kw", "power_full_kw_err",
      "torque_full_kn_m", "torque_full_kn_m_err"};
  for (std::size_t k = 0; k < bins; ++k)
    columns.push_back("nz_bin_" + count(k));
  for (std::size_t k = 0; k < bins; ++k)
    columns.push_back("nz_bin_" + count(k) + "_err");

  io::CsvWriter w = writer(std::move(columns), config_hash);
  for (const CaseResult* r : in_plan_order(results)) {
    const double f = r->full_drum_factor;
    for (const SpeedPoint* p : by_speed(*r)) {
      std::vector<std::string> cells = {count(r->c.index),
                                        format_double(r->c.size_mm),
                                        count(r->c.number),
                                        to_string(r->status),
                                        format_double(p->omega_rad_s),
                                        format_double(p->nz.mean),
                                        format_double(p->nz.err),
                                        format_double(p->nz_free.mean),
                                        format_double(p->nz_free.err),
                                        format_double(p->power_w.mean / 1000.0),
                                        format_double(p->power_w.err / 1000.0),
                                        format_double(p->torque_n_m.mean / 1000.0),
                                        format_double(p->torque_n_m.err / 1000.0),
                                        p->steady ? "1" : "0",
                                        format_double(p->settle_s),
                                        format_double(p->average_s),
                                        format_double(p->dem_seconds),
                                        format_double(f),
                                        format_double(p->nz.mean * f),
                                        format_double(p->nz.err * f),
                                        format_double(p->power_w.mean / 1000.0 * f),
                                        format_double(p->power_w.err / 1000.0 * f),
                                        format_double(p->torque_n_m.mean / 1000.0 * f),
                                        format_double(p->torque_n_m.err / 1000.0 * f)};
      for (std::size_t k = 0; k < bins; ++k)
        cells.push_back(k < p->nz_bins.size() ? format_double(p->nz_bins[k].mean) : "");
      for (std::size_t k = 0; k < bins; ++k)
        cells.push_back(k < p->nz_bins.size() ? format_double(p->nz_bins[k].err) : "");
      w.row(cells);
    }
  }
  return w.str();
}

void write_sweep_tables(const std::filesystem::path& out_dir,
                        const std::vector<CaseResult>& results, const std::string& config_hash) {
  io::write_file_atomically(out_dir / kOptimalSpeedsFile, optimal_speeds_csv(results, config_hash));
  io::write_file_atomically(out_dir / kNzCurvesFile, nz_curves_csv(results, config_hash));
}

}  // namespace sagmill::sweep
