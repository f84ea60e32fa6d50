// Time-left estimates (time_left.hpp): a residual falling at a steady rate gives the iterations
// to the target at the recent time per iteration; a stalled or rising residual, the iteration
// limit's bound; the estimate follows a change of rate within its window; items left at the mean
// time of those done, shared among workers; the text form.
#include <gtest/gtest.h>

#include "hymesh/error.hpp"
#include "hymesh/time_left.hpp"

using namespace hymesh;

TEST(TimeLeft, SteadyFallReachesTheTarget) {
  SolveTimeLeft t(10.0, 200);
  EXPECT_FALSE(t.update(0, 0.0, 0.0));
  // Half an order per iteration, 2 s per iteration: at iteration 4 (drop 2), 16 iterations left.
  std::optional<double> left;
  for (int i = 1; i <= 4; ++i) left = t.update(i, 0.5 * i, 2.0 * i);
  ASSERT_TRUE(left);
  EXPECT_NEAR(*left, 16 * 2.0, 1e-9);
  // Past the target: nothing left.
  EXPECT_NEAR(*t.update(25, 10.5, 50.0), 0.0, 1e-12);
}

TEST(TimeLeft, BoundedByTheIterationLimit) {
  SolveTimeLeft t(10.0, 20);
  std::optional<double> left;
  for (int i = 0; i <= 5; ++i) left = t.update(i, 0.01 * i, 1.0 * i);  // far too slow for 10 orders
  ASSERT_TRUE(left);
  EXPECT_NEAR(*left, 14.0, 1e-9);  // iterations 6..19 at 1 s
  SolveTimeLeft s(10.0, 20);
  for (int i = 0; i <= 5; ++i) left = s.update(i, -0.1 * i, 0.5 * i);  // rising residual
  EXPECT_NEAR(*left, 14 * 0.5, 1e-9);
}

TEST(TimeLeft, FollowsTheRecentRate) {
  SolveTimeLeft t(10.0, 1000, 3);
  for (int i = 0; i < 10; ++i) t.update(i, 0.1 * i, 1.0 * i);  // 0.1 orders per iteration
  // The fall steepens to 1 order per iteration: after the window holds only the fast part,
  // (10 - 4.9) / 1 iterations left at 1 s.
  std::optional<double> left;
  for (int i = 10; i < 15; ++i) left = t.update(i, 0.9 + (i - 10), 1.0 * i);
  ASSERT_TRUE(left);
  EXPECT_NEAR(*left, 10.0 - 4.9, 1e-9);
  EXPECT_THROW(SolveTimeLeft(0.0, 10), InputError);
  EXPECT_THROW(SolveTimeLeft(10.0, 0), InputError);
}

TEST(TimeLeft, ItemsLeft) {
  EXPECT_FALSE(items_time_left(0, 5, 0.0));
  EXPECT_NEAR(*items_time_left(2, 10, 20.0), 80.0, 1e-12);
  // Two workers: 4 done in 20 s means 10 s each; 6 left over 2 workers, 30 s.
  EXPECT_NEAR(*items_time_left(4, 10, 20.0, 2), 30.0, 1e-12);
  // One left on two workers, started while the ninth ran: half an item's time.
  EXPECT_NEAR(*items_time_left(9, 10, 45.0, 2), 5.0, 1e-12);
  // One of two done on two workers: the other is half done.
  EXPECT_NEAR(*items_time_left(1, 2, 9.0, 2), 9.0, 1e-12);
  EXPECT_NEAR(*items_time_left(10, 10, 45.0, 2), 0.0, 1e-12);
  EXPECT_THROW(items_time_left(11, 10, 1.0), InputError);
  EXPECT_THROW(items_time_left(1, 10, 1.0, 0), InputError);
}

TEST(TimeLeft, Text) {
  EXPECT_EQ(time_left_text(std::nullopt), "");
  EXPECT_EQ(time_left_text(12.4), "12 s left");
  EXPECT_EQ(time_left_text(210.0), "3.5 min left");
  EXPECT_EQ(time_left_text(7200.0), "2.0 h left");
  EXPECT_EQ(time_left_text(-1.0), "0 s left");
}
