#include "framework/host/checkpoint.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <iterator>
#include <string>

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
  // a folder reads as nothing through a stream: refused, not taken for an empty file
  try {
    ReadFile(dir);
    ADD_FAILURE() << "a folder was read";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("it is a folder"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}

// A write replaces a regular file only: through a symbolic link it replaces the link's
// target and keeps the link; a FIFO or a folder at the path is refused and stays.
TEST(Checkpoint, AtomicWriteRefusesWhatIsNotARegularFile) {
  const auto dir = std::filesystem::temp_directory_path() / "srl-checkpoint-kinds-test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir / "folder");
  WriteFileAtomically(dir / "target.json", "old");
  std::filesystem::create_symlink("target.json", dir / "link.json");
  WriteFileAtomically(dir / "link.json", "new");
  EXPECT_TRUE(std::filesystem::is_symlink(dir / "link.json"));
  EXPECT_EQ(ReadFile(dir / "target.json"), "new");

  ASSERT_EQ(::mkfifo((dir / "fifo").c_str(), 0644), 0);
  for (const char* name : {"fifo", "folder"}) {
    try {
      WriteFileAtomically(dir / name, "x");
      ADD_FAILURE() << name << " was written";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("it exists and is not a regular file"), std::string::npos) << e.what();
    }
  }
  EXPECT_TRUE(std::filesystem::is_fifo(dir / "fifo"));
  EXPECT_TRUE(std::filesystem::is_directory(dir / "folder"));
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), {}), 4) << "a temporary file stayed";
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace srl::host
