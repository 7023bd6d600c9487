#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sagmill/io/atomic_file.hpp"
#include "sagmill/io/error.hpp"
#include "sagmill/sweep/case_json.hpp"
#include "sagmill/sweep/journal.hpp"
#include "sample_results.hpp"
#include "test_support.hpp"

namespace {

using namespace sagmill::sweep;
using sagmill::InputError;
using sagmill::io::read_file;
using sagmill::sweep::test::sample_result;
using sagmill::test::error_of;
using sagmill::test::TempDir;

const std::string kHash = "fnv1a64:0123456789abcdef";
const std::string kOtherHash = "fnv1a64:fedcba9876543210";

void append_raw(const std::filesystem::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::app);
  out << bytes;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::size_t pos = 0;
  while (pos < text.size()) {
    const auto nl = text.find('\n', pos);
    lines.push_back(text.substr(pos, nl - pos));
    if (nl == std::string::npos) break;
    pos = nl + 1;
  }
  return lines;
}

void expect_same_cases(const std::vector<CaseResult>& a, const std::vector<CaseResult>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(case_to_json(a[i]).dump(), case_to_json(b[i]).dump()) << "case " << i;
  }
}

TEST(Journal, CreatesTheHeaderLine) {
  TempDir dir;
  const auto path = dir / "out" / "journal.jsonl";  // parent created
  { Journal j = Journal::open(path, kHash); }
  const std::string text = read_file(path);
  ASSERT_FALSE(text.empty());
  EXPECT_EQ(text.back(), '\n');
  const auto lines = lines_of(text);
  ASSERT_EQ(lines.size(), 1u);
  const auto h = nlohmann::json::parse(lines[0]);
  EXPECT_EQ(h["kind"], "sagmill sweep journal");
  EXPECT_EQ(h["format"], 1);
  EXPECT_EQ(h["config_hash"], kHash);
  EXPECT_EQ(h["generator"]["tool"], "sag_sweep");
  EXPECT_EQ(h["generator"]["config_hash"], kHash);
  EXPECT_TRUE(Journal::read(path, kHash).empty());
}

TEST(Journal, AppendThenReopenReadsTheSame) {
  TempDir dir;
  const auto path = dir / "journal.jsonl";
  std::vector<CaseResult> written = {sample_result(2), test::edge_result(0),
                                     test::failed_result(1)};
  {
    Journal j = Journal::open(path, kHash);
    for (const auto& r : written)
      EXPECT_TRUE(j.append(r));
    expect_same_cases(j.cases(), written);
  }
  const auto lines = lines_of(read_file(path));
  ASSERT_EQ(lines.size(), 4u);
  for (std::size_t i = 1; i < lines.size(); ++i)
    EXPECT_EQ(nlohmann::json::parse(lines[i])["kind"], "case");

  expect_same_cases(Journal::read(path, kHash), written);
  Journal j = Journal::open(path, kHash);
  EXPECT_EQ(j.dropped_bytes(), 0u);
  expect_same_cases(j.cases(), written);
  ASSERT_NE(j.find(sample_result(2).c.key()), nullptr);
  EXPECT_EQ(j.find("size_mm=1,number=1"), nullptr);
  EXPECT_TRUE(j.append(sample_result(3)));
  written.push_back(sample_result(3));
  expect_same_cases(j.cases(), written);
  expect_same_cases(Journal::read(path, kHash), written);
}

TEST(Journal, TornTailIsDroppedAndTheNextAppendGivesAValidFile) {
  TempDir dir;
  const auto path = dir / "journal.jsonl";
  {
    Journal j = Journal::open(path, kHash);
    j.append(sample_result(0));
    j.append(sample_result(1));
  }
  const std::string intact = read_file(path);
  const std::string line = journal_case_line(sample_result(2));
  append_raw(path, line.substr(0, line.size() / 2));  // SIGKILL mid-write

  EXPECT_EQ(Journal::read(path, kHash).size(), 2u);  // reading alone tolerates it...
  EXPECT_EQ(read_file(path).size(), intact.size() + line.size() / 2);  // ...and changes nothing
  {
    Journal j = Journal::open(path, kHash);
    EXPECT_EQ(j.dropped_bytes(), line.size() / 2);
    EXPECT_EQ(j.cases().size(), 2u);
    EXPECT_EQ(read_file(path), intact);  // cut back to the last complete line
    j.append(sample_result(2));
  }
  EXPECT_EQ(read_file(path), intact + line);
  const auto cases = Journal::read(path, kHash);
  ASSERT_EQ(cases.size(), 3u);
  EXPECT_TRUE(same_result(cases[2], sample_result(2)));
}

