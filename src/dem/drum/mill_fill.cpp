// Filling the mill: the charge's sizes and materials in a seeded order, inserted as a
// jittered lattice (packing) or rate-limited from a slab near the roof (factory), then
// settled at rest; refuse() says why a charge cannot fit.
#include <algorithm>
#include <cmath>
#include <sstream>

#include "sagmill/dem/drum/mill.hpp"
#include "sagmill/io/error.hpp"

namespace sagmill::dem {
namespace {

// Portable, seeded random numbers (std:: distributions differ between libraries).
class SplitMix {
 public:
  explicit SplitMix(std::uint64_t seed) : s_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (s_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // [0, 1)
  double uniform(double a, double b) { return a + (b - a) * uniform(); }
  std::size_t below(std::size_t n) { return static_cast<std::size_t>(uniform() * n); }

 private:
  std::uint64_t s_;
};

// The charge in a seeded random order: diameters d (ore first, then balls; shuffled in
// place) and the material of each.
std::vector<int> shuffled_kinds(std::vector<double>& d, std::size_t ore_count, int ore, int ball,
                                SplitMix& rng) {
  std::vector<int> kind(ore_count, ore);
  kind.resize(d.size(), ball);
  for (std::size_t k = d.size(); k > 1; --k) {
    const std::size_t j = rng.below(k);
    std::swap(d[k - 1], d[j]);
    std::swap(kind[k - 1], kind[j]);
  }
  return kind;
}

std::string pct(double f) {
  std::ostringstream s;
  s.precision(3);
  s << 100.0 * f << " %";
  return s.str();
}

}  // namespace

// The ore diameters of a size distribution, drawn by inverting the number distribution:
// a truncated Gates–Gaudin–Schuhmann mass distribution F(d) ∝ d^m on [a, b] has number
// density ∝ d^(m−1) / d³, so with k = m − 3 the number fraction finer than d is
// (d^k − a^k) / (b^k − a^k) (log-uniform for k = 0). Its own random stream, seeded by the
// charge's seed, so that the fill's stream (and a monodisperse charge's bits) are unchanged.
std::vector<double> ore_diameters(const ChargeSpec& q) {
  if (!q.ore_polydisperse()) return std::vector<double>(q.ore_count, q.ore_diameter_m);
  SplitMix rng(q.seed ^ 0x6f72655f73697a65ull);  // "ore_size"
  const double a = q.ore_diameter_m, b = q.ore_diameter_max_m, k = q.ore_size_exponent - 3.0;
  std::vector<double> d(q.ore_count);
  for (double& di : d) {
    const double u = rng.uniform();
    di = std::abs(k) < 1e-12
             ? a * std::pow(b / a, u)
             : std::pow(std::pow(a, k) + u * (std::pow(b, k) - std::pow(a, k)), 1.0 / k);
    di = std::clamp(di, a, b);  // (rounding at the ends)
  }
  return d;
}

std::vector<double> Mill::charge_diameters() const {
  std::vector<double> d = ore_diameters(charge_);
  d.insert(d.end(), charge_.ball_count, charge_.ball_diameter_m);
  return d;
}

void Mill::refuse(const std::string& why) const {
  std::ostringstream s;
  s << "mill: the charge of " << charge_.ore_count << " ore × " << 1e3 * charge_.ore_diameter_m;
  if (charge_.ore_polydisperse()) s << "–" << 1e3 * charge_.ore_diameter_max_m;
  s << " mm and " << charge_.ball_count << " balls × " << 1e3 * charge_.ball_diameter_m << " mm"
    << (spec_.slice ? " (the slice's share)" : "") << " cannot fit: " << why << " (solid fill "
    << pct(report_.solid_fraction) << ", bulk fill " << pct(report_.bulk_fraction) << " of "
    << volume_ << " m³)";
  throw InputError(s.str());
}

void Mill::fill() {
  if (filled_) throw InputError("mill: fill() was already called");
  const double t_start = sim_->time();
  const std::uint64_t s0 = sim_->step_count();
  if (charge_.fill_method == "packing") {
    fill_packing();
  } else {
    fill_factory();
  }
  settle(t_start);
  report_.steps = sim_->step_count() - s0;
  report_.inserted = sim_->particles().size();
  filled_ = true;
  start_rotation();
}

void Mill::fill_packing() {
  const ChargeSpec& q = charge_;
  std::vector<double> d = charge_diameters();
  const double dmax = *std::max_element(d.begin(), d.end());
  const double gap = q.packing_gap_fraction * dmax;
  const double a = dmax + gap;  // lattice spacing
  const double jitter = 0.5 * q.packing_jitter_fraction * gap;
  // Sites inside the lifter-top circle, clear of the end walls by a margin.
  const double margin = 0.5 * gap;
  const double rho_max = inner_radius_ - 0.5 * dmax - margin - jitter;
  const double z_lo = 0.5 * dmax + margin + jitter, z_hi = length_ - 0.5 * dmax - margin - jitter;
  if (!(rho_max > 0.0) || !(z_hi >= z_lo || (periodic() && length_ >= a))) {
    refuse("the drum is smaller than one sphere");
  }
  struct Site {
    double x, y, z;
  };
  std::vector<Site> sites;
  const int nr = static_cast<int>(std::floor(rho_max / a));
  // A periodic slice: nz layers of spacing ℓ/nz >= a centred in [0, ℓ), so that the sites
  // are a clear gap apart across the boundary as well and (with the jitter < a/2) in [0, ℓ).
  const int nz = periodic() ? static_cast<int>(std::floor(length_ / a))
                            : static_cast<int>(std::floor((z_hi - z_lo) / a)) + 1;
  const double dz = periodic() ? length_ / nz : a;
  const double z0 = periodic() ? 0.5 * dz : z_lo;
  for (int iy = -nr; iy <= nr; ++iy) {
    for (int ix = -nr; ix <= nr; ++ix) {
      const double x = ix * a, y = iy * a;
      if (x * x + y * y > rho_max * rho_max) continue;
      for (int iz = 0; iz < nz; ++iz)
        sites.push_back({x, y, z0 + iz * dz});
    }
  }
  if (sites.size() < d.size()) {
    std::ostringstream s;
    s << "the packing lattice holds " << sites.size() << " spheres inside the lifter tops, "
      << d.size() << " requested";
    refuse(s.str());
  }
  // Bottom first (the loop order already sorts by y, then x, then z).
  SplitMix rng(q.seed);
  // Which sites get balls: a seeded shuffle of the kinds over the first d.size() sites.
  std::vector<int> kind = shuffled_kinds(d, q.ore_count, ore_, ball_, rng);
  for (std::size_t k = 0; k < d.size(); ++k) {
    const Site& s = sites[k];
    ParticleSpec p;
    p.position = {s.x + rng.uniform(-jitter, jitter), s.y + rng.uniform(-jitter, jitter),
                  s.z + rng.uniform(-jitter, jitter)};
    p.radius = 0.5 * d[k];
    p.material = kind[k];
    sim_->add_particle(p);
  }
}

void Mill::fill_factory() {
  const ChargeSpec& q = charge_;
  std::vector<double> d = charge_diameters();
  const double dmax = *std::max_element(d.begin(), d.end());
  SplitMix rng(q.seed);
  std::vector<int> kind = shuffled_kinds(d, q.ore_count, ore_, ball_, rng);
  const double margin = 0.05 * dmax;
  const double rho_max = inner_radius_ - 0.5 * dmax - margin;
  const double height = q.factory_height_m > 0.0 ? q.factory_height_m : 3.0 * dmax;
  const double y_hi = rho_max, y_lo = rho_max - height;
  // A periodic slice: anywhere in [0, ℓ), clearances by the minimum image in z.
  const bool wrap = periodic();
  const double z_lo = wrap ? 0.0 : 0.5 * dmax + margin;
  const double z_hi = wrap ? length_ : length_ - 0.5 * dmax - margin;
  auto image = [&](Vec3 e) {
    if (wrap) e.z -= length_ * std::round(e.z / length_);
    return e;
  };
  if (!(rho_max > 0.0) || !(z_hi > z_lo) || !(y_lo > -rho_max)) {
    refuse("the factory region near the roof is smaller than one sphere");
  }
  // Insert in batches every `interval` so that a batch falls clear (one diameter) before
  // the next one arrives in the same region; batch size from the rate.
  const double g = norm(sim_->settings().gravity);
  const double fall = std::sqrt(2.0 * (height + dmax) / (g > 0.0 ? g : analytic::kStandardGravity));
  const double interval = fall;
  const std::size_t batch =
      std::max<std::size_t>(1, static_cast<std::size_t>(q.factory_rate_per_s * interval));
  std::size_t next = 0;
  int failed_rounds = 0;
  while (next < d.size()) {
    // Candidates: random points in the slab; accept those clear of every particle.
    const ParticleData& p = sim_->particles();
    std::vector<std::size_t> near;
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.y[i] + p.radius[i] > y_lo - dmax) near.push_back(i);
    std::vector<ParticleSpec> placed;
    const std::size_t want = std::min(batch, d.size() - next);
    const std::size_t tries = 30 * want;
    for (std::size_t t = 0; t < tries && placed.size() < want; ++t) {
      const double r = 0.5 * d[next + placed.size()];
      Vec3 c{rng.uniform(-rho_max, rho_max), rng.uniform(y_lo, y_hi), rng.uniform(z_lo, z_hi)};
      if (c.x * c.x + c.y * c.y > (inner_radius_ - r - margin) * (inner_radius_ - r - margin)) {
        continue;
      }
      bool clear = true;
      for (const std::size_t i : near) {
        const Vec3 e = image(c - p.position(i));
        const double s = r + p.radius[i] + margin;
        if (dot(e, e) < s * s) {
          clear = false;
          break;
        }
      }
      for (const ParticleSpec& o : placed) {
        if (!clear) break;
        const Vec3 e = image(c - o.position);
        const double s = r + o.radius + margin;
        if (dot(e, e) < s * s) clear = false;
      }
      if (!clear) continue;
      ParticleSpec n;
      n.position = c;
      n.velocity = {0.0, -q.factory_speed_m_s, 0.0};
      n.radius = r;
      placed.push_back(n);
    }
    for (std::size_t k = 0; k < placed.size(); ++k) {
      placed[k].material = kind[next + k];
      sim_->add_particle(placed[k]);
    }
    next += placed.size();
    failed_rounds = placed.empty() ? failed_rounds + 1 : 0;
    if (failed_rounds > 50 || sim_->time() > 10.0 * charge_.settle_max_time_s + 60.0) {
      std::ostringstream s;
      s << "the factory placed " << next << " of " << d.size()
        << " spheres; the region near the roof stays full";
      refuse(s.str());
    }
    if (next < d.size() && next > 0) {
      sim_->initialize();
      const auto steps = static_cast<std::uint64_t>(std::ceil(interval / sim_->time_step()));
      sim_->step(steps);
    }
  }
}

void Mill::settle(double t_start) {
  const ChargeSpec& q = charge_;
  sim_->initialize();
  const double dt = sim_->time_step();
  const auto chunk = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(0.05 / dt));
  const double t_min = sim_->time() + q.settle_min_time_s;
  const double t_max = sim_->time() + q.settle_max_time_s;
  report_.settled = false;
  while (true) {
    const double ke = sim_->kinetic_energy();
    if (sim_->time() >= t_min && ke < q.settle_ke_per_kg * report_.charge_mass_kg) {
      report_.settled = true;
      break;
    }
    if (sim_->time() >= t_max) break;
    sim_->step(chunk);
  }
  report_.kinetic_energy_j = sim_->kinetic_energy();
  report_.settle_time_s = sim_->time() - t_start;
}

}  // namespace sagmill::dem
