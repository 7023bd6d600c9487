#pragma once
// The [output] table of a sag_dem config: what sag_dem writes beside the protocol's
// results. In the library (not the app) so that sag_sweep, which accepts a sag_dem
// config as its base and ignores [output], validates it with the same keys, defaults
// and ranges, and so that the configuration reference can record them.
#include "sagmill/io/config.hpp"

namespace sagmill::dem {

struct OutputSettings {
  bool vtk = true;
  double vtk_interval_s = 1.0;  ///< 0: only the final frame
  bool png = true;
  double checkpoint_interval_s = 0.0;  ///< simulated seconds; 0: only on SIGINT/SIGTERM
};

/// Reads root.section("output").
OutputSettings read_output_settings(const io::ConfigSection& root);

}  // namespace sagmill::dem
