// The output-folder policy (sagmill/io/output_folder.hpp, docs/security.md).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "sagmill/io/atomic_file.hpp"
#include "sagmill/io/error.hpp"
#include "sagmill/io/input_files.hpp"
#include "sagmill/io/output_folder.hpp"
#include "sagmill/io/provenance.hpp"
#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;
using sagmill::InputError;
using sagmill::io::OutputFolder;
using sagmill::io::OutputPolicy;
using sagmill::io::write_file_atomically;
using sagmill::test::error_of;
using sagmill::test::TempDir;

OutputPolicy policy(bool force = false) {
  return {"--out", {"summary.json", "vtk/frame_*.vtk"}, force, "--force", "resume DIR/ck"};
}

TEST(OutputFolder, AnEmptyPathAFileAndTheCurrentFolderAreRefused) {
  TempDir dir;
  EXPECT_NE(error_of([] { OutputFolder("", policy()).check(); }).find("an empty path"),
            std::string::npos);
  write_file_atomically(dir / "f", "x");
  EXPECT_NE(error_of([&] { OutputFolder(dir / "f", policy()).check(); }).find("not a folder"),
            std::string::npos);
  const fs::path cwd = fs::current_path();
  fs::current_path(dir.path());
  const std::string e = error_of([] { OutputFolder(".", policy()).check(); });
  const std::string e2 = error_of([&] { OutputFolder(dir.path(), policy()).check(); });
  fs::current_path(cwd);
  EXPECT_NE(e.find("current folder"), std::string::npos) << e;
  EXPECT_NE(e2.find("current folder"), std::string::npos) << e2;
}

TEST(OutputFolder, EarlierOutputsAreNamedAndForceRemovesOnlyThem) {
  TempDir dir;
  const fs::path out = dir / "out";
  write_file_atomically(out / "summary.json", "{}");
  write_file_atomically(out / "vtk" / "frame_000.vtk", "a");
  write_file_atomically(out / "vtk" / "frame_001.vtk", "b");
  write_file_atomically(out / "notes.txt", "mine");
  const std::string e = error_of([&] { OutputFolder(out, policy()).check(); });
  EXPECT_NE(e.find("summary.json"), std::string::npos) << e;
  EXPECT_NE(e.find("vtk/frame_000.vtk"), std::string::npos) << e;
  EXPECT_NE(e.find("--force"), std::string::npos) << e;
  EXPECT_NE(e.find("resume " + out.string() + "/ck"), std::string::npos) << e;
  OutputFolder forced(out, policy(true));
  forced.prepare();
  EXPECT_EQ(forced.removed().size(), 3u);
  EXPECT_FALSE(fs::exists(out / "summary.json"));
  EXPECT_FALSE(fs::exists(out / "vtk" / "frame_001.vtk"));
  EXPECT_TRUE(fs::exists(out / "notes.txt"));
  // Other files alone do not make a folder another run's.
  EXPECT_NO_THROW(OutputFolder(out, policy()).check());
}

TEST(OutputFolder, PrepareMakesTheFolderAndRemovesItAgainWhenNothingWasWritten) {
  TempDir dir;
  const fs::path out = dir / "a" / "b";
  {
    OutputFolder f(out, policy());
    f.prepare();
    EXPECT_TRUE(fs::is_directory(out));
    EXPECT_TRUE(fs::is_empty(out));  // the probe is gone
  }
  EXPECT_FALSE(fs::exists(dir / "a"));  // both levels it made
  {
    OutputFolder f(out, policy());
    f.prepare();
    write_file_atomically(out / "summary.json", "{}");
  }
  EXPECT_TRUE(fs::exists(out / "summary.json"));
  // An existing folder is never removed.
  fs::create_directories(dir / "kept");
  { OutputFolder(dir / "kept", policy()).prepare(); }
  EXPECT_TRUE(fs::is_directory(dir / "kept"));
}

TEST(OutputFolder, AnUnwritablePlaceIsBadInputBeforeAnyWork) {
  TempDir dir;
  write_file_atomically(dir / "file", "x");
  const std::string e = error_of([&] { OutputFolder(dir / "file" / "out", policy()).prepare(); });
  EXPECT_NE(e.find("cannot write"), std::string::npos) << e;
  if (fs::is_directory("/sys/kernel")) {  // read-only even for root
    const std::string s = error_of([] { OutputFolder("/sys/kernel/sagmill", policy()).prepare(); });
    EXPECT_NE(s.find("cannot write"), std::string::npos) << s;
  }
}

