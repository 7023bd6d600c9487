#include "sagmill/sweep/sweep_runner.hpp"

#include <cerrno>
#include <cstdlib>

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

RunnerSummary run_cases(const SweepConfig& config, const std::vector<Case>& cases,
                        Journal& journal, const RunnerEvents& events) {
  RunnerSummary s;
  std::vector<Case> todo;
  for (const auto& c : cases) {
    if (journal.find(c.key())) {
      ++s.already_done;
    } else {
      todo.push_back(c);
    }
  }
  for (const auto& c : todo) {
    CaseMonitor monitor = [&](double omega, double dem_seconds) {
      if (events.sampling) events.sampling(c, omega, dem_seconds);
      return events.stop_requested && events.stop_requested();
    };
    CaseResult r;
    try {
      r = run_case(config, c, monitor);
    } catch (const CaseInterrupted&) {
      s.interrupted = true;
      return s;
    }
    journal.append(r);
    ++s.run;
    if (r.status == CaseStatus::failed) ++s.failed;
    if (events.recorded) events.recorded(r, s.already_done + s.run, cases.size());
  }
  return s;
}

}  // namespace sagmill::sweep
