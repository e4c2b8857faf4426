#include "drivers/clock/receive_offset.h"

#include <algorithm>
#include <cassert>

namespace galio {

ReceiveOffset::ReceiveOffset(double window_s) : window_s_(window_s) {
  assert(window_s > 0 && "ReceiveOffset: the window must be positive");
}

void ReceiveOffset::Add(double device_s, double receive_s) {
  const double offset = receive_s - device_s;
  if (samples_ == 0) {
    window_start_s_ = first_receive_s_ = receive_s;
    current_min_ = offset;
  } else if (receive_s - window_start_s_ >= window_s_) {
    previous_min_ = current_min_;
    have_previous_ = true;
    window_start_s_ = receive_s;
    current_min_ = offset;
  } else {
    current_min_ = std::min(current_min_, offset);
  }
  last_receive_s_ = std::max(last_receive_s_, receive_s);
  ++samples_;
}

double ReceiveOffset::offset_s() const {
  return have_previous_ ? std::min(current_min_, previous_min_) : current_min_;
}

}  // namespace galio
