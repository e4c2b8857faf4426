// Host-to-device commands of the LPMS-ME1 and the replies to them. A setting is changed in
// command mode: GOTO_COMMAND_MODE, then each SET_* (its argument a little-endian uint32), each
// answered by REPLY_ACK or REPLY_NACK, then GOTO_STREAM_MODE to resume streaming. GET_CONFIG is
// answered by a GET_CONFIG frame carrying the configuration register (lpms_data.h).
// Arguments as LP-Research's LpmsB2 library sends them: SET_STREAM_FREQ the rate in Hz,
// SET_TRANSMIT_DATA the field bits, SET_LPBUS_DATA_MODE 0 for float32 and 1 for int16,
// SET_TIMESTAMP the new counter value in ticks.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "drivers/lpms/lpbus_frame.h"
#include "drivers/lpms/lpms_data.h"

namespace galio {

// Each returns the whole frame to write to the port.
std::vector<uint8_t> LpmsGotoCommandMode(uint16_t sensor_id = 1);
std::vector<uint8_t> LpmsGotoStreamMode(uint16_t sensor_id = 1);
std::vector<uint8_t> LpmsGetConfig(uint16_t sensor_id = 1);
// Throws std::invalid_argument for a rate not in LpmsStreamRates().
std::vector<uint8_t> LpmsSetStreamFrequency(int hz, uint16_t sensor_id = 1);
// Throws std::invalid_argument for bits other than the kLpms* output fields.
std::vector<uint8_t> LpmsSetTransmitData(uint32_t fields, uint16_t sensor_id = 1);
std::vector<uint8_t> LpmsSetDataMode(bool int16, uint16_t sensor_id = 1);
std::vector<uint8_t> LpmsSetTimestamp(uint32_t ticks, uint16_t sensor_id = 1);

// What a frame from the device is.
struct LpmsReply {
  enum class Kind {
    kAck,     // REPLY_ACK: the last command was carried out
    kNack,    // REPLY_NACK: it was refused
    kConfig,  // GET_CONFIG with its 4-byte register: `config`
    kData,    // GET_SENSOR_DATA: a data packet
    kOther,   // any other command number, or a GET_CONFIG of the wrong size
  };
  Kind kind = Kind::kOther;
  LpmsConfigRegister config;    // (kConfig)
  uint32_t register_value = 0;  // (kConfig) the raw register
};

LpmsReply ClassifyLpmsReply(const LpbusFrame& frame);

// The reply as the device would send it (for the simulator and tests).
std::vector<uint8_t> LpmsAckFrame(uint16_t sensor_id = 1);
std::vector<uint8_t> LpmsNackFrame(uint16_t sensor_id = 1);
std::vector<uint8_t> LpmsConfigReplyFrame(uint32_t register_value, uint16_t sensor_id = 1);

}  // namespace galio
