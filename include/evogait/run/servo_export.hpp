#pragma once

// A gait as its servos take it (`evogait servo export`): one exactly loopable cycle sampled at
// the servo rate, a start-up ramp from the standing pose into it and a stop ramp back (the
// acceleration phase seed 002's hand-recoded gaits lacked), every sample within the joint
// ranges, the servos' rated speed and the hardware's hard limits, then encoded for the robot's
// servo controller.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "evogait/run/resolve.hpp"
#include "evogait/space/space.hpp"

namespace evogait {

struct ServoExportOptions {
  std::string to;       // "ssc32", "pwm", "dynamixel2" or "joints-csv"
  double rate_hz = 0;   // samples per second; 0: the robot's [hardware] rate (50 without one)
  int cycles = 1;       // gait cycles between the ramps
  double ramp_s = 1.0;  // the length of each ramp (0: none); `servo export` gives the run's
                        // episode.ramp when it has one
};

// The formats `--to` takes, and the one a robot's [hardware] protocol exports to by default.
std::vector<std::string> ServoFormats();
std::string DefaultServoFormat(const Robot& robot);

struct ServoSamples {
  double dt = 0;      // s between samples: the period over a whole number of samples
  double period = 0;  // s, the gait's cycle
  std::vector<std::vector<double>> rad;  // one row per sample, Robot::joints() order
  // Rows of each part (cycle: one cycle's rows). The ramps are EpisodeSettings::ramp's: the gait
  // in phase, eased in from standing and out again; the cycles start where the ramp in ends.
  size_t ramp_in = 0, cycle = 0, ramp_out = 0;
  int cycles = 1;
  int64_t clamped = 0;        // angles moved into a joint range or a hard limit
  double worst_excess = 0;    // the largest such move, rad
  int64_t speed_limited = 0;  // angles held back to the servo's rated speed
  // Gait parameters moved into their safe region (seed 003, 2.3.3) before sampling.
  struct SafeClamp {
    std::string name;
    double value = 0, clamped = 0;  // the genome's value and the one exported
  };
  std::vector<SafeClamp> safe_clamped;
};

// The samples of `genome` on `run`'s robot and gait, its parameters first clamped into the
// search space's safe regions (seed 003: ranges outside which the joints wear). Throws
// std::invalid_argument for a rate outside (0, 1000] Hz, cycles outside [1, 10000], a ramp outside
// [0, 60] s, or a gait whose cycle is shorter than two samples.
ServoSamples GaitSamples(const ResolvedRun& run, const Genome& genome,
                         const ServoExportOptions& options);

// The samples written for the hardware: `text` (ssc32 lines, pwm CSV, joints CSV, dynamixel2's
// readable hex dump), `bytes` (dynamixel2's binary stream of Sync Write packets), `header` (pwm:
// a C header with the table as a const uint16_t array) and `report` (the side file's JSON:
// rows, parts, the clamping counts). Throws std::invalid_argument naming the robot when the
// format needs a [hardware] map it lacks or has another protocol.
struct ServoExport {
  std::string text, header;
  std::vector<uint8_t> bytes;
  nlohmann::json report;
};
ServoExport EncodeServoExport(const Robot& robot, const ServoSamples& samples,
                              const ServoExportOptions& options);

// What a serial player sends before the first row: for dynamixel2 a Sync Write of Torque
// Enable (address 64) = 1 to every servo of the map, without which a Dynamixel does not move;
// nothing for ssc32. Throws std::invalid_argument as EncodeServoRow does.
std::vector<uint8_t> ServoStartBytes(const Robot& robot, const std::string& to);

// One row of samples in the protocol's bytes: an SSC-32 group move (T = dt) or a Dynamixel
// Sync Write. Throws std::invalid_argument as EncodeServoExport does for a format the robot
// cannot take, and for pwm and joints-csv, which are tables, not serial commands.
std::vector<uint8_t> EncodeServoRow(const Robot& robot, const std::string& to,
                                    const std::vector<double>& rad, double dt);

}  // namespace evogait
