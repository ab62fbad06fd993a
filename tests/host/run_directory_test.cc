#include "framework/host/run_directory.h"

#include <gtest/gtest.h>

#include "framework/host/error.h"

namespace srl::host {
namespace {

TEST(RunDirectory, CreationRefusesAnExistingDirectory) {
  const RunPaths paths{std::filesystem::temp_directory_path() / "srl-run-directory-test" / "run"};
  std::filesystem::remove_all(paths.root.parent_path());
  CreateRunDirectory(paths);
  EXPECT_TRUE(std::filesystem::is_directory(paths.checkpoint_dir()));
  EXPECT_THROW(CreateRunDirectory(paths), Error);
  std::filesystem::remove_all(paths.root.parent_path());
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
