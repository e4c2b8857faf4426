// The VLP-16's clock on UTC. Its packets carry microseconds past the top of the hour:
//
//  - Locked: with a GPS receiver wired to the sensor, position packets report PPS "locked" and
//    carry the receiver's $GPRMC / $GNRMC. The timestamps are then on the UTC hour, and the
//    RMC's date and time say which hour: a timestamp becomes UTC by taking the value it names
//    nearest to the last RMC time (advanced by the host time since). The host clock's offset
//    to UTC follows from the data packets' receive times (receive_offset.h), for devices that
//    have no UTC of their own (the IMU).
//  - Free-running (no position packets with a lock): the timestamps count from power-on. They
//    are mapped to the host clock by the receive-time offset, and the host clock is taken as
//    UTC (an NTP-disciplined host).
//
// A data packet is sent once its last firing is done: its send time is the timestamp (first
// firing of block 0) plus 24 firing sequences, which is what the receive times are compared
// with.
#pragma once

#include <cstdint>
#include <optional>

#include "drivers/clock/receive_offset.h"
#include "drivers/velodyne/vlp16_position_packet.h"

namespace galio {

class Vlp16Clock {
 public:
  explicit Vlp16Clock(double window_s = 2.0);

  // Every data packet that parses: its timestamp [us past the hour] and receive time [unix s].
  void AddDataPacket(uint32_t timestamp_us, double receive_unix_s);
  // Every valid position packet.
  void AddPositionPacket(const Vlp16PositionPacket& packet, double receive_unix_s);

  // A locked position packet with an RMC date and time has been seen.
  bool locked() const { return locked_; }
  // Data packets have been timed (the free-running mapping needs one).
  bool has_data() const { return free_.valid(); }

  // UTC [unix s] of `sensor_s`, a time on the sensor's clock in seconds, whose value past the
  // top of the hour is what counts (the revolution assembler's clock). `near_receive_unix_s`
  // is a host time within half an hour of it, e.g. now. nullopt before any data packet.
  std::optional<double> ToUtc(double sensor_s, double near_receive_unix_s) const;
  // UTC minus host time [s]: 0 when free-running; nullopt when locked but no data packet has
  // been timed yet.
  std::optional<double> HostToUtc() const;

 private:
  // The value congruent to `seconds_past_hour` modulo an hour nearest to `near_s`.
  static double Nearest(double seconds_past_hour, double near_s);

  bool locked_ = false;
  double rmc_utc_s_ = 0;      // the last locked RMC's time [unix s]
  double rmc_receive_s_ = 0;  // when its packet arrived [host unix s]
  ReceiveOffset free_;        // host minus sensor time, the sensor clock unwrapped
  ReceiveOffset utc_;         // host minus UTC (locked)
};

}  // namespace galio
