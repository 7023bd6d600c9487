#pragma once
// Histogram with logarithmically spaced bins, for collision energy spectra that span
// many decades. Values below the first edge and above the last are counted apart.
#include <cstddef>
#include <vector>

namespace sagmill::dem {

class LogHistogram {
 public:
  /// `bins` bins evenly spaced in log10 between `min_value` and `max_value` (> 0).
  LogHistogram(double min_value, double max_value, std::size_t bins);

  void add(double value, double weight = 1.0);
  /// Adds another histogram with identical bins (for per-thread partial histograms).
  void merge(const LogHistogram& other);

  std::size_t bins() const { return counts_.size(); }
  double lower_edge(std::size_t bin) const;
  double upper_edge(std::size_t bin) const { return lower_edge(bin + 1); }
  double count(std::size_t bin) const { return counts_[bin]; }
  double underflow() const { return underflow_; }
  double overflow() const { return overflow_; }
  double total() const;

 private:
  double log_min_ = 0.0;
  double log_width_ = 0.0;
  std::vector<double> counts_;
  double underflow_ = 0.0;
  double overflow_ = 0.0;
};

}  // namespace sagmill::dem
