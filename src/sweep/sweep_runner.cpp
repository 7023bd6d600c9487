#include "sagmill/sweep/sweep_runner.hpp"

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <exception>
#include <mutex>
#include <thread>

#include "sagmill/io/error.hpp"
#include "sagmill/sweep/run_case.hpp"

namespace sagmill::sweep {

Shard Shard::parse(const std::string& text) {
  const auto slash = text.find('/');
  auto bad = [&] {
    return InputError("--shard '" + text + "': expected i/n with 1 <= i <= n (e.g. 2/8)");
  };
  if (slash == std::string::npos || slash == 0 || slash + 1 >= text.size()) throw bad();
  const std::string a = text.substr(0, slash), b = text.substr(slash + 1);
  if (a.find_first_not_of("0123456789") != std::string::npos ||
      b.find_first_not_of("0123456789") != std::string::npos || a.size() > 9 || b.size() > 9) {
    throw bad();
  }
  Shard s;
  s.index = std::stoul(a);
  s.count = std::stoul(b);
  if (s.index < 1 || s.count < 1 || s.index > s.count) throw bad();
  return s;
}

std::vector<Case> select_shard(const std::vector<Case>& cases, const Shard& shard) {
  std::vector<Case> out;
  for (const auto& c : cases) {
    if (c.index % shard.count == shard.index - 1) out.push_back(c);
  }
  return out;
}

RunnerSummary run_cases(const SweepConfig& config, const std::vector<Case>& cases, Journal& journal,
                        const RunnerEvents& events, std::size_t jobs) {
  RunnerSummary s;
  std::vector<Case> todo;
  for (const auto& c : cases) {
    if (journal.find(c.key())) {
      ++s.already_done;
    } else {
      todo.push_back(c);
    }
  }
  jobs = std::max<std::size_t>(1, std::min(jobs, todo.size()));
  const int threads_per_job =
      std::max(1, omp_get_max_threads() / static_cast<int>(std::max<std::size_t>(1, jobs)));
  std::mutex lock;  // the journal, the summary and the events
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  std::exception_ptr error;
  auto worker = [&] {
    if (jobs > 1) omp_set_num_threads(threads_per_job);  // this thread's own ICV
    for (;;) {
      const std::size_t k = next++;
      if (k >= todo.size() || stop) return;
      const Case& c = todo[k];
      CaseMonitor monitor = [&](double omega, double dem_seconds) {
        if (events.sampling) {
          std::lock_guard<std::mutex> g(lock);
          events.sampling(c, omega, dem_seconds);
        }
        return stop || (events.stop_requested && events.stop_requested());
      };
      try {
        CaseResult r = run_case(config, c, monitor);
        std::lock_guard<std::mutex> g(lock);
        journal.append(r);
        ++s.run;
        if (r.status == CaseStatus::failed) ++s.failed;
        if (events.recorded) events.recorded(r, s.already_done + s.run, cases.size());
      } catch (const CaseInterrupted&) {
        std::lock_guard<std::mutex> g(lock);
        s.interrupted = true;
        stop = true;
        return;
      } catch (...) {  // the journal could not be written: stop everything, report it
        std::lock_guard<std::mutex> g(lock);
        if (!error) error = std::current_exception();
        stop = true;
        return;
      }
    }
  };
  if (jobs == 1) {
    worker();
  } else {
    std::vector<std::thread> pool;
    for (std::size_t j = 0; j < jobs; ++j)
      pool.emplace_back(worker);
    for (auto& t : pool)
      t.join();
  }
  if (error) std::rethrow_exception(error);
  return s;
}

}  // namespace sagmill::sweep
