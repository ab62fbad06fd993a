#include "framework/host/checkpoint.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "framework/host/error.h"

namespace srl::host {
namespace {

TEST(Checkpoint, RoundTripsValuesExactly) {
  ByteWriter w;
  w.Put<int64_t>(-42);
  w.Put<double>(0.1 + 0.2);
  w.PutVector(std::vector<double>{1.0 / 3.0, -0.0, 1e-300});
  w.PutString("nu");
  const std::string sealed = SealCheckpoint(w.bytes());
  ByteReader r(UnsealCheckpoint(sealed, "f"));
  EXPECT_EQ(r.Get<int64_t>(), -42);
  EXPECT_EQ(r.Get<double>(), 0.1 + 0.2);
  EXPECT_EQ(r.GetVector<double>(), (std::vector<double>{1.0 / 3.0, -0.0, 1e-300}));
  EXPECT_EQ(r.GetString(), "nu");
  EXPECT_TRUE(r.at_end());
}

// Empty vectors and strings round-trip too (the fuzzer found an empty vector read through
// a null pointer, undefined behaviour that UBSan reports).
TEST(Checkpoint, RoundTripsEmptyVectorsAndStrings) {
  ByteWriter w;
  w.PutVector(std::vector<float>{});
  w.PutString("");
  w.PutVector(std::vector<double>{2.5});
  ByteReader r(w.bytes());
  EXPECT_TRUE(r.GetVector<float>().empty());
  EXPECT_EQ(r.GetString(), "");
  EXPECT_EQ(r.GetVector<double>(), std::vector<double>{2.5});
  EXPECT_TRUE(r.at_end());
}

TEST(Checkpoint, DetectsTruncationAndCorruption) {
  ByteWriter w;
  w.PutVector(std::vector<double>(100, 2.0));
  const std::string sealed = SealCheckpoint(w.bytes());
  EXPECT_THROW(UnsealCheckpoint(sealed.substr(0, sealed.size() - 1), "f"), Error);
  std::string flipped = sealed;
  flipped[40] ^= 1;
  EXPECT_THROW(UnsealCheckpoint(flipped, "f"), Error);
  EXPECT_THROW(UnsealCheckpoint("garbage", "f"), Error);
  ByteReader short_reader(w.bytes().substr(0, 20));
  EXPECT_THROW(short_reader.GetVector<double>(), Error);
}

TEST(Checkpoint, AtomicWriteLeavesNoTemporaryFile) {
  const auto dir = std::filesystem::temp_directory_path() / "srl-checkpoint-test";
  std::filesystem::create_directories(dir);
  WriteFileAtomically(dir / "state.bin", "first");
  WriteFileAtomically(dir / "state.bin", "second");
  EXPECT_EQ(ReadFile(dir / "state.bin"), "second");
  EXPECT_FALSE(std::filesystem::exists(dir / "state.bin.tmp"));
  EXPECT_THROW(WriteFileAtomically(dir / "missing" / "x", "y"), Error);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace srl::host
