// LP-BUS framing: the documented frame bytes, the LRC, and a framer that survives whatever a
// serial line delivers: garbage between frames (including the start byte 0x3A, common inside
// float data), any chunking, frames cut short, wrong checksums and wrong length fields, each
// counted by kind, with every intact frame delivered once.
#include "drivers/lpms/lpbus_framer.h"

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "drivers/lpms/lpbus_frame.h"

namespace galio {
namespace {

using Bytes = std::vector<uint8_t>;

// A frame put together by hand, independent of EncodeLpbusFrame.
Bytes HandFrame(uint16_t id, uint16_t command, const Bytes& data) {
  Bytes b;
  b.push_back(0x3A);
  for (unsigned v : {unsigned{id}, unsigned{command}, static_cast<unsigned>(data.size())}) {
    b.push_back(static_cast<uint8_t>(v));
    b.push_back(static_cast<uint8_t>(v >> 8));
  }
  unsigned lrc = id + command + static_cast<unsigned>(data.size());
  for (uint8_t d : data) {
    b.push_back(d);
    lrc += d;
  }
  b.push_back(static_cast<uint8_t>(lrc));
  b.push_back(static_cast<uint8_t>(lrc >> 8));
  b.push_back(0x0D);
  b.push_back(0x0A);
  return b;
}

void Append(Bytes* a, const Bytes& b) { a->insert(a->end(), b.begin(), b.end()); }

TEST(LpbusFrame, GotoCommandModeIsTheDocumentedBytes) {
  // SENSORS.md: go to command mode is 3A 01 00 06 00 00 00 07 00 0D 0A.
  const Bytes expected = {0x3A, 0x01, 0x00, 0x06, 0x00, 0x00, 0x00, 0x07, 0x00, 0x0D, 0x0A};
  LpbusFrame f;
  f.sensor_id = 1;
  f.command = kLpbusGotoCommandMode;
  EXPECT_EQ(EncodeLpbusFrame(f), expected);
  EXPECT_EQ(LpbusLrc(1, 6, nullptr, 0), 7);
}

TEST(LpbusFrame, EncoderMatchesHandBuiltFramesAndLrcWraps) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 50; ++trial) {
    LpbusFrame f;
    f.sensor_id = static_cast<uint16_t>(rng() % 300);
    f.command = static_cast<uint16_t>(rng() % 300);
    f.data.resize(rng() % 300);
    for (uint8_t& d : f.data) d = static_cast<uint8_t>(rng());
    EXPECT_EQ(EncodeLpbusFrame(f), HandFrame(f.sensor_id, f.command, f.data));
  }
  // 300 bytes of 0xFF sum past 2^16: the LRC keeps the low 16 bits.
  const Bytes big(300, 0xFF);
  EXPECT_EQ(LpbusLrc(1, 9, big.data(), big.size()), (1 + 9 + 300 + 300 * 255) & 0xFFFF);
  LpbusFrame huge;
  huge.data.resize(70000);
  EXPECT_THROW(EncodeLpbusFrame(huge), std::invalid_argument);
}

// A stream of `count` frames of assorted sizes and commands, with garbage between them (0x3A
// among it), and the frames in order.
struct Stream {
  Bytes bytes;
  std::vector<LpbusFrame> frames;
  size_t garbage = 0;
};

Stream MakeStream(int count, uint32_t seed) {
  std::mt19937 rng(seed);
  Stream s;
  for (int i = 0; i < count; ++i) {
    const size_t junk = rng() % 6;
    for (size_t j = 0; j < junk; ++j) {
      // Start bytes in the garbage, even one followed by a plausible header.
      s.bytes.push_back(j % 3 == 0 ? 0x3A : static_cast<uint8_t>(rng()));
    }
    s.garbage += junk;
    LpbusFrame f;
    f.sensor_id = 1;
    f.command = static_cast<uint16_t>(rng() % 12);
    f.data.resize(rng() % 60);
    for (uint8_t& d : f.data) d = rng() % 4 == 0 ? 0x3A : static_cast<uint8_t>(rng());
    Append(&s.bytes, HandFrame(f.sensor_id, f.command, f.data));
    s.frames.push_back(f);
  }
  return s;
}

void ExpectSameFrames(const std::vector<LpbusFrame>& got, const std::vector<LpbusFrame>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].sensor_id, want[i].sensor_id) << i;
    EXPECT_EQ(got[i].command, want[i].command) << i;
    EXPECT_EQ(got[i].data, want[i].data) << i;
  }
}

