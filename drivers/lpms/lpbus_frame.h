// LP-BUS, the serial protocol of LP-Research IMUs such as the LPMS-ME1 (SENSORS.md):
//
//   0x3A | sensor id u16 | command u16 | data length n u16 | n data bytes | LRC u16 | 0x0D 0x0A
//
// all little-endian; the LRC is the sum of the sensor id, command and length (as numbers) and
// of every data byte, kept to 16 bits. Checked against LP-Research's LpmsB2 library (same
// firmware family) and SENSORS.md's example: go to command mode is
// 3A 01 00 06 00 00 00 07 00 0D 0A. SENSORS.md sums the header's bytes instead of its numbers;
// the two agree whenever id, command and length are below 256 (every frame in normal use).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace galio {

// Command numbers. The device answers a command with a frame of the same number carrying data
// (GET_CONFIG, GET_SENSOR_DATA, ...) or with REPLY_ACK / REPLY_NACK; streamed data packets
// carry GET_SENSOR_DATA. From SENSORS.md; SET_TRANSMIT_DATA (10) and SET_LPBUS_DATA_MODE (75)
// from LP-Research's LpmsB2 library, and 10 also from an LPMS-ME1 driver on mbed.
constexpr uint16_t kLpbusReplyAck = 0;
constexpr uint16_t kLpbusReplyNack = 1;
constexpr uint16_t kLpbusGetConfig = 4;
constexpr uint16_t kLpbusGetStatus = 5;
constexpr uint16_t kLpbusGotoCommandMode = 6;
constexpr uint16_t kLpbusGotoStreamMode = 7;
constexpr uint16_t kLpbusGetSensorData = 9;
constexpr uint16_t kLpbusSetTransmitData = 10;
constexpr uint16_t kLpbusSetStreamFreq = 11;
constexpr uint16_t kLpbusSetTimestamp = 66;
constexpr uint16_t kLpbusSetDataMode = 75;
constexpr uint16_t kLpbusSetUartBaudrate = 84;

constexpr uint8_t kLpbusStart = 0x3A;
constexpr size_t kLpbusHeaderSize = 7;   // start, sensor id, command, length
constexpr size_t kLpbusTrailerSize = 4;  // LRC, CR, LF

struct LpbusFrame {
  uint16_t sensor_id = 1;  // the device's id (default 1)
  uint16_t command = 0;
  std::vector<uint8_t> data;
};

// Sum of the sensor id, command and length and of the data bytes, modulo 2^16.
uint16_t LpbusLrc(uint16_t sensor_id, uint16_t command, const uint8_t* data, size_t size);

// The whole frame, start byte to LF. Throws std::invalid_argument when the data are longer
// than a uint16 length can say.
std::vector<uint8_t> EncodeLpbusFrame(const LpbusFrame& frame);

// Name of a command number ("GOTO_COMMAND_MODE"), or "command N" for others, for messages.
std::string LpbusCommandName(uint16_t command);

}  // namespace galio
