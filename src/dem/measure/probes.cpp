#include "sagmill/dem/measure/probes.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <tuple>

#include "dem/engine/state_bytes.hpp"
#include "sagmill/io/checkpoint_file.hpp"
#include "sagmill/io/config.hpp"
#include "sagmill/io/error.hpp"

namespace sagmill::dem {

namespace {

constexpr double kDeg = 180.0 / M_PI;

// φ from the bottom of the shell, positive toward the rotation (ω > 0: counter-clockwise).
double angle_from_bottom_deg(double x, double y) {
  return std::atan2(x, -y) * kDeg;
}

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

}  // namespace

// --- dropping zone --------------------------------------------------------------------------

DroppingZone DroppingZone::from_config(const io::ConfigSection& s) {
  DroppingZone z;
  const io::Range frac = io::Range::closed(-1.0, 1.0);
  z.x_min = s.get_double("x_min_r", z.x_min, frac);
  z.x_max = s.get_double("x_max_r", z.x_max, frac);
  z.y_min = s.get_double("y_min_r", z.y_min, frac);
  z.y_max = s.get_double("y_max_r", z.y_max, frac);
  z.r_max = s.get_double("r_max_r", z.r_max, {0.0, 1.0, true, false});
  z.bins = static_cast<int>(s.get_int("bins", z.bins, 1, 1000));
  z.validate(s.where("x_min_r"));
  return z;
}

void DroppingZone::validate(const std::string& where) const {
  auto fail = [&](const std::string& what) { throw InputError(where + ": " + what); };
  if (!(x_min < x_max)) fail("x_min_r " + num(x_min) + " must be below x_max_r " + num(x_max));
  if (!(y_min < y_max)) fail("y_min_r " + num(y_min) + " must be below y_max_r " + num(y_max));
  if (!(r_max > 0.0 && r_max <= 1.0)) fail("r_max_r " + num(r_max) + " must lie in (0, 1]");
  if (bins < 1 || bins > 1000) fail("bins " + std::to_string(bins) + " must lie in [1, 1000]");
}

int DroppingZone::bin_of(double x, double y, double radius_m) const {
  const double u = x / radius_m, v = y / radius_m;
  if (u < x_min || u >= x_max || v < y_min || v >= y_max) return -1;
  if (u * u + v * v > r_max * r_max) return -1;
  const int b = static_cast<int>((u - x_min) / (x_max - x_min) * bins);
  return std::min(std::max(b, 0), bins - 1);
}

// --- settings -------------------------------------------------------------------------------

ProbeSettings ProbeSettings::from_config(const io::ConfigSection& s) {
  ProbeSettings p;
  p.shell_band = s.get_double("shell_band_r", p.shell_band, {0.0, 1.0, true, false});
  p.profile_bin_deg = s.get_double("profile_bin_deg", p.profile_bin_deg, {0.0, 90.0, true, false});
  p.profile_threshold =
      s.get_double("profile_threshold", p.profile_threshold, {0.0, 1.0, true, false});
  p.profile_smooth_deg =
      s.get_double("profile_smooth_deg", -1.0, {-1.0, 180.0});  // -1: the lifter spacing
  p.impact_energy_min_j =
      s.get_double("impact_energy_min_j", p.impact_energy_min_j, io::Range::positive());
  p.impact_energy_max_j =
      s.get_double("impact_energy_max_j", p.impact_energy_max_j, io::Range::positive());
  p.impact_bins = static_cast<int>(s.get_int("impact_bins", p.impact_bins, 1, 10000));
  p.zone = DroppingZone::from_config(s.section("dropping_zone"));
  if (!(p.impact_energy_min_j < p.impact_energy_max_j)) {
    throw InputError(s.where("impact_energy_min_j") + ": " + num(p.impact_energy_min_j) +
                     " must be below impact_energy_max_j " + num(p.impact_energy_max_j));
  }
  return p;
}

void ProbeSettings::validate() const {
  zone.validate();
  if (!(drum_radius_m > 0.0) || !(drum_length_m > 0.0)) {
    throw InputError("probes: the drum radius and length must be positive");
  }
  if (std::fmod(360.0, profile_bin_deg) > 1e-9 &&
      360.0 - std::fmod(360.0, profile_bin_deg) > 1e-9) {
    throw InputError("probes: profile_bin_deg " + num(profile_bin_deg) + " must divide 360");
  }
}

// --- one sample -----------------------------------------------------------------------------

std::vector<std::string> ProbeSample::columns() {
  return {"t_s",
          "omega_rad_s",
          "drum_angle_rad",
          "torque_n_m",
          "power_w",
          "nz_all",
          "nz_free",
          "kinetic_energy_j",
          "contacts",
          "free_flight_fraction",
          "carried_over_fraction",
          "shoulder_deg",
          "toe_deg",
          "com_angle_deg",
          "com_radius_m"};
}

std::vector<double> ProbeSample::values() const {
  return {time_s,
          drum.omega_rad_s,
          drum.angle_rad,
          drum.torque_z_n_m,
          drum.power_w,
          nz_all,
          nz_free,
          kinetic_energy_j,
          contacts,
          free_flight_fraction,
          carried_over_fraction,
          shoulder_deg,
          toe_deg,
          com_angle_deg,
          com_radius_m};
}

std::size_t ProbeSettings::profile_bins() const {
  return static_cast<std::size_t>(std::lround(360.0 / profile_bin_deg));
}

int ProbeSettings::smooth_bins() const {
  return std::max(1, static_cast<int>(std::lround(profile_smooth_deg / profile_bin_deg)));
}

std::pair<double, double> shoulder_and_toe(const std::vector<double>& raw, double bin_deg,
                                           double threshold, int smooth_bins) {
  const long n = static_cast<long>(raw.size());
  if (n == 0) return {0.0, 0.0};
  // Circular box filter centred on each bin (width w bins; an even width leans one bin left).
  const long w = std::min<long>(std::max(1, smooth_bins), n);
  std::vector<double> mass(raw.size(), 0.0);
  for (long b = 0; b < n; ++b) {
    double sum = 0.0;
    for (long k = -(w / 2); k < w - w / 2; ++k)
      sum += raw[static_cast<std::size_t>(((b + k) % n + n) % n)];
    mass[static_cast<std::size_t>(b)] = sum / static_cast<double>(w);
  }
  long best = 0;
  for (long b = 1; b < n; ++b)
    if (mass[static_cast<std::size_t>(b)] > mass[static_cast<std::size_t>(best)]) best = b;
  const double top = mass[static_cast<std::size_t>(best)];
  if (!(top > 0.0)) return {0.0, 0.0};
  auto full = [&](long b) {
    return mass[static_cast<std::size_t>(((b % n) + n) % n)] >= threshold * top;
  };
  long hi = best, lo = best;
  while (hi - best < n - 1 && full(hi + 1))
    ++hi;
  while (best - lo < n - 1 - (hi - best) && full(lo - 1))
    --lo;
  // Bin b covers φ in [−180 + b Δ, −180 + (b + 1) Δ).
  double shoulder = -180.0 + static_cast<double>(hi + 1) * bin_deg;
  double toe = -180.0 + static_cast<double>(lo) * bin_deg;
  if (toe < -180.0) toe += 360.0, shoulder += 360.0;  // a run across the top, φ = ±180°
  return {shoulder, toe};
}

ProbeSample sample_probes(const Simulation& sim, const ProbeSettings& s, const DrumState& drum,
                          std::vector<std::uint32_t>& counts) {
  sim.particle_contact_counts(counts);
  return sample_probes(sim.particles(), counts, sim.contact_count(), sim.time(), s, drum);
}

ProbeSample sample_probes(const ParticleData& p, const std::vector<std::uint32_t>& counts,
                          std::size_t contacts, double time_s, const ProbeSettings& s,
                          const DrumState& drum) {
  const std::size_t n = p.size();
  if (counts.size() != n) {
    throw std::invalid_argument("sample_probes: one contact count per particle needed");
  }
  const double R = s.drum_radius_m;
  const double band_r2 = (1.0 - s.shell_band) * (1.0 - s.shell_band) * R * R;
  ProbeSample out;
  out.time_s = time_s;
  out.drum = drum;
  out.nz_bins_all.assign(static_cast<std::size_t>(s.zone.bins), 0.0);
  out.nz_bins_free.assign(static_cast<std::size_t>(s.zone.bins), 0.0);
  const std::size_t nbins = s.profile_bins();
  std::vector<double> band(nbins, 0.0);
  double ke = 0.0, mass = 0.0, mx = 0.0, my = 0.0;
  std::size_t free = 0, carried = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double x = p.x[i], y = p.y[i], m = p.mass[i];
    const bool in_flight = counts[i] == 0;
    free += in_flight ? 1 : 0;
    ke += 0.5 * m * (p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i]) +
          0.5 * p.inertia[i] * (p.wx[i] * p.wx[i] + p.wy[i] * p.wy[i] + p.wz[i] * p.wz[i]);
    mass += m, mx += m * x, my += m * y;
    const int b = s.zone.bin_of(x, y, R);
    if (b >= 0) {
      out.nz_bins_all[static_cast<std::size_t>(b)] += 1.0;
      if (in_flight) out.nz_bins_free[static_cast<std::size_t>(b)] += 1.0;
    }
    if (x * x + y * y >= band_r2) {
      const double phi = angle_from_bottom_deg(x, y);
      auto k = static_cast<std::size_t>((phi + 180.0) / s.profile_bin_deg);
      band[std::min(k, nbins - 1)] += m;
      if (x < 0.0 && y > 0.0 && !in_flight) ++carried;
    }
  }
  for (std::size_t b = 0; b < out.nz_bins_all.size(); ++b) {
    out.nz_all += out.nz_bins_all[b];
    out.nz_free += out.nz_bins_free[b];
  }
  out.kinetic_energy_j = ke;
  out.contacts = static_cast<double>(contacts);
  if (n > 0) {
    out.free_flight_fraction = static_cast<double>(free) / static_cast<double>(n);
    out.carried_over_fraction = static_cast<double>(carried) / static_cast<double>(n);
    const double cx = mx / mass, cy = my / mass;
    out.com_angle_deg = angle_from_bottom_deg(cx, cy);
    out.com_radius_m = std::hypot(cx, cy);
    std::tie(out.shoulder_deg, out.toe_deg) =
        shoulder_and_toe(band, s.profile_bin_deg, s.profile_threshold, s.smooth_bins());
  }
  out.band_mass = std::move(band);
  return out;
}

