// Little-endian reads and writes of LP-BUS fields (every LP-BUS number is little-endian).
#pragma once

#include <cstdint>
#include <cstring>
#include <vector>

namespace galio {
namespace lpbus_bytes {

inline uint16_t U16(const uint8_t* p) { return static_cast<uint16_t>(p[0] | (p[1] << 8)); }
inline int16_t I16(const uint8_t* p) { return static_cast<int16_t>(U16(p)); }
inline uint32_t U32(const uint8_t* p) {
  return static_cast<uint32_t>(p[0]) | (static_cast<uint32_t>(p[1]) << 8) |
         (static_cast<uint32_t>(p[2]) << 16) | (static_cast<uint32_t>(p[3]) << 24);
}
inline float F32(const uint8_t* p) {
  const uint32_t bits = U32(p);
  float f;
  std::memcpy(&f, &bits, sizeof(f));
  return f;
}

inline void PutU16(uint16_t v, std::vector<uint8_t>* out) {
  out->push_back(static_cast<uint8_t>(v & 0xFF));
  out->push_back(static_cast<uint8_t>(v >> 8));
}
inline void PutI16(int16_t v, std::vector<uint8_t>* out) { PutU16(static_cast<uint16_t>(v), out); }
inline void PutU32(uint32_t v, std::vector<uint8_t>* out) {
  for (int i = 0; i < 4; ++i) out->push_back(static_cast<uint8_t>((v >> (8 * i)) & 0xFF));
}
inline void PutF32(float f, std::vector<uint8_t>* out) {
  uint32_t bits;
  std::memcpy(&bits, &f, sizeof(bits));
  PutU32(bits, out);
}

}  // namespace lpbus_bytes
}  // namespace galio