TEST(OutputFolder, StaleTemporariesOfDeadWritersGoAndLiveOnesStay) {
  TempDir dir;
  const fs::path out = dir / "out";
  write_file_atomically(out / ".summary.json.tmp.999999999.ab12", "half");
  write_file_atomically(out / "vtk" / ".frame_000.vtk.tmp.999999998.ff", "half");
  const fs::path live = out / (".summary.json.tmp." + std::to_string(::getpid()) + ".1");
  write_file_atomically(live, "being written");
  write_file_atomically(out / ".hidden.tmp.notapid.1", "a user's file");
  EXPECT_EQ(sagmill::io::stale_temporary_files(out).size(), 1u);
  OutputFolder f(out, policy());
  f.prepare();
  EXPECT_EQ(f.removed().size(), 2u);
  EXPECT_FALSE(fs::exists(out / ".summary.json.tmp.999999999.ab12"));
  EXPECT_FALSE(fs::exists(out / "vtk" / ".frame_000.vtk.tmp.999999998.ff"));
  EXPECT_TRUE(fs::exists(live));
  EXPECT_TRUE(fs::exists(out / ".hidden.tmp.notapid.1"));
}

TEST(OutputFolder, ARunsOwnFolderIsNotRefused) {
  TempDir dir;
  write_file_atomically(dir / "run" / "summary.json", "{}");
  OutputPolicy own = policy();
  own.own_run = true;
  EXPECT_NO_THROW(OutputFolder(dir / "run", own).prepare());
  EXPECT_TRUE(fs::exists(dir / "run" / "summary.json"));
}

TEST(OutputFile, NeverAnInputNeverAFolderAndWritable) {
  TempDir dir;
  write_file_atomically(dir / "data.csv", "a\n1\n");
  fs::create_directories(dir / "sub");
  using sagmill::io::check_output_file;
  for (const fs::path& p :
       {dir / "data.csv", dir / "." / "data.csv", dir / "sub" / ".." / "data.csv"}) {
    const std::string e = error_of([&] { check_output_file(p, "--out", {dir / "data.csv"}); });
    EXPECT_NE(e.find("is the input file"), std::string::npos) << p << ": " << e;
  }
  EXPECT_NE(error_of([&] { check_output_file(dir / "sub", "--out"); }).find("is a directory"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              check_output_file(dir / "data.csv" / "m.json", "--out");
            }).find("cannot write"),
            std::string::npos);
  EXPECT_NE(error_of([&] { check_output_file("", "--out"); }).find("empty"), std::string::npos);
  EXPECT_NO_THROW(
      check_output_file(dir / "new" / "deeper" / "m.json", "--out", {dir / "data.csv"}));
  EXPECT_FALSE(fs::exists(dir / "new"));  // checked, not made
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator{}), 2);
}

TEST(InputFiles, AHashIsTheContentHashAndAChangeIsNamed) {
  TempDir dir;
  write_file_atomically(dir / "m.toml", "restitution = 0.5\n");
  const auto f = sagmill::io::hash_input_file("materials", dir / "m.toml");
  EXPECT_EQ(f.hash, sagmill::io::content_hash("restitution = 0.5\n"));
  EXPECT_EQ(f.bytes, 18u);
  EXPECT_TRUE(sagmill::io::changed_input_files({f}).empty());
  const auto back = sagmill::io::input_files_from_json(sagmill::io::input_files_json({f}), "x");
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].hash, f.hash);
  EXPECT_EQ(back[0].path, f.path);
  write_file_atomically(dir / "m.toml", "restitution = 0.8\n");
  auto changed = sagmill::io::changed_input_files({f});
  ASSERT_EQ(changed.size(), 1u);
  EXPECT_NE(changed[0].find((dir / "m.toml").string()), std::string::npos) << changed[0];
  fs::remove(dir / "m.toml");
  changed = sagmill::io::changed_input_files({f});
  ASSERT_EQ(changed.size(), 1u);
  EXPECT_NE(changed[0].find("missing"), std::string::npos) << changed[0];
  EXPECT_THROW(sagmill::io::hash_input_file("mesh", dir.path()), InputError);
}

TEST(ReadFile, AFolderIsCalledAFolderAndAMissingFileMissing) {
  TempDir dir;
  EXPECT_NE(error_of([&] { sagmill::io::read_file(dir.path()); }).find("is a directory"),
            std::string::npos);
  EXPECT_NE(error_of([&] { sagmill::io::read_file(dir / "none"); }).find("no such file"),
            std::string::npos);
}

TEST(AtomicFile, AFailedWriteNamesTheTargetAndTheReason) {
  TempDir dir;
  write_file_atomically(dir / "file", "x");
  try {
    write_file_atomically(dir / "file" / "out.json", "data");
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("cannot write " + (dir / "file" / "out.json").string()), std::string::npos)
        << m;
    EXPECT_EQ(m.find("filesystem error"), std::string::npos) << m;
  }
}

}  // namespace