// --- collision spectra ----------------------------------------------------------------------

ImpactSpectra::Pair& ImpactSpectra::pair(int a, int b, bool wall, const MaterialTable& mats) {
  if (!wall && b < a) std::swap(a, b);
  const auto key = std::make_tuple(a, b, wall ? 1 : 0);
  auto it = pairs_.find(key);
  if (it == pairs_.end()) {
    const LogHistogram h(settings_.impact_energy_min_j, settings_.impact_energy_max_j,
                         static_cast<std::size_t>(settings_.impact_bins));
    const std::string name =
        wall ? mats[a].name + "-wall(" + mats[b].name + ")" : mats[a].name + "-" + mats[b].name;
    it = pairs_.emplace(key, Pair{name, h, h, 0.0, 0.0, 0.0}).first;
  }
  return it->second;
}

void ImpactSpectra::add(const std::vector<ImpactEvent>& events, const MaterialTable& mats) {
  for (const auto& e : events) {
    Pair& p = pair(e.material_a, e.material_b, e.wall >= 0, mats);
    const double rest = mats.interaction(e.material_a, e.material_b).restitution;
    const double lost = (1.0 - rest * rest) * e.normal_energy;
    p.impact.add(e.normal_energy);
    p.dissipated.add(lost);
    p.impacts += 1.0;
    p.impact_energy_j += e.normal_energy;
    p.dissipated_energy_j += lost;
  }
}

