#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <string>

#include "sagmill/io/atomic_file.hpp"
#include "sagmill/io/checkpoint_file.hpp"
#include "sagmill/io/error.hpp"
#include "sagmill/io/provenance.hpp"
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

// A container of the given payload with a valid header and checksum: what a crafted file
// looks like (the checksum proves nothing about the content).
std::string with_valid_header(const std::string& payload, std::uint32_t sections) {
  std::string out("SAGMILL-CKPT\0\0\0\0", 16);
  auto append = [&](auto v) { out.append(reinterpret_cast<const char*>(&v), sizeof v); };
  append(std::uint32_t{1});
  append(sections);
  append(static_cast<std::uint64_t>(payload.size()));
  append(sagmill::io::fnv1a64(payload));
  return out + payload;
}

std::string section(const std::string& name, std::uint64_t length, const std::string& data) {
  std::string out;
  const auto n = static_cast<std::uint32_t>(name.size());
  out.append(reinterpret_cast<const char*>(&n), sizeof n);
  out += name;
  out.append(reinterpret_cast<const char*>(&length), sizeof length);
  return out + data;
}

std::string parse_error(const std::string& bytes) {
  try {
    CheckpointFile::parse(bytes, "crafted.sgck");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// Issue 18, defect 3: the container's own lengths are checked against the bytes that remain
// (a length near 2^64 must not wrap around), a section count against what the payload can
// hold, and a name given twice is refused rather than one of them silently read.
TEST(CheckpointFile, CraftedLengthsCountsAndRepeatedNamesAreRefused) {
  const std::string a = section("a", 3, "xyz");
  EXPECT_EQ(parse_error(with_valid_header(a, 1)), "");
  std::string e = parse_error(with_valid_header(section("a", ~std::uint64_t{0}, "xyz"), 1));
  EXPECT_NE(e.find("crafted.sgck"), std::string::npos) << e;
  EXPECT_NE(e.find("malformed"), std::string::npos) << e;
  EXPECT_NE(e.find("18446744073709551615 bytes"), std::string::npos) << e;
  e = parse_error(with_valid_header(a, 0xffffffffu));
  EXPECT_NE(e.find("4294967295 sections"), std::string::npos) << e;
  e = parse_error(with_valid_header(a + section("a", 1, "q"), 2));
  EXPECT_NE(e.find("section 'a' appears twice"), std::string::npos) << e;
  // A name longer than what remains.
  std::string long_name = a;
  const std::uint32_t huge = 0x7fffffffu;
  std::memcpy(long_name.data(), &huge, sizeof huge);
  e = parse_error(with_valid_header(long_name, 1));
  EXPECT_NE(e.find("malformed"), std::string::npos) << e;
  EXPECT_EQ(CheckpointFile::parse(with_valid_header(a, 1), "crafted.sgck").source(),
            "crafted.sgck");
}

}  // namespace
