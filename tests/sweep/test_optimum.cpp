// The optimum finder against curves whose maximum is known: exact recovery without noise,
// honest uncertainties with noise (coverage of the truth over many seeded trials), `edge`
// for curves without an interior maximum, and independence of the input order.
#include "sagmill/sweep/optimum.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "sagmill/io/error.hpp"

namespace sagmill::sweep {
namespace {

/// The paper's grid: 1.28..1.64 rad/s in 0.005 steps (73 speeds).
std::vector<double> paper_grid() {
  std::vector<double> w;
  for (int i = 0; i <= 72; ++i)
    w.push_back(1.28 + 0.005 * i);
  return w;
}

/// A sparse, uneven grid as a cheaper strategy would give.
std::vector<double> sparse_grid() {
  return {1.28, 1.33, 1.37, 1.42, 1.44, 1.47, 1.53, 1.58, 1.64};
}

/// Gaussian deviates by Box–Muller over std::mt19937_64 (whose output the standard fixes),
/// so the trials are the same with every standard library.
class Gauss {
 public:
  explicit Gauss(std::uint64_t seed) : rng_(seed) {}
  double operator()() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double u1 = uniform_open();
    const double u2 = uniform_open();
    const double r = std::sqrt(-2.0 * std::log(u1));
    const double t = 2.0 * M_PI * u2;
    spare_ = r * std::sin(t);
    has_spare_ = true;
    return r * std::cos(t);
  }