namespace {

std::vector<double> histogram_state(const LogHistogram& h) {
  std::vector<double> v;
  v.reserve(h.bins() + 2);
  for (std::size_t b = 0; b < h.bins(); ++b)
    v.push_back(h.count(b));
  v.push_back(h.underflow());
  v.push_back(h.overflow());
  return v;
}

// Re-adds the counts at each bin's geometric centre (which falls in that bin); a count is
// finite and >= 0 (`r`, `name`: the section, for messages).
void restore_histogram(const detail::StateReader& r, const std::string& name, LogHistogram& h) {
  std::vector<double> v;
  r.array(name, v, h.bins() + 2, "the configured impact_bins + 2 (under- and overflow)");
  for (std::size_t b = 0; b < v.size(); ++b) {
    if (!(std::isfinite(v[b]) && v[b] >= 0.0)) {
      r.fail(name, "bin " + std::to_string(b) + " counts " + detail::num(v[b]) +
                       "; a count must be finite and >= 0");
    }
  }
  for (std::size_t b = 0; b < h.bins(); ++b) {
    if (v[b] != 0.0) h.add(std::sqrt(h.lower_edge(b) * h.upper_edge(b)), v[b]);
  }
  if (v[h.bins()] != 0.0) h.add(0.5 * h.lower_edge(0), v[h.bins()]);
  if (v[h.bins() + 1] != 0.0) h.add(2.0 * h.upper_edge(h.bins() - 1), v[h.bins() + 1]);
}

}  // namespace

