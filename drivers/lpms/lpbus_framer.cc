#include "drivers/lpms/lpbus_framer.h"

#include "drivers/lpms/lpbus_bytes.h"

namespace galio {

void LpbusFramer::Feed(const uint8_t* data, size_t size, std::vector<LpbusFrame>* out) {
  for (size_t i = 0; i < size; ++i) {
    Step(data[i], out);
    DrainRescan(out);
  }
}

void LpbusFramer::Finish(std::vector<LpbusFrame>* out) {
  // Each round drops one open candidate, so this ends: the rescanned bytes are fewer.
  while (!buffer_.empty()) {
    ++counters_.truncated;
    Rescan();
    DrainRescan(out);
  }
}

void LpbusFramer::DrainRescan(std::vector<LpbusFrame>* out) {
  while (!rescan_.empty()) {
    const uint8_t byte = rescan_.front();
    rescan_.pop_front();
    Step(byte, out);
  }
}

void LpbusFramer::Step(uint8_t byte, std::vector<LpbusFrame>* out) {
  if (buffer_.empty()) {
    if (byte == kLpbusStart) {
      buffer_.push_back(byte);
    } else {
      ++counters_.garbage_bytes;
    }
    return;
  }
  buffer_.push_back(byte);
  if (buffer_.size() == kLpbusHeaderSize) {
    data_length_ = lpbus_bytes::U16(&buffer_[5]);
    if (data_length_ > config_.max_data_length) {
      ++counters_.overlong;
      Rescan();
    }
    return;
  }
  if (buffer_.size() == kLpbusHeaderSize + data_length_ + kLpbusTrailerSize) CheckFrame(out);
}

void LpbusFramer::CheckFrame(std::vector<LpbusFrame>* out) {
  const size_t n = buffer_.size();
  if (buffer_[n - 2] != 0x0D || buffer_[n - 1] != 0x0A) {
    ++counters_.bad_length;
    Rescan();
    return;
  }
  LpbusFrame frame;
  frame.sensor_id = lpbus_bytes::U16(&buffer_[1]);
  frame.command = lpbus_bytes::U16(&buffer_[3]);
  const uint8_t* data = buffer_.data() + kLpbusHeaderSize;
  if (LpbusLrc(frame.sensor_id, frame.command, data, data_length_) !=
      lpbus_bytes::U16(&buffer_[n - 4])) {
    ++counters_.bad_lrc;
    Rescan();
    return;
  }
  frame.data.assign(data, data + data_length_);
  ++counters_.frames;
  out->push_back(std::move(frame));
  buffer_.clear();
}

void LpbusFramer::Rescan() {
  // The candidate's start byte is garbage; everything after it is looked at again, ahead of
  // bytes still waiting from an earlier rescan (those came later in the stream).
  ++counters_.garbage_bytes;
  rescan_.insert(rescan_.begin(), buffer_.begin() + 1, buffer_.end());
  buffer_.clear();
}

}  // namespace galio
