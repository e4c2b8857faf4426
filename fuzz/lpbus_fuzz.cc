// The LPMS-ME1 input path: LpbusFramer -> replies and data packets -> ImuSample, as the log
// reader and the serial source run it, plus the data packet codec alone. Beyond crashes, leaks
// and hangs it checks that chunking does not matter (the input fed whole and in pieces the
// input chooses gives the same samples and counters) and that a data packet the decoder
// accepts re-encodes to the same bytes.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "drivers/lpms/lpbus_bytes.h"
#include "drivers/lpms/lpbus_frame.h"
#include "drivers/lpms/lpms_data.h"
#include "drivers/lpms/lpms_stream_decoder.h"

namespace {

bool Same(const galio::ImuSample& a, const galio::ImuSample& b) {
  return a.t == b.t && a.gyro == b.gyro && a.accel == b.accel;
}

void CheckChunking(const uint8_t* data, size_t size, unsigned chunk_seed,
                   const galio::LpmsDecoderConfig& config) {
  galio::LpmsStreamDecoder whole(config);
  std::vector<galio::ImuSample> a;
  std::vector<galio::LpmsReply> ra;
  whole.Feed(data, size, &a, &ra);
  whole.Finish(&a, &ra);

  galio::LpmsStreamDecoder pieces(config);
  std::vector<galio::ImuSample> b;
  std::vector<galio::LpmsReply> rb;
  unsigned step = chunk_seed;
  for (size_t at = 0; at < size;) {
    step = step * 1103515245u + 12345u;
    const size_t n = std::min<size_t>(size - at, 1 + (step >> 16) % (1 + chunk_seed % 64));
    pieces.Feed(data + at, n, &b, &rb);
    at += n;
  }
  pieces.Finish(&b, &rb);

  bool same = a.size() == b.size() && ra.size() == rb.size() &&
              whole.counters().Summary() == pieces.counters().Summary();
  for (size_t i = 0; same && i < a.size(); ++i) same = Same(a[i], b[i]);
  if (!same) {
    std::fprintf(stderr, "chunking changed the result:\n%s%zu samples\n%s%zu samples\n",
                 whole.counters().Summary().c_str(), a.size(), pieces.counters().Summary().c_str(),
                 b.size());
    std::abort();
  }
  // Samples come out in strictly increasing time, finite.
  for (size_t i = 0; i < a.size(); ++i) {
    if ((i > 0 && !(a[i].t > a[i - 1].t)) || !a[i].gyro.allFinite() || !a[i].accel.allFinite()) {
      std::fprintf(stderr, "sample %zu out of order or not finite\n", i);
      std::abort();
    }
  }
}

void CheckPacketCodec(const uint8_t* data, size_t size) {
  if (size < 4) return;
  galio::LpmsOutputFormat format;
  const uint32_t reg = galio::lpbus_bytes::U32(data);
  format.fields = reg & galio::kLpmsAllFields;
  format.int16 = (reg & galio::kLpmsRegister16Bit) != 0;
  data += 4;
  size -= 4;
  // Mostly a payload of exactly the right size, so the field decoding is reached.
  if (size > format.PacketSize()) size = format.PacketSize();
  galio::LpmsPacket packet;
  if (!galio::DecodeLpmsPacket(data, size, format, &packet)) return;
  if (!format.int16) {
    // NaN payloads need not survive float -> double -> float; every finite value does.
    for (size_t at = 4; at + 4 <= size; at += 4) {
      if (!std::isfinite(galio::lpbus_bytes::F32(data + at))) return;
    }
  }
  const std::vector<uint8_t> again = galio::EncodeLpmsPacket(packet, format);
  if (again != std::vector<uint8_t>(data, data + size)) {
    std::fprintf(stderr, "packet of %s did not re-encode to its bytes\n",
                 format.Describe().c_str());
    std::abort();
  }
}

// Frames with the right LRC are rare in random bytes: this builds a stream of valid frames
// (commands the decoder acts on, payloads of any size) and raw garbage from the input.
std::vector<uint8_t> FramesFrom(const uint8_t* data, size_t size) {
  static const uint16_t kCommands[] = {galio::kLpbusReplyAck,      galio::kLpbusReplyNack,
                                       galio::kLpbusGetConfig,     galio::kLpbusGetSensorData,
                                       galio::kLpbusGetSensorData, galio::kLpbusGetSensorData,
                                       galio::kLpbusGetStatus,     galio::kLpbusSetStreamFreq};
  std::vector<uint8_t> out;
  size_t at = 0;
  while (at + 2 <= size) {
    const uint8_t kind = data[at];
    const size_t n = std::min<size_t>(data[at + 1] % 128, size - at - 2);
    at += 2;
    if (kind < 0x30) {
      out.insert(out.end(), data + at, data + at + n);  // garbage, as a wrong baud rate gives
    } else {
      galio::LpbusFrame frame;
      frame.sensor_id = (kind & 0x80) ? kind : 1;
      frame.command = kCommands[kind & 7];
      frame.data.assign(data + at, data + at + n);
      const std::vector<uint8_t> bytes = galio::EncodeLpbusFrame(frame);
      // Sometimes cut short, as a frame at the start of a capture is.
      const size_t keep = (kind & 0x40) && (kind & 0x08) ? bytes.size() / 2 : bytes.size();
      out.insert(out.end(), bytes.begin(), bytes.begin() + keep);
    }
    at += n;
  }
  return out;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 2) return 0;
  const unsigned chunk_seed = data[0];
  const uint8_t mode = data[1];
  data += 2;
  size -= 2;
  if (mode & 0x80) {
    CheckPacketCodec(data, size);
    return 0;
  }
  // The decoder's starting format varies too: the stream's config replies may change it.
  galio::LpmsDecoderConfig config;
  config.format.int16 = mode & 1;
  if (mode & 2) config.format.fields |= galio::kLpmsQuaternion;
  if (mode & 4) config.format.fields = galio::kLpmsAllFields;
  if (mode & 8) config.sensor_id = 1;
  config.framer.max_data_length = (mode & 16) ? 64 : 512;
  if (mode & 0x40) {
    const std::vector<uint8_t> stream = FramesFrom(data, size);
    CheckChunking(stream.data(), stream.size(), chunk_seed, config);
  } else {
    CheckChunking(data, size, chunk_seed, config);
  }
  return 0;
}