TEST(LpbusFramer, EveryChunkSizeGivesEveryFrameOnce) {
  const Stream s = MakeStream(40, 11);
  for (size_t chunk = 1; chunk <= s.bytes.size(); chunk += (chunk < 64 ? 1 : 97)) {
    LpbusFramer framer;
    std::vector<LpbusFrame> out;
    for (size_t at = 0; at < s.bytes.size(); at += chunk) {
      framer.Feed(s.bytes.data() + at, std::min(chunk, s.bytes.size() - at), &out);
    }
    framer.Finish(&out);
    ExpectSameFrames(out, s.frames);
    EXPECT_EQ(framer.counters().frames, s.frames.size());
    // Every garbage byte is counted as such, whatever false starts it held.
    EXPECT_EQ(framer.counters().garbage_bytes, s.garbage) << "chunk " << chunk;
  }
}

TEST(LpbusFramer, CorruptFramesAreCountedByKindAndTheirNeighboursSurvive) {
  LpbusFrame good;
  good.command = kLpbusGetSensorData;
  good.data = {1, 2, 3, 4, 5, 6, 7, 8};
  const Bytes frame = HandFrame(1, good.command, good.data);

  Bytes stream;
  Append(&stream, frame);
  Bytes bad_lrc = frame;
  bad_lrc[7 + 8] ^= 0x01;  // LRC low byte
  Append(&stream, bad_lrc);
  Append(&stream, frame);
  Bytes bad_length = frame;
  bad_length[5] = 9;  // one more than the data: CR LF not where it says
  Append(&stream, bad_length);
  Append(&stream, frame);
  Bytes cut(frame.begin(), frame.begin() + 10);  // cut short, then a whole frame follows
  Append(&stream, cut);
  Append(&stream, frame);
  Bytes overlong = frame;
  overlong[5] = 0x00;
  overlong[6] = 0x40;  // 16384 bytes
  Append(&stream, overlong);
  Append(&stream, frame);
  Append(&stream, Bytes(frame.begin(), frame.begin() + 12));  // the stream ends inside a frame

  LpbusFramer framer;
  std::vector<LpbusFrame> out;
  framer.Feed(stream.data(), stream.size(), &out);
  framer.Finish(&out);
  ASSERT_EQ(out.size(), 5u);
  for (const LpbusFrame& f : out) EXPECT_EQ(f.data, good.data);
  const LpbusFramerCounters& c = framer.counters();
  EXPECT_EQ(c.frames, 5u);
  EXPECT_EQ(c.bad_lrc, 1u);
  EXPECT_EQ(c.overlong, 1u);
  // The wrong length and the frame cut short both leave no CR LF where the length says; the
  // cut one runs into the next frame, which is rescanned and delivered.
  EXPECT_EQ(c.bad_length, 2u);
  EXPECT_EQ(c.truncated, 1u);
}

TEST(LpbusFramer, RandomGarbageNeverCrashesAndFramesAroundItSurvive) {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 200; ++trial) {
    Bytes junk(rng() % 2000);
    for (uint8_t& b : junk) b = rng() % 8 == 0 ? 0x3A : static_cast<uint8_t>(rng());
    LpbusFrame f;
    f.command = 9;
    f.data = {9, 8, 7};
    Bytes stream = HandFrame(1, 9, f.data);
    Append(&stream, junk);
    // Garbage that opened a candidate with a long length field would swallow what follows
    // until rescanned; the frame after it must still come out.
    Append(&stream, HandFrame(1, 9, f.data));
    LpbusFramer framer;
    std::vector<LpbusFrame> out;
    const size_t chunk = 1 + rng() % 50;
    for (size_t at = 0; at < stream.size(); at += chunk) {
      framer.Feed(stream.data() + at, std::min(chunk, stream.size() - at), &out);
    }
    framer.Finish(&out);
    ASSERT_GE(out.size(), 2u) << "trial " << trial;
    EXPECT_EQ(out.front().data, f.data);
    EXPECT_EQ(out.back().data, f.data);
    const LpbusFramerCounters& c = framer.counters();
    // Every byte is accounted for: inside delivered frames or skipped as garbage.
    size_t in_frames = 0;
    for (const LpbusFrame& g : out) in_frames += g.data.size() + 11;
    EXPECT_EQ(in_frames + c.garbage_bytes, stream.size()) << "trial " << trial;
  }
}

TEST(LpbusFramer, EmptyAndTinyInputsAreHarmless) {
  LpbusFramer framer;
  std::vector<LpbusFrame> out;
  framer.Feed(nullptr, 0, &out);
  framer.Finish(&out);
  const uint8_t start = 0x3A;
  framer.Feed(&start, 1, &out);
  framer.Finish(&out);
  framer.Finish(&out);
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(framer.counters().truncated, 1u);
  EXPECT_EQ(framer.counters().garbage_bytes, 1u);
}

}  // namespace
}  // namespace galio
