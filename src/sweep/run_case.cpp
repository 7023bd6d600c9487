#include "sagmill/sweep/run_case.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>

#include "sagmill/io/error.hpp"

namespace sagmill::sweep {

namespace {

Estimate estimate(const dem::MeanWithError& m) {
  return {m.mean, m.standard_error};
}

SpeedPoint point_of(const dem::MillRun& run, double settle_start_s) {
  const dem::MillRunResult r = run.result();
  SpeedPoint p;
  p.omega_rad_s = r.omega_rad_s;
  p.nz = estimate(r.nz_all);
  p.nz_free = estimate(r.nz_free);
  for (const auto& b : r.nz_bins_all)
    p.nz_bins.push_back(estimate(b));
  p.power_w = estimate(r.power_w);
  p.torque_n_m = estimate(r.torque_n_m);
  p.steady = r.steady;
  p.settle_s = r.average_start_s - settle_start_s;
  p.average_s = r.average_end_s - r.average_start_s;
  p.dem_seconds = r.average_end_s - settle_start_s;
  return p;
}

// Runs the protocol of `run` to its end, asking the monitor between samples.
void run_protocol(dem::MillRun& run, double omega, double dem_before, const CaseMonitor& monitor) {
  while (!run.advance_sample()) {
    if (monitor && monitor(omega, dem_before + run.time_s())) {
      throw CaseInterrupted("case interrupted at " + std::to_string(omega) + " rad/s");
    }
  }
}

struct Tally {
  double dem_seconds = 0.0;
  double fill_seconds = 0.0;
  std::uint64_t steps = 0;
  std::size_t particles = 0;
  double full_drum_factor = 1.0;
  void add_run(const dem::MillRun& run) {
    const auto fr = run.mill().fill_report();
    fill_seconds += fr.settle_time_s;
    dem_seconds += fr.settle_time_s + run.time_s();
    steps += run.mill().simulation().step_count();
    particles = fr.inserted;
    full_drum_factor = fr.full_drum_factor;
  }
};

dem::RunProtocol warm_protocol(const dem::RunProtocol& base, double transient_s, double average_s) {
  dem::RunProtocol p = base;
  p.min_settle_s = transient_s;
  p.average_s = average_s;
  p.max_time_s = transient_s + average_s;
  return p;
}

// A ladder over `speeds` (ascending) on one charge; the first speed settles with the base
// protocol (steady-state test, at most max_time_s), the others after a fixed transient.
class Ladder {
 public:
  Ladder(const SweepConfig& config, const Case& c, const CaseMonitor& monitor, double spinup_s)
      : config_(config), case_(c), monitor_(monitor), spinup_s_(spinup_s) {}

  SpeedPoint measure(double omega, double transient_s, double average_s) {
    if (!run_) {
      // The first speed spins the charge up from rest for a fixed time (the steady-state
      // test rarely passes for these surging light charges; a fixed spin-up makes the cost
      // of a case predictable).
      const dem::RunProtocol first = warm_protocol(config_.protocol, spinup_s_, average_s);
      run_ = std::make_unique<dem::MillRun>(case_mill(config_, case_, omega),
                                            case_probes(config_, case_), first);
      run_->fill();
      run_protocol(*run_, omega, run_->mill().fill_report().settle_time_s, monitor_);
      return point_of(*run_, 0.0);
    }
    const double start = run_->time_s();
    run_->restart_at(omega, warm_protocol(config_.protocol, transient_s, average_s));
    run_protocol(*run_, omega, run_->mill().fill_report().settle_time_s, monitor_);
    return point_of(*run_, start);
  }

  void tally(Tally& t) const {
    if (run_) t.add_run(*run_);
  }

