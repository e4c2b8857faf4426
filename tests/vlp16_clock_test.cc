// Vlp16Clock: PPS-locked packets are UTC with the hour from the RMC; a free-running sensor is
// put on the host clock by its receive times, across the top of the hour too.
#include "drivers/clock/vlp16_clock.h"

#include <gtest/gtest.h>

#include <cmath>

#include "drivers/velodyne/vlp16_geometry.h"

namespace galio {
namespace {

constexpr double kSpan_s = 24 * Vlp16Geometry::kSequenceInterval_s;  // first to last firing
const double kUtc0 = 1780279200.0 + 3599.5;  // 2026-06-01T02:59:59.5Z, half a second to the hour

uint32_t PastHourUs(double unix_s) {
  return static_cast<uint32_t>(std::llround(std::fmod(unix_s, 3600.0) * 1e6)) % 3600000000u;
}

Vlp16PositionPacket Locked(double rmc_utc) {
  Vlp16PositionPacket p;
  p.pps = Vlp16PpsStatus::kLocked;
  p.utc = rmc_utc;
  return p;
}

TEST(Vlp16Clock, LockedTimestampsAreUtcAcrossTheHour) {
  // The host clock is 3 days and 0.25 s behind UTC; packets arrive 50 us after they are sent.
  const double host_minus_utc = -3 * 86400.0 - 0.25;
  Vlp16Clock clock;
  clock.AddPositionPacket(Locked(kUtc0 - 0.4), kUtc0 - 0.35 + host_minus_utc);
  ASSERT_TRUE(clock.locked());
  for (int k = 0; k < 1000; ++k) {  // 1.3 s of packets, through 03:00:00
    const double first_firing = kUtc0 + k * kSpan_s;
    clock.AddDataPacket(PastHourUs(first_firing), first_firing + kSpan_s + 50e-6 + host_minus_utc);
  }
  // A revolution starting after the hour, on the assembler's clock (seconds past the hour the
  // stream began in, continued: 3600.2 is 0.2 s past the next hour).
  const double now_host = kUtc0 + 1.0 + host_minus_utc;
  const std::optional<double> utc = clock.ToUtc(3600.2, now_host);
  ASSERT_TRUE(utc);
  EXPECT_NEAR(*utc, 1780279200.0 + 3600.2, 1e-6);
  EXPECT_NEAR(*clock.ToUtc(3599.7, now_host), 1780279200.0 + 3599.7, 1e-6);
  // UTC - host, to the smallest delay.
  ASSERT_TRUE(clock.HostToUtc());
  EXPECT_NEAR(*clock.HostToUtc(), -host_minus_utc - 50e-6, 1e-6);
}

TEST(Vlp16Clock, FreeRunningIsTimedByReceiveTimeAcrossTheHour) {
  // Power-on clock: 1234.5 s past its hour at host time H; no position packets.
  const double H = 1780000000.0;
  Vlp16Clock clock;
  EXPECT_FALSE(clock.ToUtc(0.0, H));
  for (int k = 0; k < 3000; ++k) {
    const double sensor = 3599.0 + k * kSpan_s;  // its hour rolls over after 1 s
    const double host = H + (sensor - 3599.0) + kSpan_s + 1e-4 * (k % 7 == 0 ? 1 : 5);
    clock.AddDataPacket(PastHourUs(sensor), host);
  }
  EXPECT_FALSE(clock.locked());
  EXPECT_DOUBLE_EQ(*clock.HostToUtc(), 0.0);
  // Sensor time 3600.5 (0.5 s into its next hour) was host H + 1.5 plus the smallest delay.
  EXPECT_NEAR(*clock.ToUtc(3600.5, H + 2.0), H + 1.5 + 1e-4, 1e-6);
}

TEST(Vlp16Clock, UnlockedPositionPacketsLeaveItFreeRunning) {
  Vlp16Clock clock;
  Vlp16PositionPacket p = Locked(kUtc0);
  p.pps = Vlp16PpsStatus::kSynchronizing;
  clock.AddPositionPacket(p, kUtc0);
  p.pps = Vlp16PpsStatus::kLocked;
  p.utc.reset();  // no RMC date: the hour is unknown
  clock.AddPositionPacket(p, kUtc0);
  EXPECT_FALSE(clock.locked());
}

}  // namespace
}  // namespace galio
