#include "drivers/lpms/lpms_commands.h"

#include <stdexcept>

#include "drivers/lpms/lpbus_bytes.h"

namespace galio {
namespace {

std::vector<uint8_t> Frame(uint16_t sensor_id, uint16_t command) {
  LpbusFrame f;
  f.sensor_id = sensor_id;
  f.command = command;
  return EncodeLpbusFrame(f);
}

std::vector<uint8_t> FrameU32(uint16_t sensor_id, uint16_t command, uint32_t value) {
  LpbusFrame f;
  f.sensor_id = sensor_id;
  f.command = command;
  lpbus_bytes::PutU32(value, &f.data);
  return EncodeLpbusFrame(f);
}

}  // namespace

std::vector<uint8_t> LpmsGotoCommandMode(uint16_t sensor_id) {
  return Frame(sensor_id, kLpbusGotoCommandMode);
}

std::vector<uint8_t> LpmsGotoStreamMode(uint16_t sensor_id) {
  return Frame(sensor_id, kLpbusGotoStreamMode);
}

std::vector<uint8_t> LpmsGetConfig(uint16_t sensor_id) { return Frame(sensor_id, kLpbusGetConfig); }

std::vector<uint8_t> LpmsSetStreamFrequency(int hz, uint16_t sensor_id) {
  if (LpmsRateCode(hz) < 0) {
    throw std::invalid_argument("LPMS-ME1 stream rate " + std::to_string(hz) +
                                " Hz: the device offers 5, 10, 25, 50, 100, 200 or 400 Hz");
  }
  return FrameU32(sensor_id, kLpbusSetStreamFreq, static_cast<uint32_t>(hz));
}

std::vector<uint8_t> LpmsSetTransmitData(uint32_t fields, uint16_t sensor_id) {
  if ((fields & ~kLpmsAllFields) != 0) {
    throw std::invalid_argument("LPMS-ME1 output fields: bits " +
                                std::to_string(fields & ~kLpmsAllFields) +
                                " are not output fields");
  }
  return FrameU32(sensor_id, kLpbusSetTransmitData, fields);
}

std::vector<uint8_t> LpmsSetDataMode(bool int16, uint16_t sensor_id) {
  return FrameU32(sensor_id, kLpbusSetDataMode, int16 ? 1u : 0u);
}

std::vector<uint8_t> LpmsSetTimestamp(uint32_t ticks, uint16_t sensor_id) {
  return FrameU32(sensor_id, kLpbusSetTimestamp, ticks);
}

LpmsReply ClassifyLpmsReply(const LpbusFrame& frame) {
  LpmsReply r;
  switch (frame.command) {
    case kLpbusReplyAck:
      r.kind = LpmsReply::Kind::kAck;
      break;
    case kLpbusReplyNack:
      r.kind = LpmsReply::Kind::kNack;
      break;
    case kLpbusGetSensorData:
      r.kind = LpmsReply::Kind::kData;
      break;
    case kLpbusGetConfig:
      if (frame.data.size() == 4) {
        r.kind = LpmsReply::Kind::kConfig;
        r.register_value = lpbus_bytes::U32(frame.data.data());
        r.config = DecodeLpmsConfigRegister(r.register_value);
      }
      break;
    default:
      break;
  }
  return r;
}

std::vector<uint8_t> LpmsAckFrame(uint16_t sensor_id) { return Frame(sensor_id, kLpbusReplyAck); }

std::vector<uint8_t> LpmsNackFrame(uint16_t sensor_id) { return Frame(sensor_id, kLpbusReplyNack); }

std::vector<uint8_t> LpmsConfigReplyFrame(uint32_t register_value, uint16_t sensor_id) {
  return FrameU32(sensor_id, kLpbusGetConfig, register_value);
}

}  // namespace galio