TEST(Journal, UnparsableLastLineWithNewlineIsDropped) {
  TempDir dir;
  const auto path = dir / "journal.jsonl";
  {
    Journal j = Journal::open(path, kHash);
    j.append(sample_result(0));
  }
  const std::string intact = read_file(path);
  append_raw(path, std::string("{\"kind\":\"case\",\"ca\0\0\0\n", 22));
  EXPECT_EQ(Journal::read(path, kHash).size(), 1u);
  Journal j = Journal::open(path, kHash);
  EXPECT_EQ(j.dropped_bytes(), 22u);
  EXPECT_EQ(read_file(path), intact);
}

TEST(Journal, TornHeaderIsRewritten) {
  TempDir dir;
  const auto path = dir / "journal.jsonl";
  append_raw(path, journal_header_line(kHash).substr(0, 20));
  EXPECT_TRUE(Journal::read(path, kHash).empty());
  {
    Journal j = Journal::open(path, kHash);
    j.append(sample_result(0));
  }
  EXPECT_EQ(read_file(path), journal_header_line(kHash) + journal_case_line(sample_result(0)));
}

TEST(Journal, DifferentConfigHashIsRefused) {
  TempDir dir;
  const auto path = dir / "journal.jsonl";
  { Journal::open(path, kHash).append(sample_result(0)); }
  const std::string before = read_file(path);
  for (const std::string& msg : {error_of([&] { Journal::open(path, kOtherHash); }),
                                 error_of([&] { Journal::read(path, kOtherHash); })}) {
    EXPECT_NE(msg.find(kHash), std::string::npos) << msg;
    EXPECT_NE(msg.find(kOtherHash), std::string::npos) << msg;
    EXPECT_NE(msg.find(path.string()), std::string::npos) << msg;
  }
  EXPECT_EQ(read_file(path), before);
}

