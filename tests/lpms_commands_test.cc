// LPMS-ME1 commands: the bytes sent match the documented frame layout byte for byte (the
// go-to-command-mode example of SENSORS.md, and hand-computed LRCs for the others); bad
// settings are refused before anything is sent; replies are told apart.
#include "drivers/lpms/lpms_commands.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

namespace galio {
namespace {

using Bytes = std::vector<uint8_t>;

TEST(LpmsCommands, ModeChangesAreTheDocumentedBytes) {
  EXPECT_EQ(LpmsGotoCommandMode(),
            (Bytes{0x3A, 0x01, 0x00, 0x06, 0x00, 0x00, 0x00, 0x07, 0x00, 0x0D, 0x0A}));
  // Command 7, LRC 1 + 7 = 8.
  EXPECT_EQ(LpmsGotoStreamMode(),
            (Bytes{0x3A, 0x01, 0x00, 0x07, 0x00, 0x00, 0x00, 0x08, 0x00, 0x0D, 0x0A}));
  // Command 4, LRC 5.
  EXPECT_EQ(LpmsGetConfig(),
            (Bytes{0x3A, 0x01, 0x00, 0x04, 0x00, 0x00, 0x00, 0x05, 0x00, 0x0D, 0x0A}));
  // Another sensor id: 2 + 6 = 8.
  EXPECT_EQ(LpmsGotoCommandMode(2),
            (Bytes{0x3A, 0x02, 0x00, 0x06, 0x00, 0x00, 0x00, 0x08, 0x00, 0x0D, 0x0A}));
}

TEST(LpmsCommands, SettingsCarryAUint32) {
  // SET_STREAM_FREQ (11) 400 Hz = 0x190: LRC 1 + 11 + 4 + 0x90 + 0x01 = 0xA1.
  EXPECT_EQ(LpmsSetStreamFrequency(400), (Bytes{0x3A, 0x01, 0x00, 0x0B, 0x00, 0x04, 0x00, 0x90,
                                                0x01, 0x00, 0x00, 0xA1, 0x00, 0x0D, 0x0A}));
  // SET_TRANSMIT_DATA (10) with the Euler angles alone (bit 17): data 00 00 02 00, LRC 0x11,
  // the frame an LPMS-ME1 driver on mbed sends for the same setting.
  EXPECT_EQ(LpmsSetTransmitData(kLpmsEuler), (Bytes{0x3A, 0x01, 0x00, 0x0A, 0x00, 0x04, 0x00, 0x00,
                                                    0x00, 0x02, 0x00, 0x11, 0x00, 0x0D, 0x0A}));
  // Gyro + accel: bits 11 and 12 = 0x1800; LRC 1 + 10 + 4 + 0x18 = 0x27.
  EXPECT_EQ(LpmsSetTransmitData(kLpmsGyro | kLpmsAccel),
            (Bytes{0x3A, 0x01, 0x00, 0x0A, 0x00, 0x04, 0x00, 0x00, 0x18, 0x00, 0x00, 0x27, 0x00,
                   0x0D, 0x0A}));
  // SET_LPBUS_DATA_MODE (75 = 0x4B) 1 = int16: LRC 1 + 75 + 4 + 1 = 81.
  EXPECT_EQ(LpmsSetDataMode(true), (Bytes{0x3A, 0x01, 0x00, 0x4B, 0x00, 0x04, 0x00, 0x01, 0x00,
                                          0x00, 0x00, 0x51, 0x00, 0x0D, 0x0A}));
  EXPECT_EQ(LpmsSetDataMode(false)[7], 0x00);
  // SET_TIMESTAMP (66 = 0x42) 0x01020304: LRC 1 + 66 + 4 + 10 = 81.
  EXPECT_EQ(LpmsSetTimestamp(0x01020304), (Bytes{0x3A, 0x01, 0x00, 0x42, 0x00, 0x04, 0x00, 0x04,
                                                 0x03, 0x02, 0x01, 0x51, 0x00, 0x0D, 0x0A}));
}

TEST(LpmsCommands, BadSettingsAreRefusedWithTheReason) {
  try {
    LpmsSetStreamFrequency(300);
    FAIL() << "300 Hz accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("300 Hz"), std::string::npos) << e.what();
  }
  for (int hz : LpmsStreamRates()) EXPECT_NO_THROW(LpmsSetStreamFrequency(hz));
  EXPECT_THROW(LpmsSetTransmitData(kLpmsGyro | kLpmsRegister16Bit), std::invalid_argument);
  EXPECT_THROW(LpmsSetTransmitData(1u << 30), std::invalid_argument);
}

TEST(LpmsCommands, RepliesAreToldApart) {
  LpbusFrame ack;
  ack.command = kLpbusReplyAck;
  EXPECT_EQ(ClassifyLpmsReply(ack).kind, LpmsReply::Kind::kAck);
  LpbusFrame nack;
  nack.command = kLpbusReplyNack;
  EXPECT_EQ(ClassifyLpmsReply(nack).kind, LpmsReply::Kind::kNack);
  LpbusFrame data;
  data.command = kLpbusGetSensorData;
  EXPECT_EQ(ClassifyLpmsReply(data).kind, LpmsReply::Kind::kData);
  LpbusFrame config;
  config.command = kLpbusGetConfig;
  config.data = {0x05, 0x18, 0x44, 0x00};  // 200 Hz (code 5), gyro, accel, quaternion, int16
  const LpmsReply r = ClassifyLpmsReply(config);
  ASSERT_EQ(r.kind, LpmsReply::Kind::kConfig);
  EXPECT_EQ(r.register_value, 0x00441805u);
  EXPECT_EQ(r.config.stream_hz, 200);
  EXPECT_TRUE(r.config.format.int16);
  EXPECT_EQ(r.config.format.fields, kLpmsGyro | kLpmsAccel | kLpmsQuaternion);
  config.data.pop_back();  // a GET_CONFIG of the wrong size is not a register
  EXPECT_EQ(ClassifyLpmsReply(config).kind, LpmsReply::Kind::kOther);
  LpbusFrame status;
  status.command = kLpbusGetStatus;
  EXPECT_EQ(ClassifyLpmsReply(status).kind, LpmsReply::Kind::kOther);

  // The device's replies as the encoder writes them.
  EXPECT_EQ(LpmsAckFrame(),
            (Bytes{0x3A, 0x01, 0x00, 0x00, 0x00, 0x00, 0x00, 0x01, 0x00, 0x0D, 0x0A}));
  EXPECT_EQ(LpmsNackFrame(),
            (Bytes{0x3A, 0x01, 0x00, 0x01, 0x00, 0x00, 0x00, 0x02, 0x00, 0x0D, 0x0A}));
}

}  // namespace
}  // namespace galio
