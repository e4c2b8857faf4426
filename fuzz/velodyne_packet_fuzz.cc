// The VLP-16 data and position packet parsers, the decoder and the revolution assembler on
// arbitrary bytes. The input is cut into 1206-byte packets; bits of the first byte choose
// whether the rest is padded to whole packets and given its block flags, so that most inputs
// get past the size and flag checks. Whatever is accepted must decode to what the decoder
// promises: finite points, azimuths within 0..360, rings 0..15, times within the packet, bytes
// that serialise back unchanged, and revolutions that are not empty, not longer than
// max_revolution_s, with point times within them.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "drivers/velodyne/vlp16_data_packet.h"
#include "drivers/velodyne/vlp16_position_packet.h"
#include "drivers/velodyne/vlp16_revolution_assembler.h"

namespace {

void Check(bool ok, const char* what) {
  if (ok) return;
  std::fprintf(stderr, "broken promise: %s\n", what);
  std::abort();
}

void CheckReturns(const std::vector<galio::Vlp16Return>& returns, const galio::Vlp16DataPacket& p) {
  const double packet_s = p.sequences() * galio::Vlp16Geometry::kSequenceInterval_s;
  for (const galio::Vlp16Return& r : returns) {
    Check(std::isfinite(r.x) && std::isfinite(r.y) && std::isfinite(r.z), "a finite point");
    Check(r.azimuth_deg >= 0 && r.azimuth_deg < 360, "an azimuth within 0..360");
    Check(r.ring < 16 && r.laser < 16, "a ring and laser below 16");
    Check(r.time_s >= 0 && r.time_s < packet_s, "a time within the packet");
    Check(r.distance_m > 0 && r.distance_m < 131.1, "a distance of the 2-byte field");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const bool fit = data[0] & 1;
  std::vector<uint8_t> bytes(data + 1, data + size);
  if (fit) {
    const size_t packets = 1 + bytes.size() / galio::kVlp16DataPacketSize;
    bytes.resize(packets * galio::kVlp16DataPacketSize, 0);
  }
  if (data[0] & 2) {
    // Block flags in place, so that the fuzzer spends its time on azimuths, timestamps and the
    // assembler rather than on finding FF EE twelve times.
    for (size_t b = 0; b + 1 < bytes.size(); b += 100) {
      if (b % galio::kVlp16DataPacketSize >= 1200) continue;
      bytes[b] = 0xFF;
      bytes[b + 1] = 0xEE;
    }
  }

  static const galio::Vlp16PacketDecoder decoder(galio::Vlp16DecoderConfig{});
  galio::Vlp16RevolutionAssembler assembler(galio::Vlp16AssemblerConfig{});
  std::vector<galio::LidarScan> revolutions;
  std::vector<galio::Vlp16Return> returns;
  for (size_t offset = 0; offset < bytes.size(); offset += galio::kVlp16DataPacketSize) {
    const size_t n = std::min(galio::kVlp16DataPacketSize, bytes.size() - offset);
    const uint8_t* packet_bytes = bytes.data() + offset;
    galio::Vlp16DataPacket packet;
    if (galio::ParseVlp16DataPacket(packet_bytes, n, &packet)) {
      returns.clear();
      decoder.Decode(packet, std::nullopt, &returns);
      CheckReturns(returns, packet);
      returns.clear();
      decoder.Decode(packet, static_cast<uint16_t>(packet_bytes[0] * 141 % 36000), &returns);
      CheckReturns(returns, packet);
      Check(galio::SerializeVlp16DataPacket(packet) ==
                std::vector<uint8_t>(packet_bytes, packet_bytes + n),
            "serialising a parsed packet gives its bytes back");
    }
    assembler.AddDataPacket(packet_bytes, n, &revolutions);
    galio::Vlp16PositionPacket position;
    const size_t position_size = std::min(n, galio::kVlp16PositionPacketSize);
    if (galio::ParseVlp16PositionPacket(packet_bytes, position_size, &position)) {
      Check(position.nmea.size() <= 128, "a sentence of at most 128 bytes");
    }
  }
  assembler.Finish(&revolutions);
  for (const galio::LidarScan& scan : revolutions) {
    Check(!scan.points.empty(), "no empty revolution");
    Check(scan.t_end >= scan.t_start, "t_end after t_start");
    Check(scan.t_end - scan.t_start < 0.5 + 1e-3, "no revolution longer than max_revolution_s");
    for (const galio::LidarPoint& p : scan.points) {
      // float times: 24 bits of the revolution's span.
      const double span = scan.t_end - scan.t_start;
      Check(p.time >= 0 && p.time <= span * (1 + 1e-6) + 1e-6, "times within the scan");
    }
  }
  return 0;
}
