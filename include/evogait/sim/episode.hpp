#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "evogait/core/rng.hpp"
#include "evogait/sim/controller.hpp"
#include "evogait/sim/falls.hpp"
#include "evogait/sim/metrics.hpp"
#include "evogait/sim/randomization.hpp"
#include "evogait/sim/robot.hpp"

struct mjData_;
typedef struct mjData_ mjData;

namespace evogait {

struct EpisodeSettings {
  double duration = 10.0;       // s (seed 002 simulates 10 s)
  double control_dt = 0.02;     // s between controller calls (servo update rate)
  bool stop_on_fall = true;     // end the episode at a fall
  double settle = 0.5;          // s holding the standing pose before the gait starts
  bool record = false;          // keep a trajectory (body poses, joint angles) for replay
  double record_dt = 1.0 / 30;  // s between recorded frames
  // Where the episode starts: standing (kNone), or lying on the front, back, left or right side
  // (the robot placed so, in its standing pose, on the floor, and settled there).
  FallDirection start_lying = FallDirection::kNone;
  // A push: this velocity (m/s, world frame) added to the torso's at push_time s after settling
  // (an impulse; zero: none).
  std::array<double, 3> push{};
  double push_time = 0;
  // Live mode: go on from the state this Episode's simulation is in (where the
  // previous Run left it) instead of resetting: no placing, no settle, the servos start from
  // the targets they were last given, and forward is the torso's heading at the start.
  bool from_current = false;
  // End once the torso has moved this far forward, m (0: no such end; seed 003's 2.5 m
  // trials). Such a segment's trial_speed is its distance over the time it took.
  double stop_distance = 0;
  // End once the robot has stood (Robot::getup(): height, tilt) for getup.hold s.
  bool stop_on_stand = false;
  // Seconds over which the gait's targets are eased in from the pose it starts in (0: none):
  // the start-up ramp a real robot gets (`evogait servo export`), so that simulation and
  // hardware see the same start.
  double ramp = 0;
  // What the servo hardware does to the commands, for gaits that must survive it (`evogait bench
  // hardware`). The update rate is control_dt. quantize: every command rounded to the servo's
  // step, one unit of robot.toml [hardware] (1 us of an SSC-32 or PWM pulse, one Dynamixel
  // tick) and held inside its hard limits; the robot needs such a map. latency: s from a
  // command to its servo taking it, at the physics step's resolution (beside the randomized
  // latency). sequential: seed 000's sequential program (section 6, Table 5), servo i of n
  // takes its command i/n of a control step after servo 0 (Robot::joints() order) instead of
  // all at once. interpolate: each command is reached linearly over the control step from the
  // one before (an SSC-32 group move whose T is the control step, as `servo export` writes
  // them) instead of at once.
  bool quantize = false;
  double latency = 0;
  bool sequential = false;
  bool interpolate = false;
  // The pose to place and settle the robot in instead of its standing pose: one angle per
  // actuated joint (Robot::joints() order), clamped into the ranges; empty: the robot's.
  std::vector<double> pose;
};

// Throws std::invalid_argument for settings an episode of `robot` cannot run: negative times,
// a pose of the wrong size, a latency outside [0, 1] s, quantize without a servo map that has a
// command step. Episode::Run checks them; a run's resolution checks them before any work.
void CheckEpisodeSettings(const EpisodeSettings& settings, const Robot& robot);

// The share of the way from the start pose into the gait at time t of a ramp of `ramp` s: a half
// cosine from 0 to 1, so neither end jumps in speed; 1 from `ramp` on (and for no ramp).
double RampShare(double t, double ramp);

// A recorded episode, for replay and the report.
struct Trajectory {
  double dt = 0;
  std::vector<std::vector<double>> qpos;  // one row per frame
  std::vector<double> time;
  std::vector<uint8_t> fallen;  // 1 where the robot lies fallen (FallLimits, for min_duration)
};

// Thrown by Episode::Run when its interrupt check answers true: the episode is abandoned
// part-way, its metrics never reach a fitness.
class EpisodeInterrupted : public std::runtime_error {
 public:
  EpisodeInterrupted() : std::runtime_error("episode interrupted") {}
};

// Runs episodes of one robot. Holds one mjData (and, for randomized physics, a private copy of
// the model); reuse it for many episodes. Not thread-safe: one Episode per worker.
class Episode {
 public:
  explicit Episode(std::shared_ptr<const Robot> robot);
  ~Episode();
  Episode(const Episode&) = delete;
  Episode& operator=(const Episode&) = delete;

  // One episode from the standing pose. `rng` drives the randomization (ignored when inactive).
  Metrics Run(GaitController& controller, const EpisodeSettings& settings,
              const Randomization& randomization = {}, Rng* rng = nullptr,
              Trajectory* trajectory = nullptr);

  const Robot& robot() const { return *robot_; }

  // Polled once per control step (and every few hundred settling steps), from the thread that
  // runs the episode: true abandons the episode with EpisodeInterrupted, so that a stop request
  // ends even an hour-long episode within a fraction of a second. Empty: never.
  void set_interrupt(std::function<bool()> interrupt);

  // The simulation's state, exactly (qpos, qvel, act, ctrl, qacc_warmstart, time): what a live
  // session's checkpoint holds, so that a resumed session goes on bit for bit.
  nlohmann::json SaveState() const;
  // Throws std::invalid_argument when the sizes do not fit this robot's model.
  void RestoreState(const nlohmann::json& state);
  // The torso's world position now.
  std::array<double, 3> TorsoPosition() const;

 private:
  struct Impl;
  std::shared_ptr<const Robot> robot_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace evogait
