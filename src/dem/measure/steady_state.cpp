#include "sagmill/dem/measure/steady_state.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "sagmill/io/error.hpp"

namespace sagmill::dem {

SteadyStateDetector::SteadyStateDetector(SteadyStateSettings settings,
                                         std::vector<std::string> series_names)
    : settings_(settings),
      names_(std::move(series_names)),
      sums_(names_.size(), 0.0),
      window_means_(names_.size()) {
  if (!(settings_.window_s > 0.0)) throw InputError("steady state: window_s must be > 0");
  if (settings_.windows < 2) throw InputError("steady state: windows must be >= 2");
  if (!(settings_.relative_tolerance > 0.0)) {
    throw InputError("steady state: relative_tolerance must be > 0");
  }
}

void SteadyStateDetector::add(double t, const std::vector<double>& values) {
  if (values.size() != names_.size()) {
    throw std::logic_error("SteadyStateDetector::add: wrong number of series");
  }
  if (!started_) {
    started_ = true;
    window_start_ = t;
  }
  while (t >= window_start_ + settings_.window_s)
    close_window(window_start_ + settings_.window_s);
  for (std::size_t k = 0; k < values.size(); ++k)
    sums_[k] += values[k];
  ++count_;
}

void SteadyStateDetector::close_window(double t_end) {
  if (count_ > 0) {
    for (std::size_t k = 0; k < sums_.size(); ++k) {
      window_means_[k].push_back(sums_[k] / static_cast<double>(count_));
      sums_[k] = 0.0;
    }
    count_ = 0;
  }
  window_start_ = t_end;
  if (steady_) return;
  const auto spread = last_relative_spread();
  if (spread.empty()) return;
  if (std::all_of(spread.begin(), spread.end(),
                  [&](double s) { return s <= settings_.relative_tolerance; })) {
    steady_ = true;
    steady_since_ = t_end;
  }
}

std::vector<double> SteadyStateDetector::last_relative_spread() const {
  std::vector<double> out;
  if (window_means_.empty() || window_means_[0].size() < settings_.windows) return out;
  for (const auto& means : window_means_) {
    const auto first = means.end() - static_cast<std::ptrdiff_t>(settings_.windows);
    const auto [lo, hi] = std::minmax_element(first, means.end());
    double scale = 0.0;
    for (auto it = first; it != means.end(); ++it)
      scale = std::max(scale, std::abs(*it));
    out.push_back(scale <= settings_.absolute_floor ? 0.0 : (*hi - *lo) / scale);
  }
  return out;
}

}  // namespace sagmill::dem
