#include "evogait/run/servo_emulate.hpp"

#include <gtest/gtest.h>
#include <poll.h>
#include <unistd.h>

#include <thread>
#include <vector>

#include "../test_util.hpp"
#include "evogait/run/servo_play.hpp"
#include "evogait/servo/dynamixel2.hpp"
#include "evogait/servo/ssc32.hpp"

namespace evogait {
namespace {

// What a player sends through the pseudo-terminal arrives, command by command, and drives the
// robot: every group move is applied, none refused.
TEST(ServoEmulateTest, GroupMovesFromTheSerialLineDriveTheRobot) {
  const auto robot = Robot::Load("brat");
  ServoEmulator emulator(robot, "ssc32");
  int sent = 0;
  std::thread player([&] {
    SerialPort port(emulator.port(), 115200);
    for (int k = 0; k < 25; ++k) {
      const int us = 1500 + (k % 2 == 0 ? 100 : -100);
      const std::string move =
          ssc32::GroupMove({{0, us}, {1, 1500}, {2, 1500}, {16, us}, {17, 1500}, {18, 1500}}, 20);
      port.Write({reinterpret_cast<const uint8_t*>(move.data()), move.size()});
      ++sent;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  });
  const EmulateReport r = emulator.Run(1.0);
  player.join();
  EXPECT_EQ(r.commands, sent);
  EXPECT_EQ(r.bad, 0);
  EXPECT_FALSE(r.fell);
  EXPECT_NEAR(r.seconds, 1.0, 0.05);
}

// A Dynamixel ping to one of the robot's IDs is answered with a status packet, as an MX-28 at
// firmware 2.0 answers it.
TEST(ServoEmulateTest, DynamixelPingsAreAnswered) {
  const auto robot = Robot::Load("darwin");
  ServoEmulator emulator(robot, "dynamixel2");
  std::vector<dynamixel2::ParsedPacket> got;
  std::thread player([&] {
    SerialPort port(emulator.port(), 1000000);
    port.Write(dynamixel2::Packet(13, dynamixel2::kPing, {}));
    dynamixel2::Parser parser;
    pollfd p{port.fd(), POLLIN, 0};
    uint8_t buf[64];
    while (got.empty() && ::poll(&p, 1, 2000) > 0) {
      const ssize_t n = ::read(port.fd(), buf, sizeof buf);
      if (n <= 0) break;
      for (auto& packet : parser.Feed(std::span<const uint8_t>(buf, static_cast<size_t>(n)))) {
        got.push_back(packet);
      }
    }
  });
  const EmulateReport r = emulator.Run(0.5);
  player.join();
  EXPECT_EQ(r.answered, 1);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].id, 13);
  EXPECT_EQ(got[0].instruction, dynamixel2::kStatus);
  EXPECT_EQ(got[0].params, (std::vector<uint8_t>{0, 30, 0, 41}));
}

// Sends `packet` and waits (up to 2 s) for the status packet it is answered with.
dynamixel2::ParsedPacket Ask(SerialPort& port, const std::vector<uint8_t>& packet) {
  port.Write(packet);
  dynamixel2::Parser parser;
  pollfd p{port.fd(), POLLIN, 0};
  uint8_t buf[64];
  while (::poll(&p, 1, 2000) > 0) {
    const ssize_t n = ::read(port.fd(), buf, sizeof buf);
    if (n <= 0) break;
    auto got = parser.Feed(std::span<const uint8_t>(buf, static_cast<size_t>(n)));
    if (!got.empty()) return got[0];
  }
  return {};
}

int32_t PresentPosition(SerialPort& port, uint8_t id) {
  const dynamixel2::ParsedPacket status =
      Ask(port, dynamixel2::Packet(id, dynamixel2::kRead, std::vector<uint8_t>{132, 0, 4, 0}));
  if (status.params.size() != 5 || status.params[0] != 0) return -1;
  return status.params[1] | (status.params[2] << 8) | (status.params[3] << 16) |
         (status.params[4] << 24);
}

// The emulated servos keep their control tables: Present Position reads back where the
// simulated joint is, a Write of Profile Velocity slows the servo's way to its goal, and a
// servo without a profile gets there at its own speed.
TEST(ServoEmulateTest, DynamixelServosFollowTheirProfileAndReportTheirPosition) {
  const auto robot = Robot::Load("darwin");
  ServoEmulator emulator(robot, "dynamixel2");
  int32_t pan0 = -1, tilt0 = -1, pan = -1, tilt = -1;
  double elapsed = 0;  // s from the goal to the read, however slowly a loaded machine runs
  dynamixel2::ParsedPacket wrote;
  std::thread player([&] {
    SerialPort port(emulator.port(), 1000000);
    pan0 = PresentPosition(port, 19);
    tilt0 = PresentPosition(port, 20);
    // Profile Velocity 10 (2.29 rev/min, 0.24 rad/s) for the pan servo only.
    wrote = Ask(port, dynamixel2::Packet(19, dynamixel2::kWrite,
                                         std::vector<uint8_t>{112, 0, 10, 0, 0, 0}));
    const auto sent = std::chrono::steady_clock::now();
    port.Write(dynamixel2::SyncWriteGoalPosition({{19, pan0 + 200}, {20, tilt0 + 200}}));
    std::this_thread::sleep_for(std::chrono::milliseconds(400));
    pan = PresentPosition(port, 19);
    elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - sent).count();
    tilt = PresentPosition(port, 20);
  });
  const EmulateReport r = emulator.Run(3.0);
  player.join();
  EXPECT_EQ(r.commands, 1);
  EXPECT_EQ(r.bad, 0);
  ASSERT_EQ(wrote.params, std::vector<uint8_t>{0});  // no error
  ASSERT_GE(pan0, 0);
  ASSERT_GE(tilt0, 0);
  // 0.24 rad/s is 156 ticks a second.
  EXPECT_GT(pan - pan0, 5);
  EXPECT_LT(pan - pan0, 156 * elapsed + 10);
  // 200 ticks (0.31 rad) at the MX-28's own speed: there, to the servo's tracking error.
  EXPECT_GT(tilt - tilt0, 150);
}

