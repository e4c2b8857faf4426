#include "drivers/clock/vlp16_clock.h"

#include <cmath>

#include "drivers/velodyne/vlp16_geometry.h"

namespace galio {
namespace {

constexpr double kHour_s = 3600.0;
// 24 firing sequences of 55.296 us: a packet's last firing after its first.
constexpr double kPacketSpan_s = 24 * Vlp16Geometry::kSequenceInterval_s;

}  // namespace

Vlp16Clock::Vlp16Clock(double window_s) : free_(window_s), utc_(window_s) {}

double Vlp16Clock::Nearest(double seconds_past_hour, double near_s) {
  const double m = std::fmod(seconds_past_hour, kHour_s);
  return m + kHour_s * std::round((near_s - m) / kHour_s);
}

void Vlp16Clock::AddDataPacket(uint32_t timestamp_us, double receive_unix_s) {
  const double sent_past_hour = timestamp_us * 1e-6 + kPacketSpan_s;
  // The sensor's clock unwrapped across hours: the value nearest to what the offset so far
  // predicts (the first packet defines the branch).
  const double sensor_s =
      free_.valid() ? Nearest(sent_past_hour, receive_unix_s - free_.offset_s()) : sent_past_hour;
  free_.Add(sensor_s, receive_unix_s);
  if (locked_) {
    const double utc = Nearest(sent_past_hour, rmc_utc_s_ + (receive_unix_s - rmc_receive_s_));
    utc_.Add(utc, receive_unix_s);
  }
}

void Vlp16Clock::AddPositionPacket(const Vlp16PositionPacket& packet, double receive_unix_s) {
  if (packet.pps != Vlp16PpsStatus::kLocked || !packet.utc) return;
  locked_ = true;
  rmc_utc_s_ = *packet.utc;
  rmc_receive_s_ = receive_unix_s;
}

std::optional<double> Vlp16Clock::ToUtc(double sensor_s, double near_receive_unix_s) const {
  if (locked_) return Nearest(sensor_s, rmc_utc_s_ + (near_receive_unix_s - rmc_receive_s_));
  if (!free_.valid()) return std::nullopt;
  const double offset = free_.offset_s();
  return Nearest(sensor_s, near_receive_unix_s - offset) + offset;
}

std::optional<double> Vlp16Clock::HostToUtc() const {
  if (!locked_) return 0.0;
  if (!utc_.valid()) return std::nullopt;
  return -utc_.offset_s();
}

}  // namespace galio
