#include "hardware_bench.hpp"

#include <gtest/gtest.h>

#include <sstream>
#include <string>

#include "../test_util.hpp"

namespace evogait::bench {
namespace {

ResolvedRun RunOf(const std::string& robot) {
  LearnConfig c;
  c.robot = robot;
  c.budget = 12;
  c.workers = 1;
  return Resolve(c);
}

// The whole path in a few seconds: every row the player sends arrives at the emulator on time,
// and each of the three walks (and Table 5's two) is measured from the same start.
TEST(HardwareBenchTest, PlaysTheGaitIntoTheEmulatorAndComparesTheWalks) {
  const ResolvedRun run = RunOf("quadruped");
  const Genome genome = run.setup.space.Initial();
  HardwareBenchOptions o;
  o.seconds = 1.5;
  o.ramp = 0.3;
  std::ostringstream progress;
  const nlohmann::json r = RunHardwareBench(o, {&run, &genome, 7}, &progress);
  EXPECT_EQ(r["robot"], "quadruped");
  EXPECT_EQ(r["gait"], "oscillator");
  EXPECT_EQ(r["run_id"], 7);
  EXPECT_TRUE(r["learned"].is_null());
  EXPECT_EQ(r["protocol"], "ssc32");  // the quadruped's PWM through an SSC-32
  EXPECT_GE(r["walk_s"].get<double>(), 1.8);
  EXPECT_GT(r["rows_sent"].get<int64_t>(), 80);
  EXPECT_EQ(r["commands_received"], r["rows_sent"]);
  EXPECT_EQ(r["bad"], 0);
  EXPECT_GE(r["p99_lateness_ms"].get<double>(), 0);
  EXPECT_TRUE(r["effects"]["quantize"].get<bool>());
  // One SSC-32 line of twelve servos at 115200 baud: about 10 ms on the wire.
  EXPECT_GT(r["effects"]["latency_s"].get<double>(), 0.005);
  EXPECT_LT(r["effects"]["latency_s"].get<double>(), 0.015);
  for (const char* key : {"sim_speed_mps", "effects_speed_mps", "emulated_speed_mps"}) {
    EXPECT_GT(r[key].get<double>(), 0.02) << key << ": the designed trot walks forward";
  }
  EXPECT_NEAR(r["retained"].get<double>(),
              r["emulated_speed_mps"].get<double>() / r["sim_speed_mps"].get<double>(), 1e-12);
  EXPECT_EQ(r["table5"]["parallel_speed_mps"], r["sim_speed_mps"]);
  EXPECT_NE(r["table5"]["sequential_speed_mps"], r["sim_speed_mps"]);
  std::ostringstream printed;
  PrintHardwareBench(r, printed);
  EXPECT_NE(printed.str().find("servo play -> servo emulate"), std::string::npos);
}

TEST(HardwareBenchTest, ARobotNoSerialLineDrivesIsNamed) {
  const ResolvedRun run = RunOf("aibo");
  const Genome genome = run.setup.space.Initial();
  EXPECT_EQ(test::ErrorOf([&] {
              RunHardwareBench({}, {&run, &genome, 1}, nullptr);
            }),
            "bench hardware: robot 'aibo' has [hardware] protocol angles: no serial servo line to "
            "play into the emulator (ssc32, pwm or dynamixel2)");
  HardwareBenchOptions o;
  o.seconds = -1;
  EXPECT_EQ(test::ErrorOf([&] {
              RunHardwareBench(o, {&run, &genome, 1}, nullptr);
            }),
            "--seconds must be in [0, 3600], got -1");
}

}  // namespace
}  // namespace evogait::bench