TEST(Journal, CorruptMiddleLineIsRefusedWithItsLineNumber) {
  TempDir dir;
  const auto path = dir / "journal.jsonl";
  {
    Journal j = Journal::open(path, kHash);
    for (std::size_t i = 0; i < 4; ++i)
      j.append(sample_result(i));
  }
  auto lines = lines_of(read_file(path));
  ASSERT_EQ(lines.size(), 5u);
  const auto rewrite = [&](std::vector<std::string> ls) {
    std::string text;
    for (const auto& l : ls)
      text += l + "\n";
    sagmill::io::write_file_atomically(path, text);
  };

  auto bad = lines;
  bad[2] = bad[2].substr(0, bad[2].size() / 2);  // line 3 of 5: not valid JSON
  rewrite(bad);
  std::string msg = error_of([&] { Journal::open(path, kHash); });
  EXPECT_NE(msg.find(path.string() + ":3:"), std::string::npos) << msg;
  EXPECT_NE(error_of([&] { Journal::read(path, kHash); }).find(":3:"), std::string::npos);

  bad = lines;
  auto j = nlohmann::json::parse(bad[3]);
  j["points"][0].erase("omega_rad_s");  // valid JSON, a key missing
  bad[3] = j.dump();
  rewrite(bad);
  msg = error_of([&] { Journal::read(path, kHash); });
  EXPECT_NE(msg.find(":4:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("points[0].omega_rad_s"), std::string::npos) << msg;

  bad = lines;
  bad.insert(bad.begin() + 2, "");  // an empty line in the middle
  rewrite(bad);
  msg = error_of([&] { Journal::read(path, kHash); });
  EXPECT_NE(msg.find(":3:"), std::string::npos) << msg;

  bad = lines;
  bad[1] = "[1, 2, 3]";  // JSON, but not a case record
  rewrite(bad);
  msg = error_of([&] { Journal::read(path, kHash); });
  EXPECT_NE(msg.find(":2:"), std::string::npos) << msg;
}

TEST(Journal, NotAJournalIsRefused) {
  TempDir dir;
  const auto path = dir / "other.jsonl";
  append_raw(path, "{\"kind\":\"something else\"}\n");
  const std::string msg = error_of([&] { Journal::open(path, kHash); });
  EXPECT_NE(msg.find("not a sagmill sweep journal"), std::string::npos) << msg;

  const auto path2 = dir / "future.jsonl";
  append_raw(path2, "{\"kind\":\"sagmill sweep journal\",\"format\":2,\"config_hash\":\"x\"}\n");
  EXPECT_NE(error_of([&] { Journal::read(path2, "x"); }).find("format 2"), std::string::npos);
  EXPECT_NE(error_of([&] { Journal::read(dir / "missing.jsonl", kHash); }), "");
}

TEST(Journal, DuplicateCaseKeepsTheFirstAndRefusesAConflict) {
  TempDir dir;
  const auto path = dir / "journal.jsonl";
  { Journal::open(path, kHash).append(sample_result(0)); }
  CaseResult rerun = sample_result(0);
  rerun.wall_s = 1e6;
  rerun.threads = 32;
  append_raw(path, journal_case_line(rerun));  // e.g. a case re-run after a lost fsync
  auto cases = Journal::read(path, kHash);
  ASSERT_EQ(cases.size(), 1u);
  EXPECT_EQ(cases[0].wall_s, sample_result(0).wall_s);  // the first is kept

  {
    Journal j = Journal::open(path, kHash);
    EXPECT_FALSE(j.append(rerun));  // already recorded: nothing written
    CaseResult different = sample_result(0);
    different.optimum.omega_rad_s += 1e-9;
    const std::string msg = error_of([&] { j.append(different); });
    EXPECT_NE(msg.find(sample_result(0).c.key()), std::string::npos) << msg;
    EXPECT_NE(msg.find("optimum.omega_rad_s"), std::string::npos) << msg;
  }
  const std::string before = read_file(path);
  CaseResult conflicting = sample_result(0);
  conflicting.points[1].nz.mean += 1.0;
  append_raw(path, journal_case_line(conflicting));
  const std::string msg = error_of([&] { Journal::read(path, kHash); });
  EXPECT_NE(msg.find("inconsistent journal"), std::string::npos) << msg;
  EXPECT_NE(msg.find("line 2"), std::string::npos) << msg;
  EXPECT_NE(msg.find("line 4"), std::string::npos) << msg;
  EXPECT_NE(msg.find("points[1].nz.mean"), std::string::npos) << msg;
  EXPECT_EQ(read_file(path).size(), before.size() + journal_case_line(conflicting).size());
}

TEST(Journal, ASecondWriterIsRefused) {
  TempDir dir;
  const auto path = dir / "journal.jsonl";
  Journal first = Journal::open(path, kHash);
  const std::string msg = error_of([&] { Journal::open(path, kHash); });
  EXPECT_NE(msg.find("another process"), std::string::npos) << msg;
  Journal moved = std::move(first);  // the lock moves with it
  EXPECT_NE(error_of([&] { Journal::open(path, kHash); }), "");
  EXPECT_TRUE(moved.append(sample_result(0)));
}

TEST(Journal, ASweepKilledMidAppendResumesFromAValidJournal) {
  TempDir dir;
  const auto path = dir / "journal.jsonl";
  { Journal::open(path, kHash); }
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {  // a sweep appending as fast as it can until killed
    try {
      Journal j = Journal::open(path, kHash);
      for (std::size_t i = 0;; ++i)
        j.append(sample_result(i, 40, 16));
    } catch (...) {
    }
    ::_exit(3);
  }
  for (int waited = 0; waited < 20000; waited += 5) {  // until a few cases are in
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    if (std::filesystem::file_size(path) >
        journal_header_line(kHash).size() + 3 * journal_case_line(sample_result(0, 40, 16)).size())
      break;
  }
  ASSERT_EQ(::kill(child, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the appending child exited by itself: " << status;

  Journal j = Journal::open(path, kHash);
  const std::size_t n = j.cases().size();
  ASSERT_GE(n, 3u);
  for (std::size_t i = 0; i < n; ++i)
    EXPECT_TRUE(same_result(j.cases()[i], sample_result(i, 40, 16))) << i;
  EXPECT_TRUE(j.append(sample_result(n, 40, 16)));
  EXPECT_EQ(Journal::read(path, kHash).size(), n + 1);
}

TEST(Journal, InvalidUtf8InAReasonDoesNotBreakTheLine) {
  TempDir dir;
  const auto path = dir / "journal.jsonl";
  CaseResult r = test::failed_result(0);
  r.reason = "bad byte \xff here";
  { Journal::open(path, kHash).append(r); }
  const auto cases = Journal::read(path, kHash);
  ASSERT_EQ(cases.size(), 1u);
  EXPECT_EQ(cases[0].reason, "bad byte \xef\xbf\xbd here");  // U+FFFD
}

}  // namespace
