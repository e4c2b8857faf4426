// Splits the byte stream of a u-blox receiver, NMEA 0183 sentences and UBX binary frames
// interleaved as the receiver sends them, into whole checked messages.
//
//   NMEA: '$' printable ASCII '*' two hex digits CR LF; checksum XOR of the bytes between '$'
//         and '*' (a bare LF ending is accepted, as log files are sometimes converted).
//   UBX:  0xB5 0x62, class, id, uint16 length (little-endian), payload, CK_A CK_B: 8-bit
//         Fletcher over class..payload (u-blox M8 protocol description, "UBX Checksum").
//
// Anything else is skipped and counted: bytes between messages, sentences cut short by the
// next '$' or a non-ASCII byte, wrong checksums, overlong lines and length fields. A UBX frame
// that fails its checksum is rescanned from the byte after its sync character, so a frame cut
// short (its declared length running into the next messages) does not take those with it.
// Feed arbitrary chunks; every complete message comes out once, whatever the chunking.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <string>
#include <vector>

namespace galio {

struct GnssFrame {
  enum class Kind { kNmea, kUbx };
  Kind kind = Kind::kNmea;
  std::string nmea;              // "$...*hh", without CR LF (kNmea)
  uint8_t ubx_class = 0;         // (kUbx)
  uint8_t ubx_id = 0;            // (kUbx)
  std::vector<uint8_t> payload;  // (kUbx)
};

struct GnssFramerConfig {
  // NMEA 0183 allows 82 characters; u-blox proprietary PUBX sentences run longer.
  size_t max_nmea_length = 256;  // [bytes] from '$' to the last checksum digit
  // Large enough for NAV-SAT with every channel (8 + 12 x 255) and RXM-RAWX (16 + 32 x 255).
  size_t max_ubx_payload = 8192;  // [bytes]
};

// What the framer passed on and what it skipped, per kind.
struct GnssFramerCounters {
  uint64_t nmea_sentences = 0;     // delivered
  uint64_t ubx_frames = 0;         // delivered
  uint64_t garbage_bytes = 0;      // outside any message
  uint64_t nmea_bad_checksum = 0;  // checksum present but wrong
  uint64_t nmea_malformed = 0;     // line without "*hh" before its end
  uint64_t nmea_truncated = 0;     // cut short by '$', a non-ASCII byte or the end of stream
  uint64_t nmea_overlong = 0;      // longer than max_nmea_length
  uint64_t ubx_bad_checksum = 0;   // includes frames cut short and followed by other data
  uint64_t ubx_overlong = 0;       // length field above max_ubx_payload
  uint64_t ubx_truncated = 0;      // cut short by the end of the stream

  uint64_t skipped() const {
    return nmea_bad_checksum + nmea_malformed + nmea_truncated + nmea_overlong + ubx_bad_checksum +
           ubx_overlong + ubx_truncated;
  }
};

class GnssFramer {
 public:
  explicit GnssFramer(const GnssFramerConfig& config = {}) : config_(config) {}

  // Appends every message completed by these bytes to `out`.
  void Feed(const uint8_t* data, size_t size, std::vector<GnssFrame>* out);
  void Feed(const std::string& bytes, std::vector<GnssFrame>* out) {
    Feed(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size(), out);
  }
  // End of stream: a message still open is counted as truncated (bytes after a cut UBX header
  // are rescanned first, they may hold whole sentences).
  void Finish(std::vector<GnssFrame>* out);

  const GnssFramerCounters& counters() const { return counters_; }

 private:
  enum class State { kIdle, kNmea, kSkipLine, kUbxSync2, kUbxBody };

  void Step(uint8_t byte, std::vector<GnssFrame>* out);
  void StepIdle(uint8_t byte);
  void StepNmea(uint8_t byte, std::vector<GnssFrame>* out);
  void StepUbx(uint8_t byte, std::vector<GnssFrame>* out);
  void EndNmeaLine(std::vector<GnssFrame>* out);
  // Drops the open UBX frame and queues its bytes after the first sync character to be
  // scanned again (a queue rather than recursion, so hostile input cannot grow the stack).
  void RescanUbx();
  void DrainRescan(std::vector<GnssFrame>* out);

  GnssFramerConfig config_;
  GnssFramerCounters counters_;
  State state_ = State::kIdle;
  std::vector<uint8_t> buffer_;  // the open message, from its first byte
  size_t ubx_length_ = 0;        // payload length of the open UBX frame
  std::deque<uint8_t> rescan_;   // bytes of a rejected UBX frame, to be scanned again
};

}  // namespace galio
