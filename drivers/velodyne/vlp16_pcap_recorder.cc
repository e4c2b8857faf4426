#include "drivers/velodyne/vlp16_pcap_recorder.h"

#include <cmath>

namespace galio {
namespace {

constexpr uint32_t kSensorIp = 0xC0A801C9;  // 192.168.1.201, the VLP-16's factory address
constexpr uint32_t kBroadcastIp = 0xFFFFFFFF;
constexpr uint16_t kDataPort = 2368;

}  // namespace

Vlp16EncoderConfig Vlp16PcapRecorder::WithOffset(Vlp16EncoderConfig config,
                                                 double unix_time_of_t0_s) {
  config.time_offset_s = std::fmod(unix_time_of_t0_s, 3600.0);
  return config;
}

Vlp16PcapRecorder::Vlp16PcapRecorder(const std::string& path, const Vlp16EncoderConfig& config,
                                     double unix_time_of_t0_s)
    : encoder_(WithOffset(config, unix_time_of_t0_s)),
      writer_(path),
      unix_time_of_t0_s_(unix_time_of_t0_s) {}

void Vlp16PcapRecorder::AddScan(const LidarScan& scan) {
  for (const Vlp16EncodedPacket& e : encoder_.Encode(scan, &stats_)) {
    const std::vector<uint8_t> bytes = SerializeVlp16DataPacket(e.packet);
    const double sent = unix_time_of_t0_s_ + e.t_s + Vlp16Encoder::PacketDuration_s();
    writer_.Write(sent, kSensorIp, kDataPort, kBroadcastIp, kDataPort, bytes.data(), bytes.size());
    ++packets_;
  }
}

void Vlp16PcapRecorder::Close() { writer_.Close(); }

}  // namespace galio
