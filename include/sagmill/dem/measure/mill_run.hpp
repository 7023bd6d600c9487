#pragma once
// The measurement protocol of one DEM run of a mill, as sag_dem, sag_sweep and any program
// linking sagmill run it:
//
//   configure → fill (insert + settle at rest) → turn → detect the steady state
//   (windowed means of kinetic energy and power agree) → average every probe over a window
//   → result (every probe with its batch-means standard error).
//
// A run that does not settle by max_time_s − average_s averages its last average_s anyway
// and says so (steady = false). The run advances one probe sample at a time, so a caller
// can write frames, checkpoints or progress between samples, or stop on a signal: save()
// and restore() carry the whole protocol state, and a restored run continues bit for bit.
//
//   MillRun run(spec, probes, protocol);
//   run.fill();
//   while (!run.advance_sample()) { /* between samples: VTK, checkpoint, progress */ }
//   const MillRunResult r = run.result();
//
// A warm-started measurement (the sweep's ladder): after one protocol finished, continue
// at another speed with restart_at(ω, protocol): the charge keeps its state, the samples
// start afresh and the steady-state test runs again from the change of speed.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sagmill/dem/drum/mill.hpp"
#include "sagmill/dem/measure/batch_means.hpp"
#include "sagmill/dem/measure/probes.hpp"
#include "sagmill/dem/measure/steady_state.hpp"

namespace sagmill::io {
class ConfigSection;
class CheckpointFile;
}  // namespace sagmill::io

namespace sagmill::dem {

/// How long to turn, when to average, how often to sample.
struct RunProtocol {
  double max_time_s = 40.0;         ///< rotation time after which an unsettled run stops
  double average_s = 10.0;          ///< averaging window once steady
  double sample_interval_s = 0.01;  ///< probe sample interval
  SteadyStateSettings steady;
  /// J/kg (kinetic energy) and W/kg (power) × the charge mass below which a series is
  /// steady (a charge at rest).
  double steady_floor_per_kg = 1e-3;
  /// Averaging never starts before this much rotation time of the protocol (s): a warm
  /// start discards a fixed transient (0: as soon as the steady-state test passes).
  double min_settle_s = 0.0;

  /// Reads [run] (max_time_s, average_s, sample_interval_s) and [steady_state] (window_s,
  /// windows, relative_tolerance, absolute_floor_per_kg) of a sag_dem config.
  static RunProtocol from_config(const io::ConfigSection& root);
  /// InputError unless 0 < average_s ≤ max_time_s and the sample interval is positive.
  void validate(const std::string& where = "run") const;
};

/// What a finished (or interrupted) run measured over its averaging window. Figures are
/// of the simulated domain (for a slice, of the slice; × full_drum_factor for the drum).
struct MillRunResult {
  double omega_rad_s = 0.0;  ///< drum speed at the end
  bool steady = false;       ///< the steady-state test passed before averaging
  double steady_since_s = 0.0;
  double average_start_s = 0.0;
  double average_end_s = 0.0;
  std::size_t average_samples = 0;
  MeanWithError nz_all, nz_free;
  std::vector<MeanWithError> nz_bins_all, nz_bins_free;
  MeanWithError power_w, torque_n_m, kinetic_energy_j;
  MeanWithError free_flight_fraction, carried_over_fraction;
  double shoulder_deg = 0.0, toe_deg = 0.0;  ///< from the mean charge profile
  double full_drum_factor = 1.0;
};

class MillRun {
 public:
  MillRun(MillSpec spec, ProbeSettings probes, RunProtocol protocol);
  ~MillRun();
  MillRun(const MillRun&) = delete;
  MillRun& operator=(const MillRun&) = delete;

  /// Inserts and settles the charge (Mill::fill); the protocol's clock starts at the end.
  void fill();
  /// Advances one sample interval, samples every probe and moves the protocol on.
  /// Returns true once the averaging window is complete (then done() is true).
  bool advance_sample();
  bool done() const { return done_; }
  bool averaging() const { return averaging_; }
  bool steady() const { return steady_; }
  /// Time since the start of rotation (s).
  double time_s() const { return mill_->time_s(); }
  /// When the run ends at the latest: the end of the averaging window once averaging,
  /// else max_time_s (for progress lines).
  double planned_end_s() const;

  /// Warm start: continue the same charge at a new constant speed (driven mode) with a
  /// fresh protocol clock: samples, averaging window, spectra and the steady-state test
  /// start again now. The time series keeps growing (series() holds all of it).
  void restart_at(double omega_rad_s, const RunProtocol& protocol);

  /// The statistics of the averaging window. `interrupted`: for a run stopped before its
  /// end (a signal, a report of a checkpoint): when it had not begun averaging, the
  /// probes are of the last average_s of the samples there are.
  MillRunResult result(bool interrupted = false) const;
  /// The "probes" object of sag_dem's summary.json (docs/sag_dem.md) for the same window.
  nlohmann::json probes_json(bool interrupted = false) const;
  /// The "steady_state" object of summary.json.
  nlohmann::json steady_state_json(bool interrupted = false) const;
  /// The time series (one row per sample, every scalar probe and the NZ sub-bins) as CSV,
  /// with the given provenance line.
  std::string timeseries_csv(const std::string& provenance) const;

  /// Checkpoint: the mill and engine ("mill.*", "sim.*") plus the protocol state under
  /// `prefix` (prefix.series, prefix.window, prefix.spectra, prefix.loop.*).
  void save(io::CheckpointFile& f, const std::string& prefix) const;
  /// Into a MillRun built from the same spec, probes and protocol, not filled. The file is
  /// untrusted input: besides the mill's and the engine's checks (Mill::restore_state), the
  /// series and window must be of this protocol (its zone bins, one sample per sample
  /// interval from the start of rotation up to the state's time, which comes at most two
  /// intervals after the last: save() at a sample boundary, as sag_dem does), the spectra of
  /// the set-up's materials and the loop's times within the run's; InputError naming the
  /// file, section, value and bound, and a refused file leaves the run as it was.
  void restore(const io::CheckpointFile& f, const std::string& prefix);

  Mill& mill() { return *mill_; }
  const Mill& mill() const { return *mill_; }
  const ProbeSettings& probes() const { return probes_; }
  const RunProtocol& protocol() const { return protocol_; }
  const ProbeAccumulator& series() const { return series_; }
  const ProbeAccumulator& window() const { return window_; }
  const ImpactSpectra& spectra() const { return spectra_; }
  const SteadyStateDetector& detector() const { return *detector_; }

 private:
  void init_probes();
  void reset_detector();
  void feed_detector(double t, double ke, double power);
  DrumState drum_state() const;
  /// The window the statistics come from (the averaging window, or for an interrupted
  /// run that never averaged the tail of the series, built into `tail`).
  const ProbeAccumulator& stats_window(bool interrupted, ProbeAccumulator& tail) const;

  MillSpec spec_;
  ProbeSettings probes_;
  RunProtocol protocol_;
  std::unique_ptr<Mill> mill_;
  ProbeAccumulator series_, window_;
  ImpactSpectra spectra_;
  std::unique_ptr<SteadyStateDetector> detector_;
  double schedule_end_s_ = 0.0;    ///< the detector ignores samples before this
  double protocol_start_s_ = 0.0;  ///< rotation time at which the current protocol began
  bool averaging_ = false;
  bool steady_ = false;
  bool done_ = false;
  double steady_since_s_ = 0.0;
  double average_start_s_ = 0.0;
  std::vector<ImpactEvent> impacts_;   // scratch
  std::vector<std::uint32_t> counts_;  // scratch
};

}  // namespace sagmill::dem