 private:
  double uniform_open() {  // in (0, 1)
    return (static_cast<double>(rng_() >> 11) + 0.5) * 0x1.0p-53;
  }
  std::mt19937_64 rng_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

using Curve = std::function<double(double)>;

std::vector<NzPoint> sample(const std::vector<double>& grid, const Curve& f, double err) {
  std::vector<NzPoint> p;
  for (const double w : grid)
    p.push_back({w, f(w), err});
  return p;
}

std::vector<NzPoint> sample_noisy(const std::vector<double>& grid, const Curve& f, double sigma,
                                  double stated_err, Gauss& g) {
  std::vector<NzPoint> p;
  for (const double w : grid)
    p.push_back({w, f(w) + sigma * g(), stated_err});
  return p;
}

Curve parabola(double a, double b, double w0) {
  return [=](double w) { return a - b * (w - w0) * (w - w0); };
}

/// A smooth, skewed peak with its maximum exactly at w0 (a Gumbel density shape):
/// A·exp(1 − u − e^(−u)), u = (ω − w0)/width; the derivative −1 + e^(−u) vanishes at u = 0.
Curve gumbel_peak(double a, double w0, double width) {
  return [=](double w) {
    const double u = (w - w0) / width;
    return a * std::exp(1.0 - u - std::exp(-u));
  };
}

struct Coverage {
  int trials = 0;
  int ok = 0;
  int within1 = 0;
  int within2 = 0;
  double mean_err = 0.0;
  double rms_dev = 0.0;
  double mean_dev = 0.0;
  double frac1() const { return static_cast<double>(within1) / ok; }
  double frac2() const { return static_cast<double>(within2) / ok; }
};

Coverage coverage(const std::vector<double>& grid, const Curve& f, double w0, double sigma,
                  double stated_err, int trials, std::uint64_t seed,
                  const OptimumSettings& s = {}) {
  Gauss g(seed);
  Coverage c;
  c.trials = trials;
  for (int t = 0; t < trials; ++t) {
    const Optimum o = find_optimum(sample_noisy(grid, f, sigma, stated_err, g), s);
    if (o.status != OptimumStatus::ok) continue;
    ++c.ok;
    const double dev = o.omega_rad_s - w0;
    if (std::fabs(dev) <= o.omega_err_rad_s) ++c.within1;
    if (std::fabs(dev) <= 2.0 * o.omega_err_rad_s) ++c.within2;
    c.mean_err += o.omega_err_rad_s;
    c.rms_dev += dev * dev;
    c.mean_dev += dev;
  }
  if (c.ok > 0) {
    c.mean_err /= c.ok;
    c.rms_dev = std::sqrt(c.rms_dev / c.ok);
    c.mean_dev /= c.ok;
  }
  return c;
}

void print(const char* what, const Coverage& c) {
  std::printf(
      "[ coverage ] %-34s ok %d/%d  |dev|<=1err %.3f  <=2err %.3f  mean err %.3g  rms dev %.3g  "
      "bias %.3g\n",
      what, c.ok, c.trials, c.frac1(), c.frac2(), c.mean_err, c.rms_dev, c.mean_dev);
}

bool same_bits(double x, double y) {
  return std::memcmp(&x, &y, sizeof x) == 0;
}

void expect_identical(const Optimum& x, const Optimum& y) {
  EXPECT_EQ(x.status, y.status);
  EXPECT_TRUE(same_bits(x.omega_rad_s, y.omega_rad_s));
  EXPECT_TRUE(same_bits(x.omega_err_rad_s, y.omega_err_rad_s));
  EXPECT_TRUE(same_bits(x.nz_max, y.nz_max));
  EXPECT_TRUE(same_bits(x.nz_max_err, y.nz_max_err));
  EXPECT_TRUE(same_bits(x.reduced_chi2, y.reduced_chi2));
  EXPECT_EQ(x.argmax_index, y.argmax_index);
  EXPECT_EQ(x.smoothed_argmax_index, y.smoothed_argmax_index);
  EXPECT_EQ(x.points_used, y.points_used);
  EXPECT_EQ(x.note, y.note);
}

// ---------------------------------------------------------------- noise-free recovery

TEST(Optimum, NoiseFreeParabolaOnThePaperGrid) {
  for (const double w0 : {1.4537, 1.3011, 1.6143, 1.46}) {
    // Errors small against the 0.09 drop over ±3 speeds: the 7-point window suffices.
    const Optimum o = find_optimum(sample(paper_grid(), parabola(50.0, 400.0, w0), 0.01));
    ASSERT_EQ(o.status, OptimumStatus::ok) << w0 << ": " << o.note;
    EXPECT_NEAR(o.omega_rad_s, w0, 1e-9);
    EXPECT_NEAR(o.nz_max, 50.0, 1e-9);
    EXPECT_GT(o.omega_err_rad_s, 0.0);
    EXPECT_LT(o.omega_err_rad_s, 0.005);
    EXPECT_EQ(o.points_used, 7u);
    EXPECT_EQ(o.argmax_index, o.smoothed_argmax_index);
    EXPECT_LE(std::fabs(o.omega_rad_s - paper_grid()[o.argmax_index]), 0.0025 + 1e-12);
    // Larger errors: the window widens until the curvature is significant; still exact.
    const Optimum w = find_optimum(sample(paper_grid(), parabola(50.0, 400.0, w0), 0.2));
    ASSERT_EQ(w.status, OptimumStatus::ok) << w0 << ": " << w.note;
    EXPECT_NEAR(w.omega_rad_s, w0, 1e-9);
    EXPECT_GT(w.points_used, 7u);
    EXPECT_GT(w.omega_err_rad_s, o.omega_err_rad_s);
  }
}

TEST(Optimum, NoiseFreeParabolaOnSparseUnevenGrids) {
  const std::vector<std::vector<double>> grids = {
      sparse_grid(), {1.30, 1.38, 1.45, 1.50, 1.62}, {1.28, 1.40, 1.41, 1.55, 1.56, 1.64}};
  for (const auto& grid : grids) {
    for (const double w0 : {1.4321, 1.4779}) {
      // Uneven errors too: weights change nothing when the data are exact.
      auto p = sample(grid, parabola(45.0, 300.0, w0), 0.3);
      for (std::size_t i = 0; i < p.size(); ++i)
        p[i].nz_err = 0.1 + 0.05 * static_cast<double>(i);
      const Optimum o = find_optimum(p);
      ASSERT_EQ(o.status, OptimumStatus::ok) << grid.size() << " speeds: " << o.note;
      EXPECT_NEAR(o.omega_rad_s, w0, 1e-9);
      EXPECT_NEAR(o.nz_max, 45.0, 1e-9);
    }
  }
}

TEST(Optimum, ZeroErrorsGiveAnUnweightedFitWithResidualUncertainty) {
  const auto exact = sample(paper_grid(), parabola(50.0, 400.0, 1.4537), 0.0);
  const Optimum o = find_optimum(exact);
  ASSERT_EQ(o.status, OptimumStatus::ok) << o.note;
  EXPECT_NEAR(o.omega_rad_s, 1.4537, 1e-9);
  EXPECT_LT(o.omega_err_rad_s, 1e-9);  // exact data: no residual scatter

  // With scatter and no stated errors the uncertainty comes from the residuals: it covers
  // the truth about as often as with the true errors stated.
  Gauss g(11);
  int ok = 0;
  int within2 = 0;
  for (int t = 0; t < 200; ++t) {
    const Optimum r =
        find_optimum(sample_noisy(sparse_grid(), parabola(50.0, 400.0, 1.4537), 0.3, 0.0, g));
    if (r.status != OptimumStatus::ok) continue;
    ++ok;
    ASSERT_TRUE(std::isfinite(r.omega_err_rad_s));
    if (std::fabs(r.omega_rad_s - 1.4537) <= 2.0 * r.omega_err_rad_s) ++within2;
  }
  EXPECT_EQ(ok, 200);
  EXPECT_GE(within2, 170);
}

TEST(Optimum, AZeroErrorIsFlooredNotTrusted) {
  Gauss g(5);
  auto p = sample_noisy(paper_grid(), parabola(50.0, 400.0, 1.45), 0.05, 0.05, g);
  auto q = p;
  const std::size_t k = 35;  // in the fit window
  p[k].nz_err = 0.0;
  q[k].nz_err = OptimumSettings{}.min_relative_error * 0.05;
  expect_identical(find_optimum(p), find_optimum(q));
  // Not pinned: the vertex is not dragged to the zero-error point's speed.
  p[k].nz += 0.2;
  const Optimum o = find_optimum(p);
  ASSERT_EQ(o.status, OptimumStatus::ok);
  EXPECT_GT(std::fabs(o.omega_rad_s - p[k].omega_rad_s), 1e-4);
}

// ---------------------------------------------------------------- noise and coverage

TEST(Optimum, UncertaintyCoversTheTruthOnTheDenseGrid) {
  // Small noise: the 7-point window resolves the curvature.
  const Coverage c =
      coverage(paper_grid(), parabola(50.0, 400.0, 1.4537), 1.4537, 0.01, 0.01, 400, 1001);
  print("paper grid, sigma 0.01", c);
  EXPECT_EQ(c.ok, 400);
  EXPECT_GE(c.frac2(), 0.90);
  EXPECT_GE(c.frac1(), 0.55);
  EXPECT_LE(c.frac1(), 0.85);
  // Stated error agrees with the actual scatter of the estimate (within 30 %).
  EXPECT_NEAR(c.mean_err / c.rms_dev, 1.0, 0.3);
}

TEST(Optimum, UncertaintyCoversTheTruthWithLargeNoiseAfterWidening) {
  // σ = 0.3 against a 0.09 drop over ±3 points: the window has to widen.
  const Coverage c =
      coverage(paper_grid(), parabola(50.0, 400.0, 1.4537), 1.4537, 0.3, 0.3, 400, 2002);
  print("paper grid, sigma 0.3", c);
  EXPECT_GE(c.ok, 396);
  EXPECT_GE(c.frac2(), 0.90);
  EXPECT_GE(c.frac1(), 0.55);
  EXPECT_LE(c.frac1(), 0.85);
}

TEST(Optimum, UncertaintyCoversTheTruthOnASparseGrid) {
  const Coverage c =
      coverage(sparse_grid(), parabola(50.0, 400.0, 1.4537), 1.4537, 0.3, 0.3, 400, 3003);
  print("sparse grid, sigma 0.3", c);
  EXPECT_GE(c.ok, 396);
  EXPECT_GE(c.frac2(), 0.90);
  EXPECT_GE(c.frac1(), 0.55);
  EXPECT_LE(c.frac1(), 0.85);
}

TEST(Optimum, UnderstatedErrorsAreScaledUpByTheResiduals) {
  // Errors stated three times too small: the reduced χ² (≈ 9) restores the coverage.
  const Coverage c =
      coverage(sparse_grid(), parabola(50.0, 400.0, 1.4537), 1.4537, 0.3, 0.1, 400, 4004);
  print("sparse grid, sigma 0.3 stated 0.1", c);
  EXPECT_GE(c.ok, 396);
  EXPECT_GE(c.frac2(), 0.85);
  EXPECT_GE(c.frac1(), 0.50);
}

TEST(Optimum, ErrorsShrinkWithTheNoise) {
  double previous_err = INFINITY;
  double previous_dev = INFINITY;
  for (const double sigma : {0.4, 0.1, 0.025}) {
    const Coverage c =
        coverage(sparse_grid(), parabola(50.0, 400.0, 1.4537), 1.4537, sigma, sigma, 200, 5005);
    EXPECT_EQ(c.ok, 200);
    // Same window (7 of the 9 speeds), so the error scales with σ: ×4 less noise, ×4 less
    // error.
    if (std::isfinite(previous_err)) {
      EXPECT_NEAR(previous_err / c.mean_err, 4.0, 0.6);
    }
    EXPECT_LT(c.rms_dev, previous_dev);
    previous_err = c.mean_err;
    previous_dev = c.rms_dev;
  }
}

TEST(Optimum, SkewedSmoothPeakIsFoundWithinItsUncertainty) {
  const double w0 = 1.4312;
  // A sharp skewed peak (NZ falls to 2 % of its maximum at the range ends). Noise-free on
  // the dense grid, the local quadratic's bias is a small fraction of the spacing.
  const Curve sharp = gumbel_peak(50.0, w0, 0.08);
  const Optimum exact = find_optimum(sample(paper_grid(), sharp, 0.05));
  ASSERT_EQ(exact.status, OptimumStatus::ok) << exact.note;
  EXPECT_LT(std::fabs(exact.omega_rad_s - w0), 0.1 * 0.005);
  // On the sparse grid the 7-point window spans the whole peak and the bias is several
  // spacings of the dense grid: the significant cubic term must put it into the error.
  const Coverage s = coverage(sparse_grid(), sharp, w0, 0.1, 0.1, 400, 7007);
  print("sharp skewed peak, sparse, sigma 0.1", s);
  EXPECT_GE(s.ok, 396);
  EXPECT_GT(std::fabs(s.mean_dev), 0.005);  // the bias is real ...
  EXPECT_GE(s.frac2(), 0.90);               // ... and covered
  // A broader skewed peak on the dense grid: coverage as for a parabola, and the refined
  // optimum's bias well below the grid spacing.
  const Curve broad = gumbel_peak(50.0, w0, 0.15);
  for (const double sigma : {0.05, 0.3}) {
    const Coverage c = coverage(paper_grid(), broad, w0, sigma, sigma, 400, 6006);
    print(sigma < 0.1 ? "skewed peak, sigma 0.05" : "skewed peak, sigma 0.3", c);
    EXPECT_GE(c.ok, 396);
    EXPECT_GE(c.frac2(), 0.90);
    EXPECT_GE(c.frac1(), 0.55);
    EXPECT_LE(c.frac1(), 0.85);
    EXPECT_LT(std::fabs(c.mean_dev), 0.5 * 0.005);
  }
}

// ---------------------------------------------------------------- edge and failure

TEST(Optimum, MonotoneCurvesAreEdge) {
  const std::vector<Curve> curves = {
      [](double w) { return 30.0 + 20.0 * (w - 1.28); },                // rising
      [](double w) { return 40.0 - 15.0 * (w - 1.28); },                // falling
      [](double w) { return 50.0 - 60.0 * (w - 1.70) * (w - 1.70); },   // rising, flattening
      [](double w) { return 50.0 - 60.0 * (w - 1.20) * (w - 1.20); },   // falling, steepening
      [](double w) { return 30.0 + 400.0 * (w - 1.46) * (w - 1.46); },  // a valley
  };
  for (const auto& grid : {paper_grid(), sparse_grid()}) {
    for (std::size_t k = 0; k < curves.size(); ++k) {
      const Optimum o = find_optimum(sample(grid, curves[k], 0.1));
      EXPECT_EQ(o.status, OptimumStatus::edge) << "curve " << k << ": " << o.note;
      EXPECT_FALSE(o.note.empty());
    }
  }
}

TEST(Optimum, PeakJustOutsideTheRangeIsEdge) {
  for (const double w0 : {1.645, 1.66, 1.275, 1.26}) {
    const Optimum o = find_optimum(sample(paper_grid(), parabola(50.0, 400.0, w0), 0.1));
    EXPECT_EQ(o.status, OptimumStatus::edge) << w0 << ": " << o.note;
    const Optimum s = find_optimum(sample(sparse_grid(), parabola(50.0, 400.0, w0), 0.1));
    EXPECT_EQ(s.status, OptimumStatus::edge) << w0 << ": " << s.note;
    // An edge case reports the largest point, not a vertex.
    EXPECT_EQ(s.omega_rad_s, sparse_grid()[s.argmax_index]);
    EXPECT_EQ(s.omega_err_rad_s, 0.0);
  }
  // A vertex inside the range but too close to its end for its uncertainty is not an
  // optimum either: the same peak is ok with small errors and edge with large ones.
  const auto near_end = sample(paper_grid(), parabola(50.0, 400.0, 1.625), 0.02);
  EXPECT_EQ(find_optimum(near_end).status, OptimumStatus::ok) << find_optimum(near_end).note;
  // Same exact values, errors 100 times larger: the vertex is still 1.625 but no longer
  // resolved inside the range.
  auto uncertain_end = near_end;
  for (auto& q : uncertain_end)
    q.nz_err = 2.0;
  const Optimum e = find_optimum(uncertain_end);
  EXPECT_EQ(e.status, OptimumStatus::edge) << e.note;
  EXPECT_NE(e.note.find("uncertainties of the range end"), std::string::npos) << e.note;
}

TEST(Optimum, NoisyMonotoneCurvesAreAlmostNeverAnOptimum) {
  // A spurious peak fitted just inside the end of a noisy rising curve must be rare: the
  // edge margin asks for a vertex resolved inside the range.
  Gauss g(8008);
  int ok = 0;
  for (int t = 0; t < 500; ++t) {
    const auto rising = sample_noisy(
        paper_grid(), [](double w) { return 40.0 + 30.0 * w; }, 0.3, 0.3, g);
    const auto falling = sample_noisy(
        sparse_grid(), [](double w) { return 90.0 - 30.0 * w; }, 0.3, 0.3, g);
    ok += find_optimum(rising).status == OptimumStatus::ok;
    ok += find_optimum(falling).status == OptimumStatus::ok;
  }
  std::printf("[ monotone ] false ok %d of 1000\n", ok);
  EXPECT_LE(ok, 5);
}

TEST(Optimum, TooFewPointsFail) {
  EXPECT_EQ(find_optimum({}).status, OptimumStatus::failed);
  const Optimum o = find_optimum({{1.40, 20.0, 0.1}, {1.30, 25.0, 0.1}});
  EXPECT_EQ(o.status, OptimumStatus::failed);
  EXPECT_FALSE(o.note.empty());
  EXPECT_EQ(o.argmax_index, 0u);  // sorted: 1.30 first, and it is the larger
  EXPECT_EQ(o.omega_rad_s, 1.30);
  EXPECT_EQ(o.nz_max, 25.0);
  EXPECT_STREQ(to_string(OptimumStatus::failed), "failed");
  EXPECT_STREQ(to_string(OptimumStatus::ok), "ok");
  EXPECT_STREQ(to_string(OptimumStatus::edge), "edge");
}

TEST(Optimum, ThreePointsWithAnInteriorMaximumAreOk) {
  const Optimum o = find_optimum({{1.30, 20.0, 0.1}, {1.40, 24.0, 0.1}, {1.50, 21.0, 0.1}});
  ASSERT_EQ(o.status, OptimumStatus::ok) << o.note;
  // Parabola through the three points: vertex at 1.40 + 0.1·(21 − 20)/(2·(24·2 − 20 − 21)).
  EXPECT_NEAR(o.omega_rad_s, 1.40 + 0.1 * 1.0 / (2.0 * 7.0), 1e-12);
  EXPECT_GT(o.omega_err_rad_s, 0.0);
}

TEST(Optimum, BadInputIsAnError) {
  auto p = sample(sparse_grid(), parabola(50.0, 400.0, 1.45), 0.1);
  auto dup = p;
  dup.push_back(dup[3]);
  dup.back().nz += 1.0;
  EXPECT_THROW(find_optimum(dup), InputError);
  for (const double bad : {NAN, INFINITY}) {
    auto q = p;
    q[2].omega_rad_s = bad;
    EXPECT_THROW(find_optimum(q), InputError);
    q = p;
    q[2].nz = bad;
    EXPECT_THROW(find_optimum(q), InputError);
    q = p;
    q[2].nz_err = bad;
    EXPECT_THROW(find_optimum(q), InputError);
  }
  auto q = p;
  q[4].nz_err = -0.1;
  EXPECT_THROW(find_optimum(q), InputError);
}

// ---------------------------------------------------------------- determinism

TEST(Optimum, ShuffledInputGivesIdenticalBits) {
  Gauss g(9009);
  std::mt19937_64 rng(77);
  for (const auto& grid : {paper_grid(), sparse_grid()}) {
    for (int t = 0; t < 20; ++t) {
      const auto p = sample_noisy(grid, gumbel_peak(50.0, 1.45, 0.08), 0.2, 0.2, g);
      const Optimum ref = find_optimum(p);
      for (int k = 0; k < 5; ++k) {
        auto q = p;
        // A hand-rolled Fisher–Yates: std::shuffle's algorithm is not fixed by the standard.
        for (std::size_t i = q.size() - 1; i > 0; --i)
          std::swap(q[i], q[rng() % (i + 1)]);
        expect_identical(ref, find_optimum(q));
      }
      auto r = p;
      std::reverse(r.begin(), r.end());
      expect_identical(ref, find_optimum(r));
    }
  }
}

}  // namespace
}  // namespace sagmill::sweep
