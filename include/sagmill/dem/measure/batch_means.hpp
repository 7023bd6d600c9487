#pragma once
// Mean and standard error of a correlated time series by the method of batch means:
// the samples are cut into B contiguous batches, and the spread of the batch means
// estimates the error of the overall mean. Successive DEM samples are strongly
// correlated, so the naive σ/√n would understate the error.
#include <cstddef>
#include <vector>

namespace sagmill::dem {

struct MeanWithError {
  double mean = 0.0;
  double standard_error = 0.0;  ///< of the mean; 0 when fewer than 2 batches
  std::size_t samples = 0;
  std::size_t batches = 0;
};

/// Batch-means estimate with `batches` batches (default 10). Samples that do not fill the
/// last batch are used for the mean but not for the error.
MeanWithError batch_means(const std::vector<double>& samples, std::size_t batches = 10);

}  // namespace sagmill::dem
