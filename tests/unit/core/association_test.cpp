#include "headway/core/association.hpp"

#include <gtest/gtest.h>

namespace headway::core {
namespace {

TEST(Association, GreedySmallestDifferenceFirst) {
  const std::vector<double> a{1.0, 1.03, 2.0};
  const std::vector<double> b{1.012, 1.031, 2.5};
  const auto m = AssociateStamps(a, b, 0.0, 0.02);
  ASSERT_EQ(m.size(), 2u);
  using Pair = std::pair<std::size_t, std::size_t>;
  EXPECT_EQ(m[0], Pair(0, 0));
  EXPECT_EQ(m[1], Pair(1, 1));
}

TEST(Association, EachStampUsedOnceAndStrictBound) {
  const std::vector<double> a{1.0, 1.01};
  const std::vector<double> b{1.009};
  const auto m = AssociateStamps(a, b, 0.0, 0.02);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m[0].first, 1u);  // 1.01 is closer to 1.009 than 1.0 is
  // Exactly max_difference apart is not a match (associate.py uses <).
  EXPECT_TRUE(AssociateStamps({1.0}, {1.5}, 0.0, 0.5).empty());
  EXPECT_EQ(AssociateStamps({1.0}, {1.49}, 0.0, 0.5).size(), 1u);
}

TEST(Association, OffsetShiftsTheSecondList) {
  const auto m = AssociateStamps({10.0, 11.0}, {0.0, 1.0}, 10.0, 0.02);
  EXPECT_EQ(m.size(), 2u);
}

}  // namespace
}  // namespace headway::core
