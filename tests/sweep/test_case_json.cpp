#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>

#include <nlohmann/json.hpp>

#include "sagmill/io/error.hpp"
#include "sagmill/sweep/case_json.hpp"
#include "sample_results.hpp"

namespace {

using namespace sagmill::sweep;
using sagmill::InputError;
using sagmill::sweep::test::sample_result;

std::uint64_t bits(double v) {
  std::uint64_t b = 0;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

#define EXPECT_BITS(a, b) EXPECT_EQ(bits(a), bits(b)) << #a << ": " << (a) << " vs " << (b)

void expect_same_estimate(const Estimate& a, const Estimate& b) {
  EXPECT_BITS(a.mean, b.mean);
  EXPECT_BITS(a.err, b.err);
}

// Field by field, independent of case_to_json and same_result.
void expect_bit_identical(const CaseResult& a, const CaseResult& b) {
  EXPECT_EQ(a.c.index, b.c.index);
  EXPECT_BITS(a.c.size_mm, b.c.size_mm);
  EXPECT_EQ(a.c.number, b.c.number);
  EXPECT_EQ(a.c.seed, b.c.seed);
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.reason, b.reason);
  EXPECT_EQ(a.strategy, b.strategy);
  ASSERT_EQ(a.points.size(), b.points.size());
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    const SpeedPoint& p = a.points[i];
    const SpeedPoint& q = b.points[i];
    EXPECT_BITS(p.omega_rad_s, q.omega_rad_s);
    expect_same_estimate(p.nz, q.nz);
    expect_same_estimate(p.nz_free, q.nz_free);
    ASSERT_EQ(p.nz_bins.size(), q.nz_bins.size());
    for (std::size_t k = 0; k < p.nz_bins.size(); ++k)
      expect_same_estimate(p.nz_bins[k], q.nz_bins[k]);
    expect_same_estimate(p.power_w, q.power_w);
    expect_same_estimate(p.torque_n_m, q.torque_n_m);
    EXPECT_EQ(p.steady, q.steady);
    EXPECT_BITS(p.settle_s, q.settle_s);
    EXPECT_BITS(p.average_s, q.average_s);
    EXPECT_BITS(p.dem_seconds, q.dem_seconds);
  }
  EXPECT_EQ(a.optimum.status, b.optimum.status);
  EXPECT_BITS(a.optimum.omega_rad_s, b.optimum.omega_rad_s);
  EXPECT_BITS(a.optimum.omega_err_rad_s, b.optimum.omega_err_rad_s);
  EXPECT_BITS(a.optimum.nz_max, b.optimum.nz_max);
  EXPECT_BITS(a.optimum.nz_max_err, b.optimum.nz_max_err);
  EXPECT_EQ(a.optimum.argmax_index, b.optimum.argmax_index);
  EXPECT_EQ(a.optimum.points_used, b.optimum.points_used);
  EXPECT_EQ(a.optimum.note, b.optimum.note);
  expect_same_estimate(a.power_at_optimum_w, b.power_at_optimum_w);
  expect_same_estimate(a.torque_at_optimum_n_m, b.torque_at_optimum_n_m);
  EXPECT_BITS(a.full_drum_factor, b.full_drum_factor);
  EXPECT_BITS(a.fill_seconds, b.fill_seconds);
  EXPECT_BITS(a.dem_seconds, b.dem_seconds);
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.particles, b.particles);
  EXPECT_BITS(a.wall_s, b.wall_s);
  EXPECT_EQ(a.threads, b.threads);
}

CaseResult awkward_result() {
  CaseResult r = sample_result(4, 6, 3);
  r.c.size_mm = 0.1 + 0.2;  // 0.30000000000000004
  r.c.seed = std::numeric_limits<std::uint64_t>::max();
  r.c.number = 123456789;
  r.points[0].omega_rad_s = 1e-300;
  r.points[1].nz = {std::numeric_limits<double>::denorm_min(), -0.0};
  r.points[2].nz_free = {std::numeric_limits<double>::max(), std::nextafter(1.0, 2.0)};
  r.points[3].nz_bins[1] = {1.0 / 3.0, 2.0 / 3.0};
  r.points[4].power_w = {std::numeric_limits<double>::quiet_NaN(),
                         std::numeric_limits<double>::infinity()};
  r.points[5].torque_n_m = {-std::numeric_limits<double>::infinity(), 6.02214076e23};
  r.status = CaseStatus::edge;
  r.reason = "quote \" backslash \\ newline \n tab \t unicode \xc2\xb1";
  r.optimum.status = OptimumStatus::edge;
  r.optimum.omega_err_rad_s = std::numeric_limits<double>::quiet_NaN();
  r.optimum.note = "";
  r.full_drum_factor = 1.0 / 0.08;
  r.steps = std::numeric_limits<std::uint64_t>::max() - 1;
  r.wall_s = 0.1 * 3;
  r.threads = -1;
  return r;
}

