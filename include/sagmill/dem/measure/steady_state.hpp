#pragma once
// Steady-state detection for DEM probes: a run is steady once the means of the last
// few consecutive windows of each monitored series (kinetic energy, power, ...) agree
// within a relative tolerance. Averaging starts only then, so start-up transients do
// not bias NZ or power.
#include <cstddef>
#include <string>
#include <vector>

namespace sagmill::dem {

struct SteadyStateSettings {
  double window_s = 1.0;             ///< length of one window of simulated time
  std::size_t windows = 3;           ///< consecutive windows that must agree
  double relative_tolerance = 0.05;  ///< max |mean_i − mean_j| / max|mean|
  double absolute_floor = 1e-12;  ///< below this scale a series counts as steady (e.g. zero power)
};

class SteadyStateDetector {
 public:
  SteadyStateDetector(SteadyStateSettings settings, std::vector<std::string> series_names);

  /// Adds one sample per series at time t (s); samples must come in increasing time.
  void add(double t, const std::vector<double>& values);
  /// True from the first time all series were steady; stays true.
  bool steady() const { return steady_; }
  /// Time at which steadiness was first detected (end of the last agreeing window).
  double steady_since_s() const { return steady_since_; }
  /// Per series, the spread of the last windows' means relative to their scale
  /// (for reporting how close an unsettled run came).
  std::vector<double> last_relative_spread() const;
  const std::vector<std::string>& names() const { return names_; }

 private:
  void close_window(double t_end);

  SteadyStateSettings settings_;
  std::vector<std::string> names_;
  double window_start_ = 0.0;
  bool started_ = false;
  std::vector<double> sums_;
  std::size_t count_ = 0;
  std::vector<std::vector<double>> window_means_;  // per series
  bool steady_ = false;
  double steady_since_ = 0.0;
};

}  // namespace sagmill::dem
