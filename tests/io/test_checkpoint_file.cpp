#include <gtest/gtest.h>

#include <string>

#include "sagmill/io/atomic_file.hpp"
#include "sagmill/io/checkpoint_file.hpp"
#include "sagmill/io/error.hpp"
#include "test_support.hpp"

namespace {

using sagmill::InputError;
using sagmill::io::CheckpointFile;

CheckpointFile sample() {
  CheckpointFile f;
  f.put_string("kind", "sagmill-dem-state");
  f.put_u64("step", 123456789ull);
  f.put_f64("time", 0.1 + 0.2);
  f.put_array<double>("x", {1.0, -2.5, 1e-300});
  return f;
}

TEST(CheckpointFile, RoundTripsBitExactly) {
  sagmill::test::TempDir dir;
  sample().write(dir / "c.ckpt");
  const auto back = CheckpointFile::read(dir / "c.ckpt");
  EXPECT_EQ(back.get("kind"), "sagmill-dem-state");
  EXPECT_EQ(back.get_u64("step"), 123456789ull);
  EXPECT_EQ(back.get_f64("time"), 0.1 + 0.2);
  EXPECT_EQ(back.get_array<double>("x"), (std::vector<double>{1.0, -2.5, 1e-300}));
  EXPECT_EQ(back.serialize(), sample().serialize());
}

TEST(CheckpointFile, RefusesForeignTruncatedAndCorruptFiles) {
  const std::string good = sample().serialize();
  auto message = [](const std::string& bytes) {
    try {
      CheckpointFile::parse(bytes, "f.ckpt");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message("not a checkpoint at all, just text").find("bad magic"), std::string::npos);
  EXPECT_NE(message(good.substr(0, good.size() - 3)).find("truncated"), std::string::npos);
  std::string flipped = good;
  flipped[flipped.size() - 2] ^= 0x10;
  EXPECT_NE(message(flipped).find("checksum"), std::string::npos);
  std::string future = good;
  future[16] = 9;  // container version
  EXPECT_NE(message(future).find("version 9"), std::string::npos);
  EXPECT_THROW(CheckpointFile::parse(good, "f").get("absent"), InputError);
}

}  // namespace
