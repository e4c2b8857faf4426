// Writes revolutions as a VLP-16 capture: each scan encoded into data packets
// (vlp16_encoder.h), each packet framed as the sensor broadcasts it (192.168.1.201:2368 to
// 255.255.255.255:2368) and stamped with the time the sensor would send it, just after its last
// firing. `galio simulate --pcap` writes its `lidar.pcap` with it.
#pragma once

#include <string>

#include "drivers/velodyne/udp_pcap_writer.h"
#include "drivers/velodyne/vlp16_encoder.h"

namespace galio {

class Vlp16PcapRecorder {
 public:
  // `unix_time_of_t0_s`: unix time of dataset time 0; it also sets the encoder's
  // time_offset_s (its seconds past the top of the hour), overriding the config's. Throws
  // std::runtime_error naming the file when it cannot be created, ConfigError for a bad config.
  Vlp16PcapRecorder(const std::string& path, const Vlp16EncoderConfig& config,
                    double unix_time_of_t0_s);

  // Scans must come in time order.
  void AddScan(const LidarScan& scan);
  // Flushes and closes; throws std::runtime_error when the file was not written completely.
  void Close();

  const Vlp16EncodeStats& stats() const { return stats_; }
  uint64_t packets() const { return packets_; }

 private:
  static Vlp16EncoderConfig WithOffset(Vlp16EncoderConfig config, double unix_time_of_t0_s);

  Vlp16Encoder encoder_;
  UdpPcapWriter writer_;
  double unix_time_of_t0_s_;
  Vlp16EncodeStats stats_;
  uint64_t packets_ = 0;
};

}  // namespace galio
