// The offset between a device's own clock and the host's, estimated from when its data
// arrive: receive time = device time + offset + transport delay, with a delay that is never
// negative and often close to its minimum. The least-delayed sample of a recent window
// therefore gives the offset to within the smallest delay (tens of microseconds over UDP or a
// pseudo terminal, about a millisecond over USB serial), without the jitter of any single
// receive time. Two windows are kept, the current one and the one before, so that the
// estimate follows a slow drift between the clocks (tens of ppm for crystals) and never jumps
// by more than the minimum delay changes between windows.
#pragma once

#include <cstdint>

namespace galio {

class ReceiveOffset {
 public:
  // `window_s` [s] of receive time per window; > 0.
  explicit ReceiveOffset(double window_s = 2.0);

  // One datum stamped `device_s` by the device and received at `receive_s` (host clock).
  void Add(double device_s, double receive_s);

  bool valid() const { return samples_ > 0; }
  // Host time minus device time [s] (valid() only): host = device + offset_s().
  double offset_s() const;
  // Receive time covered so far [s]: the estimate settles within the first window.
  double span_s() const { return samples_ > 0 ? last_receive_s_ - first_receive_s_ : 0.0; }
  uint64_t samples() const { return samples_; }

 private:
  double window_s_;
  double window_start_s_ = 0;  // receive time the current window began
  double current_min_ = 0, previous_min_ = 0;
  bool have_previous_ = false;
  double first_receive_s_ = 0, last_receive_s_ = 0;
  uint64_t samples_ = 0;
};

}  // namespace galio
