#include "evogait/run/servo_export.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "../test_util.hpp"
#include "evogait/core/rng.hpp"
#include "evogait/servo/dynamixel2.hpp"
#include "evogait/servo/ssc32.hpp"
#include "evogait/sim/episode.hpp"

namespace evogait {
namespace {

ResolvedRun RunOf(const std::string& robot) {
  LearnConfig c;
  c.robot = robot;
  c.budget = 12;
  c.workers = 1;
  return Resolve(c);
}

double MaxStep(const std::vector<std::vector<double>>& rows, size_t from, size_t to) {
  double step = 0;
  for (size_t r = from + 1; r < to; ++r) {
    for (size_t j = 0; j < rows[r].size(); ++j) {
      step = std::max(step, std::abs(rows[r][j] - rows[r - 1][j]));
    }
  }
  return step;
}

// The cycle loops: the second cycle starts where the first did, and the step from the last
// sample back to the first is no jump; the ramps start and end on the standing pose.
TEST(ServoExportTest, OneLoopableCycleBetweenRampsFromAndToStanding) {
  const ResolvedRun run = RunOf("quadruped");
  ServoExportOptions o;
  o.to = "pwm";
  o.cycles = 2;
  o.ramp_s = 0.5;
  const Genome genome = run.setup.space.Initial();
  const ServoSamples s = GaitSamples(run, genome, o);
  ASSERT_GT(s.cycle, 2u);
  EXPECT_NEAR(s.dt * static_cast<double>(s.cycle), s.period, 1e-12);
  EXPECT_NEAR(1 / s.dt, 50, 50.0 / static_cast<double>(s.cycle));  // the robot's rate
  EXPECT_EQ(s.ramp_in, static_cast<size_t>(std::lround(0.5 / s.dt)));
  ASSERT_EQ(s.rad.size(), s.ramp_in + 2 * s.cycle + s.ramp_out);
  EXPECT_EQ(s.rad[s.ramp_in], s.rad[s.ramp_in + s.cycle]);
  const double inside = MaxStep(s.rad, s.ramp_in, s.ramp_in + s.cycle);
  double join = 0;
  for (size_t j = 0; j < s.rad[0].size(); ++j) {
    join =
        std::max(join, std::abs(s.rad[s.ramp_in + s.cycle][j] - s.rad[s.ramp_in + s.cycle - 1][j]));
  }
  EXPECT_LE(join, 1.5 * inside + 1e-9);
  const auto& joints = run.robot().joints();
  for (size_t j = 0; j < joints.size(); ++j) {
    EXPECT_DOUBLE_EQ(s.rad.front()[j], joints[j].standing) << joints[j].name;
    EXPECT_DOUBLE_EQ(s.rad.back()[j], joints[j].standing) << joints[j].name;
  }
}

// The ramps are the simulated episode's (episode.ramp): row i is the gait at i dt, in phase,
// eased in from standing by RampShare; the cycles go on in that phase.
TEST(ServoExportTest, TheRampsAreTheEpisodesRamp) {
  const ResolvedRun run = RunOf("darwin");
  ServoExportOptions o;
  o.to = "joints-csv";
  o.ramp_s = 0.7;
  const Genome genome = run.setup.space.Initial();
  const ServoSamples s = GaitSamples(run, genome, o);
  const Robot& robot = run.robot();
  auto controller = run.setup.task.gait->Controller(robot, genome);
  StillSensors still(robot.joints().size(), robot.feet().size());
  std::vector<double> gait(robot.joints().size());
  const double ramp = static_cast<double>(s.ramp_in) * s.dt;
  for (size_t i = 0; i < s.ramp_in + s.cycle; i += 7) {
    const double t = static_cast<double>(i) * s.dt;
    controller->Targets(still.At(t), gait);
    const double x = RampShare(t, ramp);
    for (size_t j = 0; j < gait.size(); ++j) {
      const double standing = robot.joints()[j].standing;
      const double want = std::clamp(standing + x * (gait[j] - standing), robot.joints()[j].lo,
                                     robot.joints()[j].hi);
      ASSERT_NEAR(s.rad[i][j], want, 1e-9) << "row " << i << ", " << robot.joints()[j].name;
    }
  }
}

// Whatever the genome (random, or far outside the gait's bounds) and the options, nothing is
// ever commanded past a servo's hard limits, and the clamping is counted.
TEST(ServoExportTest, NothingIsSentOutsideTheHardLimits) {
  for (const char* name : {"brat", "quadruped", "darwin"}) {
    const ResolvedRun run = RunOf(name);
    const HardwareMap& hw = run.robot().hardware();
    const SearchSpace& space = run.setup.space;
    Rng rng(7);
    int64_t clamped = 0;
    for (int trial = 0; trial < 12; ++trial) {
      Genome g(space.dim());
      for (size_t i = 0; i < g.size(); ++i) {
        const double span = space[i].hi - space[i].lo;
        // Half the trials up to three times past either bound (as a hand-edited or foreign
        // genome may be).
        g[i] = trial % 2 == 0 ? rng.Uniform(space[i].lo, space[i].hi)
                              : rng.Uniform(space[i].lo - 3 * span, space[i].hi + 3 * span);
      }
      // And the extremes of the options: the slowest and fastest rates, no ramp, a long one.
      ServoExportOptions o;
      o.to = DefaultServoFormat(run.robot());
      o.rate_hz = trial % 3 == 0 ? 1000 : trial % 3 == 1 ? 5 : 0;
      o.ramp_s = trial % 4 == 0 ? 0 : trial % 4 == 1 ? 3 : 0.2;
      o.cycles = trial % 5 == 0 ? 3 : 1;
      ServoSamples s;
      try {
        s = GaitSamples(run, g, o);
      } catch (const std::invalid_argument&) {
        continue;  // a cycle too short for the rate: refused, nothing sent
      }
      clamped += s.clamped;
      for (const auto& row : s.rad) {
        for (size_t j = 0; j < row.size(); ++j) {
          const double c =
              hw.servos[j].zero + hw.servos[j].direction * hw.servos[j].per_rad * row[j];
          ASSERT_GE(c, hw.servos[j].min - 1e-6) << name;
          ASSERT_LE(c, hw.servos[j].max + 1e-6) << name;
        }
      }
    }
    // Amplitudes past the gait's bounds reach past the joint ranges: clamped, and counted.
    EXPECT_GT(clamped, 0) << name;
  }
}

TEST(ServoExportTest, Ssc32LinesAndDynamixelPacketsReadBackAsTheCommands) {
  {
    const ResolvedRun run = RunOf("brat");
    ServoExportOptions o;
    o.to = "ssc32";
    o.ramp_s = 0.1;
    const ServoSamples s = GaitSamples(run, run.setup.space.Initial(), o);
    const ServoExport e = EncodeServoExport(run.robot(), s, o);
    ssc32::Parser parser;
    const std::vector<ssc32::Command> moves = parser.Feed(e.text);
    ASSERT_EQ(moves.size(), s.rad.size());
    EXPECT_EQ(parser.bad_lines(), 0);
    const HardwareMap& hw = run.robot().hardware();
    for (size_t r = 0; r < moves.size(); ++r) {
      ASSERT_EQ(moves[r].pulses.size(), hw.servos.size());
      EXPECT_EQ(moves[r].time_ms, std::lround(s.dt * 1000));
      for (size_t j = 0; j < hw.servos.size(); ++j) {
        EXPECT_EQ(moves[r].pulses[j].channel, hw.servos[j].channel);
        EXPECT_EQ(moves[r].pulses[j].us, std::lround(hw.Command(j, s.rad[r][j])));
      }
    }
    EXPECT_EQ(e.report["rows"], s.rad.size());
  }
  {
    const ResolvedRun run = RunOf("darwin");
    ServoExportOptions o;
    o.to = "dynamixel2";
    o.ramp_s = 0.1;
    const ServoSamples s = GaitSamples(run, run.setup.space.Initial(), o);
    const ServoExport e = EncodeServoExport(run.robot(), s, o);
    dynamixel2::Parser parser;
    const std::vector<dynamixel2::ParsedPacket> packets = parser.Feed(e.bytes);
    ASSERT_EQ(packets.size(), s.rad.size());
    EXPECT_EQ(parser.crc_errors(), 0);
    const HardwareMap& hw = run.robot().hardware();
    for (size_t r = 0; r < packets.size(); ++r) {
      const auto goals = dynamixel2::GoalPositions(packets[r]);
      ASSERT_EQ(goals.size(), hw.servos.size());
      for (size_t j = 0; j < goals.size(); ++j) {
        EXPECT_EQ(goals[j].first, hw.servos[j].channel);
        EXPECT_EQ(goals[j].second, std::lround(hw.Command(j, s.rad[r][j])));
      }
    }
    // One readable line per packet.
    EXPECT_EQ(static_cast<size_t>(std::count(e.text.begin(), e.text.end(), '\n')), s.rad.size());
  }
}

// Seed 003's safe regions: a parameter outside its region is exported clamped into it and
// named; the samples are the safe genome's, whatever the recorded one asked.
TEST(ServoExportTest, ParametersOutsideTheirSafeRegionAreClampedIntoIt) {
  const ResolvedRun run = RunOf("aibo");
  const SearchSpace& space = run.setup.space;
  size_t unsafe = space.dim();
  for (size_t i = 0; i < space.dim() && unsafe == space.dim(); ++i) {
    if (space[i].safe_hi && *space[i].safe_hi < space[i].hi) unsafe = i;
  }
  ASSERT_LT(unsafe, space.dim()) << "the aibo's gait declares no safe region below its bound";
  Genome g = space.Initial();
  g[unsafe] = space[unsafe].hi;
  ServoExportOptions o;
  o.to = "joints-csv";
  o.ramp_s = 0;
  const ServoSamples s = GaitSamples(run, g, o);
  ASSERT_EQ(s.safe_clamped.size(), 1u);
  EXPECT_EQ(s.safe_clamped[0].name, space[unsafe].name);
  EXPECT_EQ(s.safe_clamped[0].value, space[unsafe].hi);
  EXPECT_EQ(s.safe_clamped[0].clamped, space.SafeHi(unsafe));
  Genome safe = g;
  safe[unsafe] = space.SafeHi(unsafe);
  const ServoSamples t = GaitSamples(run, safe, o);
  EXPECT_TRUE(t.safe_clamped.empty());
  EXPECT_EQ(s.rad, t.rad);
  const ServoExport e = EncodeServoExport(run.robot(), s, o);
  ASSERT_EQ(e.report["safe_clamped_parameters"].size(), 1u);
  EXPECT_EQ(e.report["safe_clamped_parameters"][0]["parameter"], space[unsafe].name);
  // Inside the region nothing moves.
  EXPECT_TRUE(GaitSamples(run, space.Initial(), o).safe_clamped.empty());
}

TEST(ServoExportTest, AFormatTheRobotCannotTakeIsNamed) {
  const ResolvedRun darwin = RunOf("darwin");
  ServoExportOptions o;
  o.to = "ssc32";
  const ServoSamples s = GaitSamples(darwin, darwin.setup.space.Initial(), o);
  EXPECT_EQ(test::ErrorOf([&] { EncodeServoExport(darwin.robot(), s, o); }),
            "robot 'darwin' drives its servos with dynamixel2 ([hardware]), which cannot take "
            "--to ssc32");
  o.to = "ssc33";
  EXPECT_EQ(test::ErrorOf([&] { EncodeServoExport(darwin.robot(), s, o); }),
            "--to must be one of ssc32, pwm, dynamixel2, joints-csv, got 'ssc33'; did you mean "
            "'ssc32'?");
  o.to = "joints-csv";
  EXPECT_NO_THROW(EncodeServoExport(darwin.robot(), s, o));
  o.rate_hz = 2000;
  EXPECT_EQ(test::ErrorOf([&] { GaitSamples(darwin, darwin.setup.space.Initial(), o); }),
            "--rate must be in (0, 1000] Hz, got 2000");
  o.rate_hz = 1;
  EXPECT_NE(test::ErrorOf([&] {
              GaitSamples(darwin, darwin.setup.space.Initial(), o);
            }).find("is shorter than two samples at 1 Hz"),
            std::string::npos);
}

}  // namespace
}  // namespace evogait