// A packet cut off mid-way (a player that died) is given up after the servo's timeout and
// counted; the next packet is answered.
TEST(ServoEmulateTest, AHalfPacketIsDroppedAfterTheTimeout) {
  const auto robot = Robot::Load("darwin");
  ServoEmulator emulator(robot, "dynamixel2");
  dynamixel2::ParsedPacket answer;
  std::thread player([&] {
    SerialPort port(emulator.port(), 1000000);
    const std::vector<uint8_t> goal = dynamixel2::SyncWriteGoalPosition({{19, 2048}});
    port.Write(std::span(goal).first(9));
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    answer = Ask(port, dynamixel2::Packet(19, dynamixel2::kPing, {}));
  });
  const EmulateReport r = emulator.Run(0.8);
  player.join();
  EXPECT_EQ(r.bad, 1);
  EXPECT_EQ(r.commands, 0);
  EXPECT_EQ(answer.id, 19);
  EXPECT_EQ(answer.instruction, dynamixel2::kStatus);
}

// Lateness is measured against the player's schedule, not between arrivals: a constant offset
// is no lateness, one late command is late by its delay, and a slow clock drifts.
TEST(ServoEmulateTest, LatenessIsAgainstTheSchedule) {
  std::vector<double> on_time, one_late, drifting;
  for (int k = 0; k < 3000; ++k) {
    on_time.push_back(0.5 + k * 0.02);
    one_late.push_back(0.5 + k * 0.02 + (k == 1000 ? 0.003 : 0));
    drifting.push_back(0.5 + k * 0.02 * 1.001);
  }
  EXPECT_NEAR(LatenessAgainstSchedule(on_time, 0.02).max_ms, 0, 1e-9);
  const ScheduleLateness late = LatenessAgainstSchedule(one_late, 0.02);
  EXPECT_NEAR(late.max_ms, 3, 1e-9);
  EXPECT_NEAR(late.p99_ms, 0, 1e-9);
  // 1 ms per second slow: 60 ms a minute, late by 60 ms at the end of the minute.
  const ScheduleLateness drift = LatenessAgainstSchedule(drifting, 0.02);
  EXPECT_NEAR(drift.drift_ms_per_min, 60, 1e-6);
  EXPECT_NEAR(drift.max_ms, 59.98, 1e-6);
}

TEST(ServoEmulateTest, AProtocolTheRobotCannotTakeIsNamed) {
  EXPECT_EQ(test::ErrorOf([] { ServoEmulator(Robot::Load("darwin"), "ssc32"); }),
            "servo emulate: robot 'darwin' (dynamixel2) cannot be driven with ssc32; ssc32 needs "
            "an ssc32 or pwm [hardware] map, dynamixel2 a dynamixel2 one");
}

}  // namespace
}  // namespace evogait
