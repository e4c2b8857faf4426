#include "drivers/gnss/gnss_framer.h"

namespace galio {
namespace {

constexpr uint8_t kUbxSync1 = 0xB5;
constexpr uint8_t kUbxSync2 = 0x62;
constexpr size_t kUbxHeader = 6;  // sync, sync, class, id, length (2)

int HexValue(uint8_t c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

enum class NmeaCheck { kGood, kBadChecksum, kMalformed };

// `line` is "$...*hh" without line ending.
NmeaCheck CheckNmea(const std::string& line) {
  const size_t n = line.size();
  if (n < 4 || line[n - 3] != '*') return NmeaCheck::kMalformed;
  const int hi = HexValue(line[n - 2]), lo = HexValue(line[n - 1]);
  if (hi < 0 || lo < 0) return NmeaCheck::kMalformed;
  uint8_t x = 0;
  for (size_t i = 1; i + 3 < n; ++i) x ^= static_cast<uint8_t>(line[i]);
  return x == hi * 16 + lo ? NmeaCheck::kGood : NmeaCheck::kBadChecksum;
}

}  // namespace

void GnssFramer::Feed(const uint8_t* data, size_t size, std::vector<GnssFrame>* out) {
  for (size_t i = 0; i < size; ++i) {
    Step(data[i], out);
    DrainRescan(out);
  }
}

void GnssFramer::Finish(std::vector<GnssFrame>* out) {
  while (state_ != State::kIdle) {
    switch (state_) {
      case State::kNmea: {
        // A whole sentence whose line ending was lost with the end of the file still counts.
        const std::string line(buffer_.begin(), buffer_.end());
        if (CheckNmea(line) == NmeaCheck::kGood) {
          EndNmeaLine(out);
        } else {
          ++counters_.nmea_truncated;
        }
        break;
      }
      case State::kUbxSync2:
        ++counters_.garbage_bytes;
        break;
      case State::kUbxBody:
        ++counters_.ubx_truncated;
        RescanUbx();
        break;
      case State::kIdle:
      case State::kSkipLine:
        break;
    }
    if (state_ != State::kIdle && rescan_.empty()) {
      buffer_.clear();
      state_ = State::kIdle;
    }
    DrainRescan(out);
  }
}

void GnssFramer::DrainRescan(std::vector<GnssFrame>* out) {
  while (!rescan_.empty()) {
    const uint8_t byte = rescan_.front();
    rescan_.pop_front();
    Step(byte, out);
  }
}

void GnssFramer::Step(uint8_t byte, std::vector<GnssFrame>* out) {
  switch (state_) {
    case State::kIdle:
      StepIdle(byte);
      return;
    case State::kNmea:
      StepNmea(byte, out);
      return;
    case State::kSkipLine:
      // The rest of an overlong line, already counted; a new message may start in it.
      if (byte == '\n') {
        state_ = State::kIdle;
      } else if (byte == '$' || byte == kUbxSync1) {
        state_ = State::kIdle;
        StepIdle(byte);
      }
      return;
    case State::kUbxSync2:
      if (byte == kUbxSync2) {
        buffer_.push_back(byte);
        state_ = State::kUbxBody;
      } else {
        ++counters_.garbage_bytes;  // a lone 0xB5
        buffer_.clear();
        state_ = State::kIdle;
        StepIdle(byte);
      }
      return;
    case State::kUbxBody:
      StepUbx(byte, out);
      return;
  }
}

void GnssFramer::StepIdle(uint8_t byte) {
  if (byte == '$') {
    buffer_.assign(1, byte);
    state_ = State::kNmea;
  } else if (byte == kUbxSync1) {
    buffer_.assign(1, byte);
    state_ = State::kUbxSync2;
  } else {
    ++counters_.garbage_bytes;
  }
}

void GnssFramer::StepNmea(uint8_t byte, std::vector<GnssFrame>* out) {
  if (byte == '\n') {
    EndNmeaLine(out);
    return;
  }
  if (byte == '$') {
    ++counters_.nmea_truncated;
    buffer_.assign(1, byte);
    return;
  }
  if (byte != '\r' && (byte < 0x20 || byte > 0x7E)) {
    // Not NMEA text: the sentence was cut; the byte may begin a UBX frame.
    ++counters_.nmea_truncated;
    buffer_.clear();
    state_ = State::kIdle;
    StepIdle(byte);
    return;
  }
  buffer_.push_back(byte);
  if (buffer_.size() > config_.max_nmea_length + 1) {  // + 1: the CR
    ++counters_.nmea_overlong;
    buffer_.clear();
    state_ = State::kSkipLine;
  }
}

void GnssFramer::EndNmeaLine(std::vector<GnssFrame>* out) {
  std::string line(buffer_.begin(), buffer_.end());
  buffer_.clear();
  state_ = State::kIdle;
  if (!line.empty() && line.back() == '\r') line.pop_back();
  if (line.size() > config_.max_nmea_length) {
    ++counters_.nmea_overlong;
    return;
  }
  switch (CheckNmea(line)) {
    case NmeaCheck::kMalformed:
      ++counters_.nmea_malformed;
      return;
    case NmeaCheck::kBadChecksum:
      ++counters_.nmea_bad_checksum;
      return;
    case NmeaCheck::kGood:
      break;
  }
  ++counters_.nmea_sentences;
  GnssFrame frame;
  frame.kind = GnssFrame::Kind::kNmea;
  frame.nmea = std::move(line);
  out->push_back(std::move(frame));
}

void GnssFramer::StepUbx(uint8_t byte, std::vector<GnssFrame>* out) {
  buffer_.push_back(byte);
  const size_t n = buffer_.size();
  if (n == kUbxHeader) {
    ubx_length_ = buffer_[4] | (static_cast<size_t>(buffer_[5]) << 8);
    if (ubx_length_ > config_.max_ubx_payload) {
      ++counters_.ubx_overlong;
      RescanUbx();
    }
    return;
  }
  if (n < kUbxHeader + ubx_length_ + 2) return;
  uint8_t ck_a = 0, ck_b = 0;
  for (size_t i = 2; i < kUbxHeader + ubx_length_; ++i) {
    ck_a = static_cast<uint8_t>(ck_a + buffer_[i]);
    ck_b = static_cast<uint8_t>(ck_b + ck_a);
  }
  if (ck_a != buffer_[n - 2] || ck_b != buffer_[n - 1]) {
    ++counters_.ubx_bad_checksum;
    RescanUbx();
    return;
  }
  ++counters_.ubx_frames;
  GnssFrame frame;
  frame.kind = GnssFrame::Kind::kUbx;
  frame.ubx_class = buffer_[2];
  frame.ubx_id = buffer_[3];
  frame.payload.assign(buffer_.begin() + kUbxHeader, buffer_.begin() + kUbxHeader + ubx_length_);
  out->push_back(std::move(frame));
  buffer_.clear();
  state_ = State::kIdle;
}

void GnssFramer::RescanUbx() {
  // The frame is already counted by why it failed; everything after its first sync byte is
  // looked at again, ahead of any bytes still waiting from an earlier rescan (those came
  // later in the stream).
  rescan_.insert(rescan_.begin(), buffer_.begin() + 1, buffer_.end());
  buffer_.clear();
  state_ = State::kIdle;
}

}  // namespace galio
