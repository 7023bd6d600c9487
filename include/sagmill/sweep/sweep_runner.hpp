#pragma once
// Runs the cases of a sweep and records each in the journal the moment it finishes, so a
// sweep killed at any point and started again repeats and loses nothing. Cases already in
// the journal are skipped; a case that fails is recorded as failed and the sweep goes on.
//
// Distribution over existing engines: array-job shards (select_shard, one journal per
// shard, merged afterwards) and MPI ranks (run_cases_mpi: ranks take cases one at a time
// from rank 0, which keeps the journal; OpenMP threads inside each rank). A case's result
// depends only on the case (its seed comes from its parameters), never on where it ran.
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "sagmill/sweep/case_result.hpp"
#include "sagmill/sweep/journal.hpp"
#include "sagmill/sweep/sweep_config.hpp"

namespace sagmill::sweep {

/// A shard i of n (1 ≤ i ≤ n): the cases whose plan index k has k mod n = i − 1 (round
/// robin, so sizes and numbers spread evenly over the shards).
struct Shard {
  std::size_t index = 1;
  std::size_t count = 1;
  /// Parses "i/n"; InputError otherwise.
  static Shard parse(const std::string& text);
  std::string str() const { return std::to_string(index) + "/" + std::to_string(count); }
};

std::vector<Case> select_shard(const std::vector<Case>& cases, const Shard& shard);

/// What the runner tells its caller as it goes.
struct RunnerEvents {
  /// Between samples of a running case; true stops the sweep (the case is not recorded).
  std::function<bool()> stop_requested;
  /// After each recorded case: the result, cases done and to do in this process.
  std::function<void(const CaseResult&, std::size_t done, std::size_t total)> recorded;
  /// Between samples: the case running and its simulated time so far.
  std::function<void(const Case&, double omega_rad_s, double dem_seconds)> sampling;
};

struct RunnerSummary {
  std::size_t already_done = 0;      ///< in the journal before this run
  std::size_t run = 0;               ///< run and recorded now
  std::size_t failed = 0;            ///< of them, failed
  bool interrupted = false;          ///< stopped by stop_requested before the end
  std::size_t from_other_ranks = 0;  ///< MPI rank 0: of `run`, cases other ranks ran
};

/// Runs `cases` (those not yet in the journal): one after another (jobs = 1), or `jobs`
/// cases at a time on threads of this process, the OpenMP threads shared out among them
/// (small charges run faster as several one-thread cases than as one case on all threads;
/// results are the same bits either way). Events are called under one lock.
RunnerSummary run_cases(const SweepConfig& config, const std::vector<Case>& cases, Journal& journal,
                        const RunnerEvents& events = {}, std::size_t jobs = 1);

/// True when this build distributes over MPI (SAGMILL_WITH_MPI).
bool mpi_built();

/// MPI: every rank calls this with the same config and cases; rank 0 passes the journal
/// (others null). Ranks take the next case from rank 0 when they are free; rank 0 runs
/// cases too and answers between its samples. Returns on every rank when all are done.
RunnerSummary run_cases_mpi(const SweepConfig& config, const std::vector<Case>& cases,
                            Journal* journal, const RunnerEvents& events = {});

/// MPI environment for the app's main (no-op objects without MPI).
class MpiSession {
 public:
  /// Initialises MPI when `enable` (sag_sweep run --mpi); InputError when it is asked for
  /// in a build without MPI.
  MpiSession(int& argc, char**& argv, bool enable);
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }
  bool active() const { return active_; }

 private:
  int rank_ = 0;
  int size_ = 1;
  bool active_ = false;
};

}  // namespace sagmill::sweep