TEST(CaseJson, RoundTripIsBitExactThroughText) {
  for (const CaseResult& r : {sample_result(0), sagmill::sweep::test::edge_result(1),
                              sagmill::sweep::test::failed_result(2), awkward_result()}) {
    const std::string text = case_to_json(r).dump();
    const CaseResult back = case_from_json(nlohmann::json::parse(text));
    expect_bit_identical(r, back);
    EXPECT_EQ(case_to_json(back).dump(), text);
    EXPECT_TRUE(same_result(r, back));
  }
}

TEST(CaseJson, StatusesAndNonFiniteAsStrings) {
  const nlohmann::json j = case_to_json(awkward_result());
  EXPECT_EQ(j["status"], "edge");
  EXPECT_EQ(j["optimum"]["status"], "edge");
  EXPECT_EQ(j["optimum"]["omega_err_rad_s"], "nan");
  EXPECT_EQ(j["points"][4]["power_w"]["err"], "inf");
  EXPECT_EQ(j["points"][5]["torque_n_m"]["mean"], "-inf");
  EXPECT_EQ(j["case"]["seed"].get<std::uint64_t>(), std::numeric_limits<std::uint64_t>::max());
  EXPECT_EQ(case_to_json(sample_result(0))["optimum"]["status"], "ok");
  EXPECT_EQ(case_to_json(sagmill::sweep::test::failed_result(0))["status"], "failed");
}

std::string error_of(const nlohmann::json& j) {
  try {
    case_from_json(j);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(CaseJson, MissingKeyIsNamed) {
  const nlohmann::json good = case_to_json(sample_result(3));
  {
    auto j = good;
    j["points"][1]["nz"].erase("err");
    EXPECT_NE(error_of(j).find("'points[1].nz.err'"), std::string::npos) << error_of(j);
  }
  {
    auto j = good;
    j.erase("full_drum_factor");
    EXPECT_NE(error_of(j).find("'full_drum_factor'"), std::string::npos) << error_of(j);
  }
  {
    auto j = good;
    j["case"].erase("seed");
    EXPECT_NE(error_of(j).find("'case.seed'"), std::string::npos) << error_of(j);
  }
  {
    auto j = good;
    j["optimum"].erase("note");
    EXPECT_NE(error_of(j).find("'optimum.note'"), std::string::npos) << error_of(j);
  }
}

TEST(CaseJson, WrongTypeIsNamed) {
  const nlohmann::json good = case_to_json(sample_result(3));
  struct Bad {
    nlohmann::json::json_pointer where;
    nlohmann::json value;
    std::string key;
  };
  const Bad cases[] = {
      {nlohmann::json::json_pointer("/case/number"), "ten", "'case.number'"},
      {nlohmann::json::json_pointer("/case/number"), -3, "'case.number'"},
      {nlohmann::json::json_pointer("/case/number"), 2.5, "'case.number'"},
      {nlohmann::json::json_pointer("/points/2/steady"), 1, "'points[2].steady'"},
      {nlohmann::json::json_pointer("/points/0/nz_bins/3/mean"), "x",
       "'points[0].nz_bins[3].mean'"},
      {nlohmann::json::json_pointer("/points"), nlohmann::json::object(), "'points'"},
      {nlohmann::json::json_pointer("/status"), "good", "'status'"},
      {nlohmann::json::json_pointer("/optimum/status"), "great", "'optimum.status'"},
      {nlohmann::json::json_pointer("/threads"), 1.5, "'threads'"},
      {nlohmann::json::json_pointer("/reason"), nullptr, "'reason'"},
  };
  for (const auto& bad : cases) {
    auto j = good;
    j[bad.where] = bad.value;
    const std::string msg = error_of(j);
    EXPECT_NE(msg.find(bad.key), std::string::npos) << bad.where << ": " << msg;
  }
  EXPECT_FALSE(error_of(nlohmann::json::array()).empty());
}

TEST(CaseJson, SameResultIgnoresOnlyWallTimeAndThreads) {
  const CaseResult a = sample_result(5);
  CaseResult b = a;
  b.wall_s = 999.0;
  b.threads = 64;
  EXPECT_TRUE(same_result(a, b));
  EXPECT_EQ(first_difference(a, b), "");

  CaseResult c = a;
  c.points[3].nz_bins[2].err = std::nextafter(c.points[3].nz_bins[2].err, 1.0);
  EXPECT_FALSE(same_result(a, c));
  EXPECT_EQ(first_difference(a, c).rfind("points[3].nz_bins[2].err", 0), 0u)
      << first_difference(a, c);

  CaseResult d = a;
  d.optimum.nz_max = -0.0;
  CaseResult e = a;
  e.optimum.nz_max = 0.0;
  EXPECT_FALSE(same_result(d, e));  // bit for bit: -0 is not +0

  CaseResult f = a;
  f.points.pop_back();
  EXPECT_NE(first_difference(a, f).find("points"), std::string::npos);
}

}  // namespace