void ImpactSpectra::save(io::CheckpointFile& f, const std::string& prefix) const {
  std::vector<std::int64_t> keys;
  std::vector<double> sums;
  for (const auto& [k, p] : pairs_) {
    keys.push_back(std::get<0>(k));
    keys.push_back(std::get<1>(k));
    keys.push_back(std::get<2>(k));
    sums.push_back(p.impacts);
    sums.push_back(p.impact_energy_j);
    sums.push_back(p.dissipated_energy_j);
    const std::string tag = prefix + "." + std::to_string(keys.size() / 3 - 1);
    f.put_array(tag + ".impact", histogram_state(p.impact));
    f.put_array(tag + ".dissipated", histogram_state(p.dissipated));
  }
  f.put_array(prefix + ".keys", keys);
  f.put_array(prefix + ".sums", sums);
}

void ImpactSpectra::restore(const io::CheckpointFile& f, const std::string& prefix,
                            const MaterialTable& mats) {
  // Read into spectra of their own, moved in once all passed.
  const detail::StateReader r(f);
  ImpactSpectra in(settings_);
  std::vector<std::int64_t> keys;
  std::vector<double> sums;
  // One key per material pair and wall flag at most.
  const std::size_t max_pairs = 2 * mats.size() * mats.size();
  r.array_at_most(prefix + ".keys", keys, 3 * max_pairs,
                  "3 per pair; the set-up's " + std::to_string(mats.size()) + " materials make " +
                      std::to_string(max_pairs) + " pairs at most");
  if (keys.size() % 3 != 0) {
    r.fail(prefix + ".keys", "holds " + std::to_string(keys.size()) + " values, not 3 per pair");
  }
  r.array(prefix + ".sums", sums, keys.size(), "3 per pair of " + prefix + ".keys");
  for (std::size_t q = 0; q < keys.size() / 3; ++q) {
    const std::int64_t a = keys[3 * q], b = keys[3 * q + 1], wall = keys[3 * q + 2];
    const auto nm = static_cast<std::int64_t>(mats.size());
    // A pair of particles is keyed with a <= b (pair() orders them): another order would
    // be a second key of the same pair.
    if (a < 0 || b < 0 || a >= nm || b >= nm || wall < 0 || wall > 1 || (wall == 0 && b < a)) {
      r.fail(prefix + ".keys", "pair " + std::to_string(q) + " is (" + std::to_string(a) + ", " +
                                   std::to_string(b) + ", wall " + std::to_string(wall) +
                                   "); materials are 0 to " + std::to_string(nm - 1) +
                                   ", a <= b between particles, the wall flag 0 or 1");
    }
    if (in.pairs_.count(std::make_tuple(static_cast<int>(a), static_cast<int>(b),
                                        static_cast<int>(wall))) != 0) {
      r.fail(prefix + ".keys", "pair " + std::to_string(q) + " repeats an earlier pair");
    }
    for (int k = 0; k < 3; ++k) {
      if (!(std::isfinite(sums[3 * q + k]) && sums[3 * q + k] >= 0.0)) {
        r.fail(prefix + ".sums", "pair " + std::to_string(q) + " sums " +
                                     detail::num(sums[3 * q + k]) +
                                     "; impacts and energies are finite and >= 0");
      }
    }
    Pair& p = in.pair(static_cast<int>(a), static_cast<int>(b), wall != 0, mats);
    const std::string tag = prefix + "." + std::to_string(q);
    restore_histogram(r, tag + ".impact", p.impact);
    restore_histogram(r, tag + ".dissipated", p.dissipated);
    p.impacts = sums[3 * q];
    p.impact_energy_j = sums[3 * q + 1];
    p.dissipated_energy_j = sums[3 * q + 2];
  }
  pairs_.swap(in.pairs_);
}

