#include "sagmill/dem/measure/log_histogram.hpp"

#include <cmath>
#include <stdexcept>

#include "sagmill/io/error.hpp"

namespace sagmill::dem {

LogHistogram::LogHistogram(double min_value, double max_value, std::size_t bins) {
  if (!(min_value > 0.0) || !(max_value > min_value) || !std::isfinite(max_value) || bins == 0) {
    throw InputError("histogram: need 0 < min < max (finite) and at least one bin");
  }
  log_min_ = std::log10(min_value);
  log_width_ = (std::log10(max_value) - log_min_) / static_cast<double>(bins);
  counts_.assign(bins, 0.0);
}

void LogHistogram::add(double value, double weight) {
  if (!(value > 0.0) || std::log10(value) < log_min_) {
    underflow_ += weight;
    return;
  }
  const double pos = (std::log10(value) - log_min_) / log_width_;
  const auto bin = static_cast<std::size_t>(pos);
  if (bin >= counts_.size()) {
    overflow_ += weight;
  } else {
    counts_[bin] += weight;
  }
}

void LogHistogram::merge(const LogHistogram& other) {
  if (other.counts_.size() != counts_.size() || other.log_min_ != log_min_ ||
      other.log_width_ != log_width_) {
    throw std::logic_error("LogHistogram::merge: different bins");
  }
  for (std::size_t i = 0; i < counts_.size(); ++i)
    counts_[i] += other.counts_[i];
  underflow_ += other.underflow_;
  overflow_ += other.overflow_;
}

double LogHistogram::lower_edge(std::size_t bin) const {
  return std::pow(10.0, log_min_ + log_width_ * static_cast<double>(bin));
}

double LogHistogram::total() const {
  double t = underflow_ + overflow_;
  for (const double c : counts_)
    t += c;
  return t;
}

}  // namespace sagmill::dem
