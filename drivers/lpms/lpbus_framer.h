// Splits the byte stream of an LP-BUS device into whole checked frames (layout in
// lpbus_frame.h). The start byte 0x3A is common inside float data, so a frame is accepted only
// when its length field, CR LF and LRC all agree; a candidate that fails any of them is
// rescanned from the byte after its start, so that a frame cut short (its declared length
// running into the next frames) does not take those with it. Every byte outside an accepted
// frame is skipped and counted by why. Feed arbitrary chunks; every complete frame comes out
// once, whatever the chunking, and no input makes the framer hold more than one maximal frame.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <vector>

#include "drivers/lpms/lpbus_frame.h"

namespace galio {

struct LpbusFramerConfig {
  // LPMS-ME1 data packets are at most 4 + 6 x 12 + 16 + 4 x 4 = 108 bytes; replies with
  // data (configuration, calibration matrices, names) are shorter.
  size_t max_data_length = 512;  // [bytes] larger length fields are taken for garbage
};

// What the framer passed on and what it skipped, per kind.
struct LpbusFramerCounters {
  uint64_t frames = 0;         // delivered
  uint64_t garbage_bytes = 0;  // bytes outside any frame (each start of a rejected one too)
  uint64_t overlong = 0;       // length field above max_data_length
  uint64_t bad_length = 0;     // no CR LF where the length field says the frame ends
  uint64_t bad_lrc = 0;        // CR LF in place, checksum wrong
  uint64_t truncated = 0;      // cut short by the end of the stream

  uint64_t rejected() const { return overlong + bad_length + bad_lrc + truncated; }
};

class LpbusFramer {
 public:
  explicit LpbusFramer(const LpbusFramerConfig& config = {}) : config_(config) {}

  // Appends every frame completed by these bytes to `out`.
  void Feed(const uint8_t* data, size_t size, std::vector<LpbusFrame>* out);
  // End of stream: an open frame is counted as truncated; the bytes after its start are
  // scanned again (they may hold whole frames).
  void Finish(std::vector<LpbusFrame>* out);

  const LpbusFramerCounters& counters() const { return counters_; }

 private:
  void Step(uint8_t byte, std::vector<LpbusFrame>* out);
  void CheckFrame(std::vector<LpbusFrame>* out);
  // Drops the open candidate and queues its bytes after the start byte to be scanned again (a
  // queue rather than recursion, so hostile input cannot grow the stack).
  void Rescan();
  void DrainRescan(std::vector<LpbusFrame>* out);

  LpbusFramerConfig config_;
  LpbusFramerCounters counters_;
  std::vector<uint8_t> buffer_;  // the open candidate from its start byte; empty: idle
  size_t data_length_ = 0;       // its length field, once the header is in
  std::deque<uint8_t> rescan_;   // bytes of a rejected candidate, to be scanned again
};

}  // namespace galio
