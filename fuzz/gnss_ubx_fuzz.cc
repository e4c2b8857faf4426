// ParseUbx on arbitrary payloads of the messages it knows (NAV-PVT, NAV-DOP, NAV-TIMEGPS,
// NAV-SAT) and of others: never a crash or an out-of-bounds read; a parsed NAV-SAT holds no
// more satellites than its payload has blocks for.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <variant>
#include <vector>

#include "drivers/gnss/ubx_messages.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  // The first byte picks the message: mostly the known NAV ones, sometimes any class and id.
  static const uint8_t kIds[] = {galio::kUbxIdNavPvt, galio::kUbxIdNavDop, galio::kUbxIdNavTimeGps,
                                 galio::kUbxIdNavSat};
  uint8_t ubx_class = galio::kUbxClassNav;
  uint8_t ubx_id = kIds[data[0] & 3];
  size_t skip = 1;
  if ((data[0] & 0xF0) == 0xF0 && size >= 3) {
    ubx_class = data[1];
    ubx_id = data[2];
    skip = 3;
  }
  const std::vector<uint8_t> payload(data + skip, data + size);
  galio::UbxMessage message;
  std::string error;
  if (galio::ParseUbx(ubx_class, ubx_id, payload, &message, &error) != galio::UbxParseStatus::kOk) {
    return 0;
  }
  if (const auto* sat = std::get_if<galio::UbxNavSat>(&message)) {
    if (payload.size() < 8 || sat->satellites.size() > (payload.size() - 8) / 12) {
      std::fprintf(stderr, "NAV-SAT with %zu satellites from %zu bytes\n", sat->satellites.size(),
                   payload.size());
      std::abort();
    }
  }
  // Encoding what was parsed must frame without trouble too.
  const std::vector<uint8_t> frame = galio::EncodeUbxFrame(ubx_class, ubx_id, payload);
  if (frame.size() != payload.size() + 8) std::abort();
  return 0;
}
