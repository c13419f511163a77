#include "evogait/servo/dynamixel2.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "../test_util.hpp"

namespace evogait::dynamixel2 {
namespace {

using Bytes = std::vector<uint8_t>;

TEST(Dynamixel2Test, CrcIsCrc16Buypass) {
  const std::string check = "123456789";
  EXPECT_EQ(Crc16({reinterpret_cast<const uint8_t*>(check.data()), check.size()}), 0xFEE8);
  EXPECT_EQ(Crc16({}), 0);
}

// The e-Manual's Ping to ID 1.
TEST(Dynamixel2Test, PingPacketIsTheManuals) {
  EXPECT_EQ(Packet(1, kPing, {}),
            (Bytes{0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x03, 0x00, 0x01, 0x19, 0x4E}));
}

TEST(Dynamixel2Test, SyncWriteOfGoalPositionIsLaidOutByTheProtocol) {
  const Bytes p = SyncWriteGoalPosition({{1, 2048}, {2, 0x12345678}});
  // Header, broadcast ID, length 3 + 4 + 2 * 5 = 17, Sync Write, address 116 and size 4
  // (little-endian), then ID and position per servo, then the CRC.
  const Bytes body = {0xFF, 0xFF, 0xFD, 0x00, 0xFE, 0x11, 0x00, 0x83, 0x74, 0x00, 0x04,
                      0x00, 0x01, 0x00, 0x08, 0x00, 0x00, 0x02, 0x78, 0x56, 0x34, 0x12};
  ASSERT_EQ(p.size(), body.size() + 2);
  EXPECT_EQ(Bytes(p.begin(), p.end() - 2), body);
  const uint16_t crc = Crc16(body);
  EXPECT_EQ(p[p.size() - 2], crc & 0xFF);
  EXPECT_EQ(p[p.size() - 1], crc >> 8);
}

TEST(Dynamixel2Test, FfFfFdInTheParametersIsStuffed) {
  // A position of 0xFDFFFF00 puts FF FF FD into the payload: an FD follows it, and the length
  // counts it.
  const Bytes p = SyncWriteGoalPosition({{3, static_cast<int32_t>(0xFDFFFF00)}});
  const Bytes body = {0xFF, 0xFF, 0xFD, 0x00, 0xFE, 0x0D, 0x00, 0x83, 0x74,
                      0x00, 0x04, 0x00, 0x03, 0x00, 0xFF, 0xFF, 0xFD, 0xFD};
  EXPECT_EQ(Bytes(p.begin(), p.end() - 2), body);
  // Two markers in a row, and an FD of data right after one.
  const Bytes params = {0xFF, 0xFF, 0xFD, 0xFD, 0xFF, 0xFF, 0xFD};
  const Bytes q = Packet(5, kWrite, params);
  EXPECT_EQ(Bytes(q.begin() + 8, q.end() - 2),
            (Bytes{0xFF, 0xFF, 0xFD, 0xFD, 0xFD, 0xFF, 0xFF, 0xFD, 0xFD}));
  Parser parser;
  const std::vector<ParsedPacket> back = parser.Feed(q);
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].id, 5);
  EXPECT_EQ(back[0].instruction, kWrite);
  EXPECT_EQ(back[0].params, params);
}

TEST(Dynamixel2Test, TheParserResynchronizesAndRefusesBadCrcs) {
  const Bytes a = SyncWriteGoalPosition({{1, 100}, {2, -5}});
  const Bytes b = StatusPacket(7, 0, Bytes{0x10, 0x20});
  Bytes stream = {0x00, 0xFF, 0x12};  // noise
  stream.insert(stream.end(), a.begin(), a.end());
  Bytes damaged = b;
  damaged[9] ^= 0x01;
  stream.insert(stream.end(), damaged.begin(), damaged.end());
  stream.insert(stream.end(), b.begin(), b.end());
  // Byte by byte: packets complete across pieces.
  Parser parser;
  std::vector<ParsedPacket> got;
  for (const uint8_t byte : stream) {
    for (ParsedPacket& p : parser.Feed(Bytes{byte})) got.push_back(std::move(p));
  }
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(GoalPositions(got[0]), (std::vector<std::pair<uint8_t, int32_t>>{{1, 100}, {2, -5}}));
  EXPECT_EQ(got[1].instruction, kStatus);
  EXPECT_EQ(got[1].params, (Bytes{0x00, 0x10, 0x20}));
  EXPECT_EQ(parser.crc_errors(), 1);
}

// Found by tests/fuzz/dynamixel2_fuzz.cpp: the bytes of a packet already read are not read
// again, even where its CRC (FF FF) and what follows (FD 00 ...) would look like a header.
TEST(Dynamixel2Test, APacketsLastBytesNeverStartAnother) {
  Bytes packet;
  for (int v = 0; v < 65536; ++v) {
    packet = Packet(1, kWrite, Bytes{static_cast<uint8_t>(v), static_cast<uint8_t>(v >> 8)});
    if (packet[packet.size() - 2] == 0xFF && packet.back() == 0xFF) break;
  }
  ASSERT_EQ(packet.back(), 0xFF);
  const Bytes rest = {0xFD, 0x00, 0x01, 0x03, 0x00, 0x01, 0x19, 0x4E};  // a ping after FF FF
  Parser pieces;
  EXPECT_EQ(pieces.Feed(packet).size(), 1u);
  EXPECT_TRUE(pieces.Feed(rest).empty());
  Bytes whole = packet;
  whole.insert(whole.end(), rest.begin(), rest.end());
  EXPECT_EQ(Parser().Feed(whole).size(), 1u);
}

