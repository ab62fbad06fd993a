#include "framework/host/fenced_array.h"

#include <gtest/gtest.h>

#include <cmath>
#include <csignal>

namespace srl::host {
namespace {

TEST(FencedArray, AFullWriteLeavesEveryGuardAndNoCanary) {
  FencedArray a(6, FencedArray::Fence::kWrites);
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_TRUE(a.Unwritten(i));
    a.data()[i] = static_cast<double>(i);
  }
  EXPECT_EQ(a.FirstOverwrittenGuard(), std::nullopt);
  for (size_t i = 0; i < a.size(); ++i) EXPECT_FALSE(a.Unwritten(i));
  a.Arm();
  for (size_t i = 0; i < a.size(); ++i) EXPECT_TRUE(a.Unwritten(i));
}

TEST(FencedArray, AWriteJustPastEitherEndIsFoundAtItsOffset) {
  FencedArray past(6, FencedArray::Fence::kWrites), before(6, FencedArray::Fence::kWrites);
  past.data()[7] = 0.0;
  EXPECT_EQ(past.FirstOverwrittenGuard(), 7);
  before.data()[-1] = 0.0;
  EXPECT_EQ(before.FirstOverwrittenGuard(), -1);
}

TEST(FencedArray, AnElementLeftUnwrittenKeepsTheCanary) {
  FencedArray a(4, FencedArray::Fence::kWrites);
  a.data()[0] = a.data()[1] = a.data()[3] = 1.0;
  EXPECT_FALSE(a.Unwritten(1));
  EXPECT_TRUE(a.Unwritten(2));
  // a NaN the plugin computes is not the canary
  a.data()[2] = std::nan("");
  EXPECT_FALSE(a.Unwritten(2));
}

TEST(FencedArray, AnEmptyArrayStillHasItsGuards) {
  FencedArray a(0, FencedArray::Fence::kWrites);
  EXPECT_EQ(a.FirstOverwrittenGuard(), std::nullopt);
  a.data()[0] = 1.0;
  EXPECT_EQ(a.FirstOverwrittenGuard(), 0);
}

TEST(FencedArrayDeathTest, AFarWriteAndAReadPastAReadFenceMeetTheInaccessiblePage) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  // the default action, not a sanitizer's report, ends the child
  EXPECT_EXIT(
      {
        std::signal(SIGSEGV, SIG_DFL);
        FencedArray a(6, FencedArray::Fence::kWrites);
        a.data()[6 + FencedArray::kGuardWords] = 1.0;
      },
      ::testing::KilledBySignal(SIGSEGV), "");
  EXPECT_EXIT(
      {
        std::signal(SIGSEGV, SIG_DFL);
        FencedArray a(3, FencedArray::Fence::kReads);
        volatile double x = a.data()[3];
        (void)x;
      },
      ::testing::KilledBySignal(SIGSEGV), "");
}

}  // namespace
}  // namespace srl::host