// --- accumulator ----------------------------------------------------------------------------

void ProbeAccumulator::add(const ProbeSample& s) {
  const auto v = s.values();
  if (columns_.empty()) columns_.resize(v.size());
  if (bins_all_.empty()) {
    bins_all_.resize(bins_);
    bins_free_.resize(bins_);
  }
  if (s.nz_bins_all.size() != bins_) throw std::logic_error("ProbeAccumulator: bin count differs");
  time_.push_back(s.time_s);
  if (band_sum_.empty()) band_sum_.assign(s.band_mass.size(), 0.0);
  if (s.band_mass.size() != band_sum_.size()) {
    throw std::logic_error("ProbeAccumulator: profile bin count differs");
  }
  for (std::size_t b = 0; b < band_sum_.size(); ++b)
    band_sum_[b] += s.band_mass[b];
  for (std::size_t c = 0; c < v.size(); ++c)
    columns_[c].push_back(v[c]);
  for (std::size_t b = 0; b < bins_; ++b) {
    bins_all_[b].push_back(s.nz_bins_all[b]);
    bins_free_[b].push_back(s.nz_bins_free[b]);
  }
}

std::size_t ProbeAccumulator::column_index(const std::string& name) const {
  const auto names = ProbeSample::columns();
  const auto it = std::find(names.begin(), names.end(), name);
  if (it == names.end()) throw std::invalid_argument("no probe column " + name);
  return static_cast<std::size_t>(it - names.begin());
}

MeanWithError ProbeAccumulator::stat(const std::string& column, std::size_t batches) const {
  const std::size_t c = column_index(column);
  if (columns_.empty()) return {};
  return batch_means(columns_[c], batches);
}

std::vector<double> ProbeAccumulator::column(const std::string& name) const {
  const std::size_t c = column_index(name);
  return columns_.empty() ? std::vector<double>{} : columns_[c];
}

std::vector<double> ProbeAccumulator::bin_column(std::size_t bin, bool free_flight) const {
  const auto& src = free_flight ? bins_free_ : bins_all_;
  return bin < src.size() ? src[bin] : std::vector<double>{};
}

std::vector<MeanWithError> ProbeAccumulator::bin_stats(bool free_flight,
                                                       std::size_t batches) const {
  std::vector<MeanWithError> out(bins_);
  const auto& src = free_flight ? bins_free_ : bins_all_;
  for (std::size_t b = 0; b < bins_ && b < src.size(); ++b)
    out[b] = batch_means(src[b], batches);
  return out;
}

std::vector<double> ProbeAccumulator::mean_band_mass() const {
  std::vector<double> m = band_sum_;
  for (auto& v : m)
    v /= static_cast<double>(std::max<std::size_t>(1, time_.size()));
  return m;
}

ProbeAccumulator ProbeAccumulator::tail(double t_from) const {
  ProbeAccumulator out(bins_);
  const auto first = static_cast<std::size_t>(std::lower_bound(time_.begin(), time_.end(), t_from) -
                                              time_.begin());
  auto cut = [&](const std::vector<double>& v) {
    return std::vector<double>(v.begin() + static_cast<long>(first), v.end());
  };
  out.time_ = cut(time_);
  for (const auto& c : columns_)
    out.columns_.push_back(cut(c));
  for (const auto& c : bins_all_)
    out.bins_all_.push_back(cut(c));
  for (const auto& c : bins_free_)
    out.bins_free_.push_back(cut(c));
  return out;
}