// The ROBOTIS e-Manual's Protocol 2.0 examples for ID 1: Read of Present Position (132, 4
// bytes) = 166 and Write of 512 to Goal Position (116, 4 bytes), the instruction packets and
// the status packets the servo answers with, byte for byte.
TEST(Dynamixel2Test, AServoAnswersReadAndWriteAsTheManualShows) {
  const Bytes read = Packet(1, kRead, Bytes{0x84, 0x00, 0x04, 0x00});
  EXPECT_EQ(read, (Bytes{0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x07, 0x00, 0x02, 0x84, 0x00, 0x04, 0x00,
                         0x1D, 0x15}));
  ServoTable servo(1);
  servo.Set(kPresentPosition, 4, 166);
  const std::vector<ParsedPacket> in = Parser().Feed(read);
  ASSERT_EQ(in.size(), 1u);
  EXPECT_EQ(servo.Handle(in[0]), (Bytes{0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x08, 0x00, 0x55, 0x00, 0xA6,
                                        0x00, 0x00, 0x00, 0x8C, 0xC0}));

  const Bytes write = Packet(1, kWrite, Bytes{0x74, 0x00, 0x00, 0x02, 0x00, 0x00});
  EXPECT_EQ(write, (Bytes{0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x09, 0x00, 0x03, 0x74, 0x00, 0x00, 0x02,
                          0x00, 0x00, 0xCA, 0x89}));
  bool wrote = false;
  EXPECT_EQ(servo.Handle(Parser().Feed(write).at(0), &wrote),
            (Bytes{0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x04, 0x00, 0x55, 0x00, 0xA1, 0x0C}));
  EXPECT_TRUE(wrote);
  EXPECT_EQ(servo.Get(kGoalPosition, 4), 512u);
  // The manual's ping answer layout (model number, firmware), here as an MX-28 at 2.0.
  EXPECT_EQ(servo.Handle(ParsedPacket{1, kPing, {}}), StatusPacket(1, 0, Bytes{30, 0, 41}));
}

// Another servo's packets are not answered; a Sync Write is applied to the servos it names and
// never answered; a read past the table, a write to a measured address and an unknown
// instruction are answered with the protocol's error.
TEST(Dynamixel2Test, AServoAnswersOnlyForItselfWithTheProtocolsErrors) {
  ServoTable servo(3);
  EXPECT_TRUE(servo.Handle(ParsedPacket{4, kPing, {}}).empty());
  bool wrote = false;
  const Bytes sync = SyncWrite(kProfileVelocity, 4, {{2, 10}, {3, 77}});
  EXPECT_TRUE(servo.Handle(Parser().Feed(sync).at(0), &wrote).empty());
  EXPECT_TRUE(wrote);
  EXPECT_EQ(servo.Get(kProfileVelocity, 4), 77u);
  EXPECT_EQ(servo.Handle(ParsedPacket{3, kRead, {140, 0, 10, 0}}),
            StatusPacket(3, kAccessError, Bytes{}));
  EXPECT_EQ(servo.Handle(ParsedPacket{3, kWrite, {132, 0, 1, 0, 0, 0}}, &wrote),
            StatusPacket(3, kAccessError, Bytes{}));
  EXPECT_FALSE(wrote);
  EXPECT_EQ(servo.Handle(ParsedPacket{3, kRead, {132, 0}}),
            StatusPacket(3, kDataLengthError, Bytes{}));
  EXPECT_EQ(servo.Handle(ParsedPacket{3, 0x42, {}}), StatusPacket(3, kInstructionError, Bytes{}));
  // A broadcast write changes every servo and is answered by none.
  EXPECT_TRUE(servo.Handle(ParsedPacket{kBroadcastId, kWrite, {64, 0, 0}}).empty());
  EXPECT_EQ(servo.Get(kTorqueEnable, 1), 0u);
}

// The rest of a packet that never comes is given up (the servo's packet timeout), counted, and
// the next packet is read.
TEST(Dynamixel2Test, APendingPacketCanBeDropped) {
  Parser parser;
  const Bytes ping = Packet(1, kPing, {});
  EXPECT_TRUE(parser.Feed(std::span(ping).first(6)).empty());
  EXPECT_EQ(parser.pending(), 6u);
  parser.DropPending();
  EXPECT_EQ(parser.pending(), 0u);
  EXPECT_EQ(parser.bad_packets(), 1);
  EXPECT_EQ(parser.Feed(ping).size(), 1u);
}

TEST(Dynamixel2Test, BadArgumentsAreNamed) {
  EXPECT_EQ(test::ErrorOf([] { SyncWriteGoalPosition({}); }),
            "dynamixel2: a Sync Write needs a servo");
  EXPECT_EQ(test::ErrorOf([] {
              SyncWriteGoalPosition({{253, 0}});
            }),
            "dynamixel2: a servo's ID must be in [0, 252], got 253");
  EXPECT_EQ(test::ErrorOf([] {
              SyncWriteGoalPosition({{1, 0}, {1, 5}});
            }),
            "dynamixel2: ID 1 given twice");
  EXPECT_EQ(test::ErrorOf([] { Packet(255, kPing, {}); }),
            "dynamixel2: ID must be in [0, 254], got 255");
  EXPECT_EQ(test::ErrorOf([] {
              GoalPositions(ParsedPacket{1, kPing, {}});
            }),
            "dynamixel2: not a Sync Write of Goal Position (116, 4 bytes)");
}

}  // namespace
}  // namespace evogait::dynamixel2
