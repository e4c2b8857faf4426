#include "drivers/lpms/lpbus_frame.h"

#include <stdexcept>
#include <string>

#include "drivers/lpms/lpbus_bytes.h"

namespace galio {

uint16_t LpbusLrc(uint16_t sensor_id, uint16_t command, const uint8_t* data, size_t size) {
  // The three header fields as 16-bit numbers, then the data bytes, as LP-Research's library
  // computes it. SENSORS.md words it as the sum of the header's bytes: the same number while
  // id, command and length are below 256, which every frame of normal operation is.
  uint32_t sum = static_cast<uint32_t>(sensor_id) + command + static_cast<uint32_t>(size & 0xFFFF);
  for (size_t i = 0; i < size; ++i) sum += data[i];
  return static_cast<uint16_t>(sum & 0xFFFF);
}

std::vector<uint8_t> EncodeLpbusFrame(const LpbusFrame& frame) {
  if (frame.data.size() > 0xFFFF) {
    throw std::invalid_argument("LP-BUS frame data of " + std::to_string(frame.data.size()) +
                                " bytes: the length field holds at most 65535");
  }
  std::vector<uint8_t> out;
  out.reserve(kLpbusHeaderSize + frame.data.size() + kLpbusTrailerSize);
  out.push_back(kLpbusStart);
  lpbus_bytes::PutU16(frame.sensor_id, &out);
  lpbus_bytes::PutU16(frame.command, &out);
  lpbus_bytes::PutU16(static_cast<uint16_t>(frame.data.size()), &out);
  out.insert(out.end(), frame.data.begin(), frame.data.end());
  lpbus_bytes::PutU16(
      LpbusLrc(frame.sensor_id, frame.command, frame.data.data(), frame.data.size()), &out);
  out.push_back(0x0D);
  out.push_back(0x0A);
  return out;
}

std::string LpbusCommandName(uint16_t command) {
  switch (command) {
    case kLpbusReplyAck:
      return "REPLY_ACK";
    case kLpbusReplyNack:
      return "REPLY_NACK";
    case kLpbusGetConfig:
      return "GET_CONFIG";
    case kLpbusGetStatus:
      return "GET_STATUS";
    case kLpbusGotoCommandMode:
      return "GOTO_COMMAND_MODE";
    case kLpbusGotoStreamMode:
      return "GOTO_STREAM_MODE";
    case kLpbusGetSensorData:
      return "GET_SENSOR_DATA";
    case kLpbusSetTransmitData:
      return "SET_TRANSMIT_DATA";
    case kLpbusSetStreamFreq:
      return "SET_STREAM_FREQ";
    case kLpbusSetTimestamp:
      return "SET_TIMESTAMP";
    case kLpbusSetDataMode:
      return "SET_LPBUS_DATA_MODE";
    case kLpbusSetUartBaudrate:
      return "SET_UART_BAUDRATE";
    default:
      return "command " + std::to_string(command);
  }
}

}  // namespace galio
