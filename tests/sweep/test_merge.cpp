#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <vector>

#include "sagmill/sweep/case_json.hpp"
#include "sagmill/sweep/journal.hpp"
#include "sagmill/sweep/merge.hpp"
#include "sagmill/sweep/tables.hpp"
#include "sample_results.hpp"
#include "test_support.hpp"

namespace {

using namespace sagmill::sweep;
using sagmill::sweep::test::sample_result;
using sagmill::test::error_of;
using sagmill::test::TempDir;

const std::string kHash = "fnv1a64:1111111111111111";

std::filesystem::path shard(const TempDir& dir, const std::string& name, const std::string& hash,
                            const std::vector<CaseResult>& cases) {
  const auto path = dir / name;
  Journal j = Journal::open(path, hash);
  for (const auto& r : cases)
    j.append(r);
  return path;
}

TEST(Merge, ShardsJoinToTheUnion) {
  TempDir dir;
  std::vector<CaseResult> all;
  for (std::size_t i = 0; i < 10; ++i)
    all.push_back(i == 6 ? test::failed_result(i) : sample_result(i));
  CaseResult again = all[3];  // a case two shards both ran (e.g. a re-queued array task)
  again.wall_s = 5000.0;
  again.threads = 16;
  const std::vector<std::filesystem::path> paths = {
      shard(dir, "b.jsonl", kHash, {all[9], all[1], all[5], all[3]}),
      shard(dir, "a.jsonl", kHash, {all[0], all[2], again, all[4], all[6]}),
      shard(dir, "c.jsonl", kHash, {all[8], all[7]}), shard(dir, "empty.jsonl", kHash, {})};
  const MergedSweep m = merge_journals(paths);
  EXPECT_EQ(m.config_hash, kHash);
  ASSERT_EQ(m.cases.size(), all.size());
  for (std::size_t i = 0; i < all.size(); ++i) {
    EXPECT_EQ(m.cases[i].c.index, i);
    EXPECT_TRUE(same_result(m.cases[i], all[i])) << i;
  }
  EXPECT_EQ(m.cases[3].wall_s, all[3].wall_s);  // the first seen is kept
  EXPECT_EQ(optimal_speeds_csv(m.cases, kHash), optimal_speeds_csv(all, kHash));
  EXPECT_EQ(nz_curves_csv(m.cases, kHash), nz_curves_csv(all, kHash));
}

TEST(Merge, ATornShardTailIsIgnored) {
  TempDir dir;
  const auto a = shard(dir, "a.jsonl", kHash, {sample_result(0)});
  const auto b = shard(dir, "b.jsonl", kHash, {sample_result(1)});
  {
    std::ofstream out(b, std::ios::app);
    out << journal_case_line(sample_result(2)).substr(0, 100);
  }
  EXPECT_EQ(merge_journals({a, b}).cases.size(), 2u);
}

TEST(Merge, RefusesJournalsOfDifferentConfigHashes) {
  TempDir dir;
  const std::string other = "fnv1a64:2222222222222222";
  const auto a = shard(dir, "a.jsonl", kHash, {sample_result(0)});
  const auto b = shard(dir, "b.jsonl", other, {sample_result(1)});
  const std::string msg = error_of([&] { merge_journals({a, b}); });
  for (const std::string& s : {a.string(), b.string(), kHash, other})
    EXPECT_NE(msg.find(s), std::string::npos) << s << " not in: " << msg;
}

TEST(Merge, RefusesConflictingDuplicates) {
  TempDir dir;
  CaseResult changed = sample_result(1);
  changed.optimum.omega_err_rad_s *= 2.0;
  const auto a = shard(dir, "a.jsonl", kHash, {sample_result(0), sample_result(1)});
  const auto b = shard(dir, "b.jsonl", kHash, {changed});
  const std::string msg = error_of([&] { merge_journals({a, b}); });
  for (const std::string& s :
       {a.string(), b.string(), sample_result(1).c.key(), std::string("optimum.omega_err_rad_s")})
    EXPECT_NE(msg.find(s), std::string::npos) << s << " not in: " << msg;
}

TEST(Merge, RefusesTwoCasesAtOnePlanIndex) {
  TempDir dir;
  CaseResult other = sample_result(1);
  other.c.index = 0;  // another plan
  const auto a = shard(dir, "a.jsonl", kHash, {sample_result(0)});
  const auto b = shard(dir, "b.jsonl", kHash, {other});
  const std::string msg = error_of([&] { merge_journals({a, b}); });
  EXPECT_NE(msg.find("plan index 0"), std::string::npos) << msg;
}

TEST(Merge, RefusesNoJournalsAndMissingFiles) {
  TempDir dir;
  EXPECT_NE(error_of([] { merge_journals({}); }), "");
  EXPECT_NE(error_of([&] { merge_journals({dir / "missing.jsonl"}); }).find("missing.jsonl"),
            std::string::npos);
}

}  // namespace
