#pragma once
// Wall-clock seconds the engine spends in each pass of its time steps: what a profile of a
// whole run reads (sag_dem's summary.json "timings"), without a profiler. Timings only:
// nothing here takes part in a result.

namespace sagmill::dem {

/// Seconds since the Simulation was made, per pass. Read on the master thread between
/// parallel regions, so a pass's time includes its barrier waits (what the threads lose to
/// imbalance shows up in the pass that has it).
struct PhaseTimes {
  double kick_drift_s = 0.0;     ///< first half-kick and drift (when not fused into a force pass)
  double rebuild_s = 0.0;        ///< neighbour list, reorder, packed copies, wall caches
  double rebuild_list_s = 0.0;   ///< of rebuild_s: the neighbour list (search, merge, index)
  double rebuild_walls_s = 0.0;  ///< of rebuild_s: the walls' caches
  double pair_s = 0.0;           ///< pair pass (with the fused second kick and next drift)
  double wall_s = 0.0;           ///< gather: wall contacts, per-particle sums, integration
  double bookkeeping_s = 0.0;    ///< wall-contact entries, fault checks, SoA sync
  double hook_s = 0.0;           ///< the per-step hook (e.g. a drum speed set from outside)

  /// The sum of the passes (rebuild_list_s and rebuild_walls_s are parts of rebuild_s).
  double total_s() const {
    return kick_drift_s + rebuild_s + pair_s + wall_s + bookkeeping_s + hook_s;
  }
};

}  // namespace sagmill::dem