void ProbeAccumulator::clear() {
  band_sum_.clear();
  time_.clear();
  columns_.clear();
  bins_all_.clear();
  bins_free_.clear();
}

void ProbeAccumulator::save(io::CheckpointFile& f, const std::string& prefix) const {
  f.put_u64(prefix + ".bins", bins_);
  f.put_array(prefix + ".time", time_);
  f.put_array(prefix + ".band_sum", band_sum_);
  const std::size_t ncol = ProbeSample::columns().size();
  for (std::size_t c = 0; c < ncol; ++c)
    f.put_array(prefix + ".col." + std::to_string(c),
                columns_.empty() ? std::vector<double>{} : columns_[c]);
  for (std::size_t b = 0; b < bins_; ++b) {
    f.put_array(prefix + ".all." + std::to_string(b),
                bins_all_.empty() ? std::vector<double>{} : bins_all_[b]);
    f.put_array(prefix + ".free." + std::to_string(b),
                bins_free_.empty() ? std::vector<double>{} : bins_free_[b]);
  }
}

void ProbeAccumulator::restore(const io::CheckpointFile& f, const std::string& prefix,
                               std::size_t profile_bins, double latest_time_s) {
  // Read into an accumulator of its own, moved in once all passed; every series is as long
  // as its section holds, and all are as long as the times.
  const detail::StateReader r(f);
  const std::uint64_t bins = r.u64(prefix + ".bins");
  if (bins != bins_) {
    r.fail(prefix + ".bins", std::to_string(bins) +
                                 " dropping-zone bins; the configured zone has " +
                                 std::to_string(bins_));
  }
  ProbeAccumulator in(bins_);
  r.array(prefix + ".time", in.time_);
  const std::size_t samples = in.time_.size();
  for (std::size_t k = 0; k < samples; ++k) {
    const double t = in.time_[k];
    if (!(t >= 0.0 && t <= latest_time_s && (k == 0 || t >= in.time_[k - 1]))) {
      r.fail(prefix + ".time", "sample " + std::to_string(k) + " is at " + detail::num(t) +
                                   " s; times lie in [0, " + detail::num(latest_time_s) +
                                   "] s (the state's time) and never decrease");
    }
  }
  const std::size_t nband = r.count<double>(prefix + ".band_sum");
  if (nband != 0) {
    r.array(prefix + ".band_sum", in.band_sum_, profile_bins,
            "none, or one per bin of the charge profile (360 / profile_bin_deg)");
  }
  auto finite = [&](const std::string& name, const std::vector<double>& v) {
    for (std::size_t k = 0; k < v.size(); ++k) {
      if (!std::isfinite(v[k])) {
        r.fail(name,
               "sample " + std::to_string(k) + " is " + detail::num(v[k]) + "; samples are finite");
      }
    }
  };
  finite(prefix + ".band_sum", in.band_sum_);
  if (samples > 0) {
    const std::string per_sample = "one per sample of " + prefix + ".time";
    const std::size_t ncol = ProbeSample::columns().size();
    in.columns_.resize(ncol);
    in.bins_all_.resize(bins_);
    in.bins_free_.resize(bins_);
    auto read = [&](const std::string& name, std::vector<double>& v) {
      r.array(name, v, samples, per_sample);
      finite(name, v);
    };
    for (std::size_t c = 0; c < ncol; ++c)
      read(prefix + ".col." + std::to_string(c), in.columns_[c]);
    // Column 0 is the time again (what the steady-state test is fed on a restore).
    if (std::memcmp(in.columns_[0].data(), in.time_.data(), samples * sizeof(double)) != 0) {
      r.fail(prefix + ".col.0", "the times of column t_s differ from " + prefix + ".time");
    }
    for (std::size_t b = 0; b < bins_; ++b) {
      read(prefix + ".all." + std::to_string(b), in.bins_all_[b]);
      read(prefix + ".free." + std::to_string(b), in.bins_free_[b]);
    }
  }
  *this = std::move(in);
}

}  // namespace sagmill::dem
