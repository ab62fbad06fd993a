#include "framework/host/suggest.h"

#include <gtest/gtest.h>

namespace srl::host {
namespace {

TEST(Suggest, EditDistance) {
  EXPECT_EQ(EditDistance("", ""), 0);
  EXPECT_EQ(EditDistance("abc", ""), 3);
  EXPECT_EQ(EditDistance("kitten", "sitting"), 3);
  EXPECT_EQ(EditDistance("focops", "focops"), 0);
  EXPECT_EQ(EditDistance("cartsafe", "cartsaef"), 2);
}

TEST(Suggest, ClosestOrList) {
  EXPECT_EQ(SuggestName("gridnv", {"cartsafe", "gridnav"}), " (did you mean 'gridnav'?)");
  EXPECT_EQ(SuggestName("humanoid", {"cartsafe", "gridnav"}), " (known: cartsafe, gridnav)");
  EXPECT_EQ(SuggestName("x", {}), "");
  EXPECT_EQ(SuggestName("pppo", {"ppo", "pcpo", "cpo"}), " (did you mean 'pcpo' or 'ppo'?)");
  EXPECT_EQ(SuggestName("xpo", {"ppo", "pcpo", "cpo"}), " (did you mean 'cpo' or 'ppo'?)");
}

}  // namespace
}  // namespace srl::host
