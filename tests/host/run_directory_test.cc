#include "framework/host/run_directory.h"

#include <gtest/gtest.h>

#include <fstream>

#include "framework/host/error.h"

namespace srl::host {
namespace {

// The staging directory is hidden beside the final path, appears there only on Publish,
// never replaces an existing directory, and is removed when it is not published.
TEST(RunDirectory, StagedStartAppearsAtOnceOrNotAtAll) {
  const std::filesystem::path base = std::filesystem::temp_directory_path() / "srl-run-directory-test";
  std::filesystem::remove_all(base);
  const RunPaths paths{base / "nested" / "run"};
  std::filesystem::path staging_root;
  {
    StagedRunDirectory staged(paths);
    staging_root = staged.staging().root;
    EXPECT_EQ(staging_root.parent_path(), std::filesystem::absolute(paths.root).parent_path());
    EXPECT_EQ(staging_root.filename().string().rfind(".run.starting-", 0), 0u) << staging_root;
    EXPECT_TRUE(std::filesystem::is_directory(staged.staging().checkpoint_dir()));
    EXPECT_FALSE(std::filesystem::exists(paths.root));
  }
  EXPECT_FALSE(std::filesystem::exists(staging_root)) << "an unpublished staging directory was left";
  EXPECT_FALSE(std::filesystem::exists(paths.root));
  {
    StagedRunDirectory staged(paths);
    std::ofstream(staged.staging().config()) << "{}";
    staged.Publish();
    EXPECT_TRUE(std::filesystem::exists(paths.config()));
    EXPECT_FALSE(std::filesystem::exists(staged.staging().root));
  }
  EXPECT_TRUE(std::filesystem::exists(paths.config())) << "a published directory was removed";
  EXPECT_THROW(StagedRunDirectory{paths}, Error);  // exists now
  {
    // another process published the same run first: Publish refuses, the run is untouched
    const RunPaths other{base / "other"};
    StagedRunDirectory staged(other);
    std::filesystem::create_directories(other.root / "keep");
    try {
      staged.Publish();
      ADD_FAILURE() << "published over an existing directory";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("already exists"), std::string::npos) << e.what();
    }
    EXPECT_TRUE(std::filesystem::exists(other.root / "keep"));
  }
  std::filesystem::remove_all(base);
}

TEST(RunDirectory, LockIsExclusiveUntilReleased) {
  const RunPaths paths{std::filesystem::temp_directory_path() / "srl-run-lock-test"};
  std::filesystem::create_directories(paths.root);
  {
    RunLock first(paths);
    try {
      RunLock second(paths);
      FAIL() << "a second lock was granted";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("is in use by another safe-rl-bench process"), std::string::npos);
    }
  }
  EXPECT_NO_THROW(RunLock again(paths));
  std::filesystem::remove_all(paths.root);
}

}  // namespace
}  // namespace srl::host
