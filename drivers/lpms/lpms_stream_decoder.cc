#include "drivers/lpms/lpms_stream_decoder.h"

#include <cmath>
#include <sstream>

namespace galio {

std::string LpmsDecodeCounters::Summary() const {
  const LpbusFramerCounters& f = framer;
  std::ostringstream o;
  o << "frames: " << f.frames << "; skipped " << f.garbage_bytes << " garbage bytes, " << f.bad_lrc
    << " bad LRC, " << f.bad_length << " bad length, " << f.overlong << " overlong, " << f.truncated
    << " truncated\n";
  o << "packets: " << samples << " IMU samples of " << data_packets << " data packets; "
    << wrong_size << " of the wrong size, " << without_imu << " without gyro and accel, "
    << non_finite << " not finite, " << time_not_increasing << " with time not increasing; " << acks
    << " ACK, " << nacks << " NACK, " << config_replies << " config, " << other_frames << " other, "
    << other_sensor << " of another sensor id\n";
  if (!last_error.empty()) o << "last wrong packet: " << last_error << "\n";
  return o.str();
}

LpmsStreamDecoder::LpmsStreamDecoder(const LpmsDecoderConfig& config)
    : config_(config), framer_(config.framer), format_(config.format) {}

void LpmsStreamDecoder::Feed(const uint8_t* data, size_t size, std::vector<ImuSample>* samples,
                             std::vector<LpmsReply>* replies) {
  frames_.clear();
  framer_.Feed(data, size, &frames_);
  for (const LpbusFrame& frame : frames_) Handle(frame, samples, replies);
}

void LpmsStreamDecoder::Finish(std::vector<ImuSample>* samples, std::vector<LpmsReply>* replies) {
  frames_.clear();
  framer_.Finish(&frames_);
  for (const LpbusFrame& frame : frames_) Handle(frame, samples, replies);
}

LpmsDecodeCounters LpmsStreamDecoder::counters() const {
  LpmsDecodeCounters c = counters_;
  c.framer = framer_.counters();
  return c;
}

void LpmsStreamDecoder::Handle(const LpbusFrame& frame, std::vector<ImuSample>* samples,
                               std::vector<LpmsReply>* replies) {
  if (config_.sensor_id >= 0 && frame.sensor_id != config_.sensor_id) {
    ++counters_.other_sensor;
    return;
  }
  const LpmsReply reply = ClassifyLpmsReply(frame);
  switch (reply.kind) {
    case LpmsReply::Kind::kData:
      HandleData(frame, samples);
      return;
    case LpmsReply::Kind::kAck:
      ++counters_.acks;
      break;
    case LpmsReply::Kind::kNack:
      ++counters_.nacks;
      break;
    case LpmsReply::Kind::kConfig:
      ++counters_.config_replies;
      format_ = reply.config.format;
      stream_hz_ = reply.config.stream_hz;
      break;
    case LpmsReply::Kind::kOther:
      ++counters_.other_frames;
      break;
  }
  if (replies) replies->push_back(reply);
}

void LpmsStreamDecoder::HandleData(const LpbusFrame& frame, std::vector<ImuSample>* samples) {
  LpmsPacket packet;
  std::string error;
  if (!DecodeLpmsPacket(frame.data.data(), frame.data.size(), format_, &packet, &error)) {
    ++counters_.wrong_size;
    counters_.last_error = error;
    return;
  }
  ++counters_.data_packets;
  if (!format_.Has(kLpmsGyro) || !format_.Has(kLpmsAccel)) {
    ++counters_.without_imu;
    return;
  }
  // The counter as a 64-bit count: steps are signed differences modulo 2^32.
  if (have_time_) {
    extended_ += static_cast<int32_t>(packet.timestamp - last_raw_);
  } else {
    extended_ = packet.timestamp;
  }
  last_raw_ = packet.timestamp;
  const double t = config_.clock_offset_s + static_cast<double>(extended_) * kLpmsTickS;
  if (have_time_ && !(t > last_t_)) {
    ++counters_.time_not_increasing;
    return;
  }
  const ImuSample sample = ImuSampleFromLpms(packet, t, config_.units);
  if (!sample.gyro.allFinite() || !sample.accel.allFinite()) {
    ++counters_.non_finite;
    return;
  }
  have_time_ = true;
  last_t_ = t;
  ++counters_.samples;
  samples->push_back(sample);
}

}  // namespace galio