 private:
  const SweepConfig& config_;
  const Case& case_;
  const CaseMonitor& monitor_;
  double spinup_s_;
  std::unique_ptr<dem::MillRun> run_;
};

std::vector<NzPoint> nz_points(const std::vector<SpeedPoint>& points) {
  std::vector<NzPoint> out;
  for (const auto& p : points)
    out.push_back({p.omega_rad_s, p.nz.mean, p.nz.err});
  return out;
}

// Linear interpolation of a point's estimate at ω between the measured speeds.
Estimate interpolate(const std::vector<SpeedPoint>& pts, double omega,
                     Estimate SpeedPoint::*field) {
  if (pts.empty()) return {};
  if (omega <= pts.front().omega_rad_s) return pts.front().*field;
  if (omega >= pts.back().omega_rad_s) return pts.back().*field;
  for (std::size_t k = 1; k < pts.size(); ++k) {
    if (omega <= pts[k].omega_rad_s) {
      const auto& a = pts[k - 1];
      const auto& b = pts[k];
      const double w = (omega - a.omega_rad_s) / (b.omega_rad_s - a.omega_rad_s);
      const Estimate ea = a.*field, eb = b.*field;
      return {(1.0 - w) * ea.mean + w * eb.mean,
              std::sqrt((1.0 - w) * (1.0 - w) * ea.err * ea.err + w * w * eb.err * eb.err)};
    }
  }
  return pts.back().*field;
}

void finish(CaseResult& r, const SweepConfig& config) {
  std::sort(r.points.begin(), r.points.end(),
            [](const SpeedPoint& a, const SpeedPoint& b) { return a.omega_rad_s < b.omega_rad_s; });
  r.optimum = find_optimum(nz_points(r.points), config.optimum);
  switch (r.optimum.status) {
    case OptimumStatus::ok:
      r.status = CaseStatus::ok;
      break;
    case OptimumStatus::edge:
      r.status = CaseStatus::edge;
      r.reason = r.optimum.note;
      break;
    case OptimumStatus::failed:
      r.status = CaseStatus::failed;
      r.reason = r.optimum.note;
      break;
  }
  r.power_at_optimum_w = interpolate(r.points, r.optimum.omega_rad_s, &SpeedPoint::power_w);
  r.torque_at_optimum_n_m = interpolate(r.points, r.optimum.omega_rad_s, &SpeedPoint::torque_n_m);
}

void run_grid(const SweepConfig& config, const Case& c, const CaseMonitor& monitor, CaseResult& r,
              Tally& tally) {
  for (double omega : config.speeds_rad_s) {
    dem::MillRun run(case_mill(config, c, omega), case_probes(config, c), config.protocol);
    run.fill();
    run_protocol(run, omega, tally.dem_seconds + run.mill().fill_report().settle_time_s, monitor);
    r.points.push_back(point_of(run, 0.0));
    tally.add_run(run);
  }
}

void run_ladder(const SweepConfig& config, const Case& c, const CaseMonitor& monitor, CaseResult& r,
                Tally& tally) {
  Ladder ladder(config, c, monitor, config.ladder.spinup_s);
  for (double omega : config.speeds_rad_s)
    r.points.push_back(ladder.measure(omega, config.ladder.transient_s, config.ladder.average_s));
  ladder.tally(tally);
}

void run_search(const SweepConfig& config, const Case& c, const CaseMonitor& monitor, CaseResult& r,
                Tally& tally) {
  const SearchSettings& s = config.search;
  const auto& speeds = config.speeds_rad_s;
  Ladder ladder(config, c, monitor, s.spinup_s);
  std::map<double, SpeedPoint> measured;
  auto add = [&](const SpeedPoint& p, double omega) {
    auto it = measured.find(omega);
    if (it == measured.end()) {
      SpeedPoint q = p;
      q.omega_rad_s = omega;  // the grid's speed exactly (the drum's is the same number)
      measured.emplace(omega, q);
    } else {
      it->second = pool(it->second, p);
    }
  };
  for (double omega : coarse_speeds(speeds, s.coarse_step_rad_s))
    add(ladder.measure(omega, s.transient_s, s.coarse_average_s), omega);
  auto as_vector = [&] {
    std::vector<SpeedPoint> v;
    for (const auto& [w, p] : measured)
      v.push_back(p);
    return v;
  };
  for (std::size_t round = 0; round < s.max_rounds; ++round) {
    const Optimum o = find_optimum(nz_points(as_vector()), config.optimum);
    if (o.status == OptimumStatus::ok && round > 0 && o.omega_err_rad_s <= s.target_err_rad_s) {
      break;
    }
    if (o.status == OptimumStatus::failed) break;
    // Refine around the best estimate (the vertex, or for an edge the largest point: a
    // coarse edge may still hide an interior maximum between the last two speeds).
    // Speeds of the sweep's list around the centre, every refine_step (in list steps).
    const double centre = o.omega_rad_s;
    const auto nearest = std::min_element(speeds.begin(), speeds.end(), [&](double x, double y) {
      return std::abs(x - centre) < std::abs(y - centre);
    });
    const long i0 = static_cast<long>(nearest - speeds.begin());
    const double spacing =
        (speeds.back() - speeds.front()) / static_cast<double>(speeds.size() - 1);
    const long step = std::max(1L, std::lround(s.refine_step_rad_s / spacing));
    const long half = std::max(step, std::lround(s.refine_half_width_rad_s / spacing));
    std::vector<double> refine;
    for (long i = i0 - (half / step) * step; i <= i0 + half; i += step) {
      if (i >= 0 && i < static_cast<long>(speeds.size()))
        refine.push_back(speeds[static_cast<std::size_t>(i)]);
    }
    if (refine.empty()) break;
    for (double w : refine)
      add(ladder.measure(w, s.transient_s, s.refine_average_s), w);
  }
  r.points = as_vector();
  ladder.tally(tally);
}

}  // namespace

std::vector<double> coarse_speeds(const std::vector<double>& speeds, double step) {
  std::vector<double> out;
  if (speeds.empty()) return out;
  const double first = speeds.front(), last = speeds.back();
  const long n = std::max(1L, std::lround((last - first) / step));
  for (long k = 0; k <= n; ++k) {
    const double target = first + (last - first) * static_cast<double>(k) / static_cast<double>(n);
    const auto it = std::min_element(speeds.begin(), speeds.end(), [&](double a, double b) {
      return std::abs(a - target) < std::abs(b - target);
    });
    if (out.empty() || *it != out.back()) out.push_back(*it);
  }
  return out;
}

SpeedPoint pool(const SpeedPoint& a, const SpeedPoint& b) {
  const double ta = a.average_s, tb = b.average_s, t = ta + tb;
  auto mix = [&](const Estimate& x, const Estimate& y) {
    return Estimate{(ta * x.mean + tb * y.mean) / t,
                    std::sqrt(ta * ta * x.err * x.err + tb * tb * y.err * y.err) / t};
  };
  SpeedPoint p = a;
  p.nz = mix(a.nz, b.nz);
  p.nz_free = mix(a.nz_free, b.nz_free);
  for (std::size_t k = 0; k < p.nz_bins.size() && k < b.nz_bins.size(); ++k)
    p.nz_bins[k] = mix(a.nz_bins[k], b.nz_bins[k]);
  p.power_w = mix(a.power_w, b.power_w);
  p.torque_n_m = mix(a.torque_n_m, b.torque_n_m);
  p.steady = a.steady && b.steady;
  p.settle_s = a.settle_s + b.settle_s;
  p.average_s = t;
  p.dem_seconds = a.dem_seconds + b.dem_seconds;
  return p;
}

CaseResult run_case(const SweepConfig& config, const Case& c, const CaseMonitor& monitor) {
  const auto t0 = std::chrono::steady_clock::now();
  CaseResult r;
  r.c = c;
  r.strategy = config.strategy;
  r.threads = omp_get_max_threads();
  Tally tally;
  try {
    if (config.strategy == "grid") {
      run_grid(config, c, monitor, r, tally);
    } else if (config.strategy == "ladder") {
      run_ladder(config, c, monitor, r, tally);
    } else {
      run_search(config, c, monitor, r, tally);
    }
    finish(r, config);
  } catch (const CaseInterrupted&) {
    throw;
  } catch (const std::exception& e) {
    // Unstable runs and charges that do not fit are the case's result, not the sweep's end.
    r.status = CaseStatus::failed;
    r.reason = e.what();
    r.points.clear();
    r.optimum = Optimum{};
  }
  r.dem_seconds = tally.dem_seconds;
  r.fill_seconds = tally.fill_seconds;
  r.steps = tally.steps;
  r.particles = tally.particles;
  r.full_drum_factor = tally.full_drum_factor;
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace sagmill::sweep
