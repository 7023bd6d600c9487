// sagmill.sweep_*: the sweep of sag_sweep (docs/sweep.md) run in-process on threads, into
// the same output folder (plan.json, journal.jsonl, the tables, sweep.json).
#include <omp.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <optional>
#include <string>
#include <vector>

#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "convert.hpp"
#include "sagmill/io/csv.hpp"
#include "sweep_session.hpp"

namespace sagmill::python {

namespace {

namespace ss = app::sweep_session;
namespace sw = sagmill::sweep;
namespace fs = std::filesystem;

// A CSV table as columns: integers (every cell digits, as the seeds) as int64 arrays (uint64
// beyond its range), other numbers as float64 arrays (an empty cell is NaN), any other
// column as a list of str; a pandas DataFrame of them when `frame` and pandas imports.
py::object column(const io::CsvTable& t, std::size_t c) {
  bool integer = true, negative = false, big = false;
  for (const auto& row : t.rows) {
    const std::string& cell = row[c];
    const std::size_t digits = !cell.empty() && cell[0] == '-' ? 1 : 0;
    if (cell.size() == digits ||
        cell.find_first_not_of("0123456789", digits) != std::string::npos) {
      integer = false;
      break;
    }
    negative = negative || digits == 1;
    big = big || (digits == 0 && std::strtoull(cell.c_str(), nullptr, 10) >
                                     static_cast<unsigned long long>(INT64_MAX));
  }
  if (integer && !t.rows.empty() && !(negative && big)) {
    if (big) {
      std::vector<std::uint64_t> v;
      for (const auto& row : t.rows)
        v.push_back(std::strtoull(row[c].c_str(), nullptr, 10));
      return adopt(std::move(v));
    }
    std::vector<std::int64_t> v;
    for (const auto& row : t.rows)
      v.push_back(std::strtoll(row[c].c_str(), nullptr, 10));
    return adopt(std::move(v));
  }
  std::vector<double> v;
  for (const auto& row : t.rows) {
    const std::string& cell = row[c];
    if (cell.empty()) {
      v.push_back(std::nan(""));
      continue;
    }
    char* end = nullptr;
    const double x = std::strtod(cell.c_str(), &end);
    if (end != cell.c_str() + cell.size()) {
      py::list l;
      for (const auto& r : t.rows)
        l.append(r[c]);
      return std::move(l);
    }
    v.push_back(x);
  }
  return adopt(std::move(v));
}

py::object columns(const io::CsvTable& t, bool frame) {
  py::dict d;
  for (std::size_t c = 0; c < t.header.size(); ++c)
    d[py::str(t.header[c])] = column(t, c);
  if (frame) {
    try {
      return py::module_::import("pandas").attr("DataFrame")(d);
    } catch (py::error_already_set& e) {
      if (!e.matches(PyExc_ImportError)) throw;
    }
  }
  return std::move(d);
}

py::dict tables(const std::string& dir, bool frame) {
  py::dict d;
  d["optimal_speeds"] = columns(io::read_csv(fs::path(dir) / sw::kOptimalSpeedsFile), frame);
  d["nz_curves"] = columns(io::read_csv(fs::path(dir) / sw::kNzCurvesFile), frame);
  return d;
}

py::dict plan(const std::string& config, const std::string& strategy) {
  const sw::SweepConfig c = sw::read_sweep_config(config, strategy);
  const auto cases = sw::plan_cases(c);
  py::list l;
  for (const auto& k : cases) {
    py::dict d;
    d["index"] = k.index;
    d["key"] = k.key();
    d["size_mm"] = k.size_mm;
    d["number"] = k.number;
    d["seed"] = k.seed;
    l.append(d);
  }
  py::dict d;
  d["config_hash"] = c.config_hash;
  d["strategy"] = c.strategy;
  d["cases"] = l;
  d["sizes_mm"] = c.sizes_mm;
  d["numbers"] = c.numbers;
  d["speeds_rad_s"] = c.speeds_rad_s;
  return d;
}

py::dict run(const std::string& config, const std::string& out_arg, const std::string& strategy,
             std::size_t jobs, std::optional<int> threads,
             const std::optional<py::function>& on_case, bool frame) {
  if (jobs < 1 || jobs > 1024) {
    throw InputError("jobs " + std::to_string(jobs) + ": allowed range [1, 1024]");
  }
  if (threads) {
    if (*threads < 1 || *threads > 1024) {
      throw InputError("threads " + std::to_string(*threads) + ": allowed range [1, 1024]");
    }
    omp_set_num_threads(*threads);
  }
  const sw::SweepConfig c = sw::read_sweep_config(config, strategy);  // all checked first
  const auto cases = sw::plan_cases(c);
  const fs::path out(out_arg);
  std::optional<io::OutputFolder> folder;
  ss::open_folder(folder, out, c, std::nullopt);
  io::write_file_atomically(out / ss::kPlanName,
                            ss::plan_json(c, cases, std::nullopt).dump(2) + "\n");
  sw::Journal journal = sw::Journal::open(out / ss::kJournalName, c.config_hash);

  std::optional<py::error_already_set> pending;
  sw::RunnerEvents ev;
  // As sag_sweep's signal flag: Ctrl-C (Python's handler noted it) stops the sweep between
  // samples; the finished cases stay in the journal and the same call continues.
  ev.stop_requested = [&pending] {
    py::gil_scoped_acquire gil;
    if (pending) return true;
    if (PyErr_CheckSignals() != 0) {
      pending.emplace();
      return true;
    }
    return false;
  };
  if (on_case) {
    ev.recorded = [&](const sw::CaseResult& r, std::size_t done, std::size_t total) {
      py::gil_scoped_acquire gil;
      if (pending) return;
      try {
        (*on_case)(r.c.key(), std::string(sw::to_string(r.status)), done, total);
      } catch (py::error_already_set& e) {
        pending.emplace(std::move(e));
      }
    };
  }
  sw::RunnerSummary s;
  {
    py::gil_scoped_release release;
    s = sw::run_cases(c, cases, journal, ev, jobs);
  }
  ss::write_outputs(out, journal.cases(), c.config_hash, cases.size(), c.strategy, false);
  if (pending) {
    py::error_already_set e = std::move(*pending);
    pending.reset();
    throw e;
  }
  py::dict d;
  d["already_done"] = s.already_done;
  d["run"] = s.run;
  d["failed"] = s.failed;
  d["interrupted"] = s.interrupted;
  d["status"] = to_python(ss::status_json(out.string()));
  d["tables"] = tables(out.string(), frame);
  return d;
}

}  // namespace

void init_sweep(py::module_& m) {
  m.def("sweep_plan", &plan, py::arg("config"), py::arg("strategy") = "",
        R"doc(The cases of a sweep config (sag_sweep plan): config_hash, strategy, cases
(index, key, size_mm, number, seed), sizes_mm (mm), numbers and speeds_rad_s (rad/s).
strategy: "grid", "ladder" or "search" overrides the config's ("": the config's).)doc");
  m.def("sweep_run", &run, py::arg("config"), py::arg("out"), py::arg("strategy") = "",
        py::arg("jobs") = 1, py::arg("threads") = py::none(), py::arg("on_case") = py::none(),
        py::arg("pandas") = false,
        R"doc(Runs a sweep in this process (sag_sweep run --jobs): `jobs` cases at a time on
threads, each with `threads` OpenMP threads, into the output folder `out` the app writes
(plan.json, journal.jsonl, optimal_speeds.csv, nz_curves.csv, sweep.json; no plots).
A folder holding this sweep's plan is continued: its finished cases are not run again.
on_case(key, status, done, total) is called as each case is recorded. The GIL is
released while the cases run; Ctrl-C stops between samples with the finished cases kept,
then raises KeyboardInterrupt. Returns the runner's counts, status (sweep_status) and
tables (sweep_tables).)doc");
  m.def(
      "sweep_status", [](const std::string& dir) { return to_python(ss::status_json(dir)); },
      py::arg("dir"),
      "A sweep folder's progress (sag_sweep status --json): totals, failed, edge, left.");
  m.def("sweep_tables", &tables, py::arg("dir"), py::arg("pandas") = false,
        R"doc(A sweep folder's tables: optimal_speeds (one row per case: size_mm, number,
optimal_speed_rad_s and its error, nz_max, power_kw, ...) and nz_curves (NZ against speed
per case) as dicts of numpy columns (text columns as lists of str); pandas DataFrames when
pandas=True and pandas is installed.)doc");
}

}  // namespace sagmill::python
