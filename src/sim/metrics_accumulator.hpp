#pragma once

// What an episode measures, sample by sample and MuJoCo step by MuJoCo step, and the Metrics it
// makes of that at the end (private to src/sim; metrics_accumulator.cpp defines them).

#include <mujoco/mujoco.h>

#include <cstdint>
#include <span>
#include <vector>

#include "evogait/sim/controller.hpp"
#include "evogait/sim/falls.hpp"
#include "evogait/sim/metrics.hpp"
#include "evogait/sim/robot.hpp"

namespace evogait::sim {

// Welford's running mean and variance.
struct Running {
  int64_t n = 0;
  double mean = 0, m2 = 0;
  void Add(double x) {
    ++n;
    const double d = x - mean;
    mean += d / static_cast<double>(n);
    m2 += d * (x - mean);
  }
  double Var() const { return n > 0 ? m2 / static_cast<double>(n) : 0.0; }
};

// Sized for one robot once; Start() begins an episode's measurement. AddSample() and
// AddPhysicsStep() do not allocate.
class MetricsAccumulator {
 public:
  explicit MetricsAccumulator(const Robot& robot);

  // The start of the gait, after settling, in the state d holds. Forward is world +x, or with
  // `turned` the torso's heading now (its x axis on the floor). `control_dt` is the time between
  // samples; `torque_scale` this episode's stall torque over the robot's.
  void Start(const mjData* d, bool turned, double control_dt, double floor_z, double timestep,
             double torque_scale);
  // One sample at the start of a control step, sensors.time after the start: the readings the
  // controller gets, the state in d, and whether anything but a foot touches the floor.
  void AddSample(const mjModel* m, const mjData* d, const SensorReadings& sensors, bool non_foot);
  // The servos' effort in one MuJoCo step, just taken.
  void AddPhysicsStep(const mjModel* m, const mjData* d);

  bool fell() const { return fell_; }
  // Whether the robot lies fallen at the last sample: down (FallLimits) for at least
  // min_duration, as fell() counts it, but clearing again once it is back up.
  bool down() const { return down_; }
  // The torso's displacement along forward at the last sample, m.
  double Forward() const;
  // Whether the robot has stood (Robot::getup(): height and tilt) for getup().hold s at time t.
  bool StoodAt(double t) const;

  // The summaries into `out`, which holds the instability flags; `planned` is the episode's
  // planned length and `reached` whether it ended at its stop distance.
  void Finish(double planned, bool reached, Metrics* out) const;

 private:
  // Forward and left displacements on the floor.
  double Fwd(double dx, double dy) const { return turned_ ? dx * hx_ + dy * hy_ : dx; }
  double Side(double dx, double dy) const { return turned_ ? dy * hx_ - dx * hy_ : dy; }
  void AddFeet(const mjModel* m, const mjData* d, std::span<const uint8_t> contact, bool first);

  const Robot& robot_;
  double cdt_ = 0, floor_z_ = 0, ts_ = 0, at_limit_ = 0;
  // Progress: the torso's start and heading, its position at the last sample.
  bool turned_ = false;
  double x0_ = 0, y0_ = 0, hx_ = 1, hy_ = 0;
  double last_x_ = 0, last_y_ = 0, last_z_ = 0, last_t_ = 0, last_tilt_ = 0;
  TrackingMoments tracking_;
  // Attitude, roll and yaw unwrapped.
  Running roll_, pitch_, yaw_, height_;
  double roll_prev_ = 0, yaw_prev_ = 0, roll_unwrapped_ = 0, yaw_unwrapped_ = 0, yaw_start_ = 0;
  double max_tilt_ = 0;
  // Falls, standing and posture.
  FallClassifier classifier_;
  bool fell_ = false, down_ = false;
  double fall_onset_ = -1, time_to_fall_ = 0;
  FallDirection fall_direction_ = FallDirection::kNone;
  double upright_since_ = -1;
  double best_posture_ = 0, final_posture_ = 0;
  // Counts of samples.
  int64_t samples_ = 0, low_samples_ = 0, non_foot_samples_ = 0;
  // Feet, per foot.
  std::vector<int64_t> contact_samples_;
  std::vector<uint8_t> prev_contact_, in_swing_;
  std::vector<double> foot_start_x_, foot_prev_x_, foot_prev_y_, swing_peak_;
  int64_t swings_ = 0, slip_samples_ = 0;
  double swing_sum_ = 0, slip_sum_ = 0, foot_forward_ = 0;
  // Servos: reversals at the samples; effort, full drive, heat and stall per MuJoCo step.
  std::vector<int8_t> vel_sign_;
  int64_t reversals_ = 0;
  int64_t physics_steps_ = 0;
  double energy_ = 0, peak_torque_ = 0;
  std::vector<int64_t> at_limit_steps_;
  std::vector<double> heat_;      // sum over physics steps of (motor torque / stall torque)^2
  std::vector<int64_t> stalled_;  // physics steps with the motor torque at the stall torque
};

}  // namespace evogait::sim
