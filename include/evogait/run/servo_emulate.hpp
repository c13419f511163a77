#pragma once

// Hardware in the loop without hardware (`evogait servo emulate`): a pseudo-terminal that
// speaks a servo controller's protocol, whose commands drive the MuJoCo robot in wall-clock
// lockstep. `servo play` into it is the whole path of an evolved gait to a robot's servos.

#include <cstdint>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "evogait/sim/robot.hpp"

namespace evogait {

struct EmulateReport {
  int64_t commands = 0;   // group moves or Sync Writes applied
  int64_t bad = 0;        // lines or packets refused (malformed, bad CRC)
  int64_t answered = 0;   // status packets sent (Dynamixel pings)
  double seconds = 0;     // simulated (= wall) time
  double distance_m = 0;  // the torso's forward displacement
  double speed_mps = 0;
  bool fell = false;
  double p50_interval_ms = 0;      // between command arrivals
  double p99_jitter_ms = 0;        // |interval - median interval|, 99th percentile
  std::vector<double> arrivals_s;  // when each command's last byte reached the line (not in JSON)
  nlohmann::json ToJson() const;
};

// How late commands arrived against the schedule of one every `dt` s that the player keeps
// (absolute deadlines), its start the earliest the arrivals allow: each arrival's lateness is
// a_k - k dt - min_j (a_j - j dt). A player that drifts shows as lateness growing with k.
struct ScheduleLateness {
  double p50_ms = 0, p99_ms = 0, max_ms = 0;
  double drift_ms_per_min = 0;  // the slope of a line fitted to lateness over time
};
ScheduleLateness LatenessAgainstSchedule(const std::vector<double>& arrivals_s, double dt);

class ServoEmulator {
 public:
  // Opens the pseudo-terminal for `robot`'s [hardware] servos on `protocol` (ssc32, or pwm
  // through an SSC-32, or dynamixel2). Throws std::invalid_argument naming the robot when its
  // map cannot take the protocol.
  ServoEmulator(std::shared_ptr<const Robot> robot, const std::string& protocol);
  ~ServoEmulator();
  ServoEmulator(const ServoEmulator&) = delete;
  ServoEmulator& operator=(const ServoEmulator&) = delete;

  // The device a player opens (/dev/pts/N).
  const std::string& port() const { return port_; }

  // Simulates `seconds` in lockstep with the wall clock from the standing pose, applying each
  // command at the first control step (every 2 ms, or the model's physics step when longer)
  // after it arrives (SSC-32: moving to it over its T time; Dynamixel: along its profile, at
  // once without one), then reports. `stop` (polled every control step) ends it early.
  EmulateReport Run(double seconds, const std::function<bool()>& stop = {});

 private:
  std::shared_ptr<const Robot> robot_;
  std::string protocol_, port_;
  int master_ = -1, slave_ = -1;
};

}  // namespace evogait
