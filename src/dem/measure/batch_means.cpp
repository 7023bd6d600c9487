#include "sagmill/dem/measure/batch_means.hpp"

#include <cmath>

namespace sagmill::dem {

MeanWithError batch_means(const std::vector<double>& samples, std::size_t batches) {
  MeanWithError r;
  r.samples = samples.size();
  if (samples.empty()) return r;
  double sum = 0.0;
  for (const double s : samples)
    sum += s;
  r.mean = sum / static_cast<double>(samples.size());
  if (batches < 2) return r;
  const std::size_t per_batch = samples.size() / batches;
  if (per_batch == 0) return r;
  r.batches = batches;
  std::vector<double> means(batches, 0.0);
  double grand = 0.0;
  for (std::size_t b = 0; b < batches; ++b) {
    double s = 0.0;
    for (std::size_t k = 0; k < per_batch; ++k)
      s += samples[b * per_batch + k];
    means[b] = s / static_cast<double>(per_batch);
    grand += means[b];
  }
  grand /= static_cast<double>(batches);
  double var = 0.0;
  for (const double m : means)
    var += (m - grand) * (m - grand);
  var /= static_cast<double>(batches - 1);
  r.standard_error = std::sqrt(var / static_cast<double>(batches));
  return r;
}

}  // namespace sagmill::dem
