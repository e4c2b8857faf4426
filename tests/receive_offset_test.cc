// ReceiveOffset: the least-delayed sample gives the clock offset; the estimate follows a drift
// between the clocks and ignores the delays' jitter.
#include "drivers/clock/receive_offset.h"

#include <gtest/gtest.h>

#include <random>

namespace galio {
namespace {

TEST(ReceiveOffset, MinimumDelayOfJitteredArrivals) {
  // Device clock 1000 s behind the host; delays 0.2 ms plus exponential jitter (mean 2 ms).
  std::mt19937 rng(3);
  std::exponential_distribution<double> jitter(1.0 / 0.002);
  ReceiveOffset offset(2.0);
  EXPECT_FALSE(offset.valid());
  for (int i = 0; i < 4000; ++i) {  // 10 s at 400 Hz
    const double device = 0.0025 * i;
    offset.Add(device, device + 1000.0 + 0.0002 + jitter(rng));
  }
  ASSERT_TRUE(offset.valid());
  // 800 samples per window: the smallest jitter is below 2 ms / 800 * a few.
  EXPECT_NEAR(offset.offset_s(), 1000.0002, 2e-5);
  EXPECT_GE(offset.offset_s(), 1000.0002);  // never earlier than the true minimum delay
  EXPECT_NEAR(offset.span_s(), 10.0, 0.05);
}

TEST(ReceiveOffset, FollowsADriftWithinTwoWindows) {
  // The device clock runs 100 ppm slow: the offset grows by 0.1 ms per second.
  ReceiveOffset offset(1.0);
  for (int i = 0; i <= 6000; ++i) {
    const double host = 0.005 * i;
    offset.Add(host * (1 - 1e-4), host);
  }
  // The oldest sample of the last two windows (at most 2 s old) sets the estimate.
  const double now_offset = 30.0 * 1e-4;
  EXPECT_LE(offset.offset_s(), now_offset);
  EXPECT_GE(offset.offset_s(), now_offset - 2.0 * 1e-4 - 1e-9);
}

TEST(ReceiveOffset, OneLateSampleDoesNotMoveIt) {
  ReceiveOffset offset(2.0);
  offset.Add(0.0, 5.001);
  offset.Add(0.1, 5.101);
  offset.Add(0.2, 5.5);  // stalled for 0.3 s
  EXPECT_DOUBLE_EQ(offset.offset_s(), 5.001);
}

}  // namespace
}  // namespace galio
