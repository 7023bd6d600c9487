// MPI distribution of a sweep's cases (built with SAGMILL_WITH_MPI; mpi_stub.cpp otherwise).
// Rank 0 keeps the journal and hands out cases one at a time; every rank, rank 0 included,
// runs cases. Rank 0 answers requests between the samples of its own case (a DEM sample is
// milliseconds of work), so no rank sits idle as a pure coordinator.
#include <mpi.h>

#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "sagmill/io/error.hpp"
#include "sagmill/sweep/case_json.hpp"
#include "sagmill/sweep/run_case.hpp"
#include "sagmill/sweep/sweep_runner.hpp"

namespace sagmill::sweep {

namespace {

constexpr int kRequest = 1;  // worker → 0: the finished case as JSON text (empty: none)
constexpr int kAssign = 2;   // 0 → worker: plan position to run, or −1: no more
constexpr int kLeave = 3;    // worker → 0: stopped (signal), takes no more cases

class Coordinator {
 public:
  Coordinator(const std::vector<Case>& cases, Journal& journal, const RunnerEvents& events,
              RunnerSummary& summary, int workers)
      : cases_(cases), journal_(journal), events_(events), summary_(summary), active_(workers) {
    for (std::size_t k = 0; k < cases.size(); ++k) {
      if (journal.find(cases[k].key())) {
        ++summary_.already_done;
      } else {
        todo_.push_back(static_cast<long long>(k));
      }
    }
  }

  /// The next case for anyone, or −1.
  long long take() {
    if (stopping_ || next_ >= todo_.size()) return -1;
    return todo_[next_++];
  }

  void record(const CaseResult& r) {
    journal_.append(r);
    ++summary_.run;
    if (r.status == CaseStatus::failed) ++summary_.failed;
    if (events_.recorded) events_.recorded(r, summary_.already_done + summary_.run, cases_.size());
  }

  /// Answers every request waiting now.
  void service() {
    for (;;) {
      int flag = 0;
      MPI_Status st;
      MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
      if (!flag) return;
      int n = 0;
      MPI_Get_count(&st, MPI_CHAR, &n);
      std::string text(static_cast<std::size_t>(n), '\0');
      MPI_Recv(text.data(), n, MPI_CHAR, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD,
               MPI_STATUS_IGNORE);
      if (st.MPI_TAG == kLeave) {
        --active_;
        continue;
      }
      if (!text.empty()) {
        record(case_from_json(nlohmann::json::parse(text)));
        ++summary_.from_other_ranks;
      }
      const long long assign = take();
      MPI_Send(&assign, 1, MPI_LONG_LONG, st.MPI_SOURCE, kAssign, MPI_COMM_WORLD);
      if (assign < 0) --active_;
    }
  }

  void stop() { stopping_ = true; }
  int active() const { return active_; }

 private:
  const std::vector<Case>& cases_;
  Journal& journal_;
  const RunnerEvents& events_;
  RunnerSummary& summary_;
  std::vector<long long> todo_;
  std::size_t next_ = 0;
  int active_;
  bool stopping_ = false;
};

RunnerSummary run_rank0(const SweepConfig& config, const std::vector<Case>& cases, Journal& journal,
                        const RunnerEvents& events, int size) {
  RunnerSummary s;
  Coordinator co(cases, journal, events, s, size - 1);
  for (;;) {
    co.service();
    const long long k = co.take();
    if (k < 0) break;
    const Case& c = cases[static_cast<std::size_t>(k)];
    CaseMonitor monitor = [&](double omega, double dem_seconds) {
      co.service();
      if (events.sampling) events.sampling(c, omega, dem_seconds);
      return events.stop_requested && events.stop_requested();
    };
    try {
      co.record(run_case(config, c, monitor));
    } catch (const CaseInterrupted&) {
      s.interrupted = true;
      co.stop();
      break;
    }
  }
  // Wait for the other ranks' last cases (or their leave on a signal).
  while (co.active() > 0) {
    co.service();
    if (events.stop_requested && events.stop_requested()) {
      s.interrupted = true;
      co.stop();
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return s;
}

RunnerSummary run_worker(const SweepConfig& config, const std::vector<Case>& cases,
                         const RunnerEvents& events) {
  RunnerSummary s;
  std::string payload;
  for (;;) {
    MPI_Send(payload.data(), static_cast<int>(payload.size()), MPI_CHAR, 0, kRequest,
             MPI_COMM_WORLD);
    long long k = -1;
    MPI_Recv(&k, 1, MPI_LONG_LONG, 0, kAssign, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (k < 0) break;
    const Case& c = cases[static_cast<std::size_t>(k)];
    CaseMonitor monitor = [&](double omega, double dem_seconds) {
      if (events.sampling) events.sampling(c, omega, dem_seconds);
      return events.stop_requested && events.stop_requested();
    };
    try {
      const CaseResult r = run_case(config, c, monitor);
      ++s.run;
      if (r.status == CaseStatus::failed) ++s.failed;
      payload = case_to_json(r).dump();
    } catch (const CaseInterrupted&) {
      s.interrupted = true;
      MPI_Send(nullptr, 0, MPI_CHAR, 0, kLeave, MPI_COMM_WORLD);
      break;
    }
  }
  return s;
}

}  // namespace

bool mpi_built() {
  return true;
}

RunnerSummary run_cases_mpi(const SweepConfig& config, const std::vector<Case>& cases,
                            Journal* journal, const RunnerEvents& events) {
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  RunnerSummary s;
  if (rank == 0) {
    if (!journal) throw std::logic_error("run_cases_mpi: rank 0 needs the journal");
    s = run_rank0(config, cases, *journal, events, size);
  } else {
    s = run_worker(config, cases, events);
  }
  MPI_Barrier(MPI_COMM_WORLD);
  return s;
}

MpiSession::MpiSession(int& argc, char**& argv, bool enable) {
  if (!enable) return;
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  active_ = true;
}

MpiSession::~MpiSession() {
  if (active_) MPI_Finalize();
}

}  // namespace sagmill::sweep
