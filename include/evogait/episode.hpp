#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "evogait/falls.hpp"
#include "evogait/gait.hpp"
#include "evogait/rng.hpp"
#include "evogait/robot.hpp"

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
  // Live mode (issue #6): go on from the state this Episode's simulation is in (where the
  // previous Run left it) instead of resetting: no placing, no settle, the servos start from
  // the targets they were last given, and forward is the torso's heading at the start.
  bool from_current = false;
  // End once the torso has moved this far forward, m (0: no such end; seed 003's 2.5 m
  // trials). Such a segment's trial_speed is its distance over the time it took.
  double stop_distance = 0;
  // End once the robot has stood (Robot::getup(): height, tilt) for getup.hold s.
  bool stop_on_stand = false;
};

// Randomized physics for robust evaluation (seed 002, Algorithm 1). Each episode draws its own
// values from these ranges with the evaluation's RNG.
struct Randomization {
  double friction_lo = 1.0, friction_hi = 1.0;  // multipliers of every geom's sliding friction
  double mass_lo = 1.0, mass_hi = 1.0;          // multipliers of every body's mass
  double gain_lo = 1.0, gain_hi = 1.0;          // multipliers of every servo's kp
  double latency_lo = 0, latency_hi = 0;        // s of actuation delay (whole control steps)
  // Multipliers of every servo's stall torque (its forcerange): the supply voltage, as a battery
  // sags. The back-EMF (joint damping) stays, so the no-load speed falls with it.
  double torque_lo = 1.0, torque_hi = 1.0;
  bool active() const;
  bool SagsTorque() const { return torque_lo != 1 || torque_hi != 1; }
};

// Time integrals of the torso's position and velocity (after settling, relative to the start,
// z relative to the standing height), from which seed 001's eq. (5) tracking error against a
// reference moving straight ahead at any speed v follows exactly:
// ∫(x - v t)² dt = xx - 2 v xt + v² tt.
struct TrackingMoments {
  double time = 0;                // ∫dt
  double tt = 0, xt = 0, xx = 0;  // ∫t², ∫x t, ∫x²
  double yy = 0, zz = 0;          // ∫y², ∫(z - h)²
  double vx = 0, vxvx = 0;        // ∫ẋ, ∫ẋ²
  double vyvy = 0, vzvz = 0;      // ∫ẏ², ∫ż²
};

struct Metrics {
  // Progress (world frame, forward = the robot's forward axis at the start).
  double duration = 0;        // s simulated after settling (less when it fell)
  double torso_forward = 0;   // m, torso displacement along forward
  double foot_forward = 0;    // m, seed 002's delta: furthest foot in ground contact
  double mean_speed = 0;      // m/s, torso_forward / duration
  double trial_speed = 0;     // m/s, torso_forward / the trial's planned length: a fall stops
                              // the progress but not the clock (no lunging and falling)
  double lateral_drift = 0;   // m, torso displacement sideways (signed, left +)
  double heading_change = 0;  // rad, yaw at the end minus yaw at the start
  // Torso attitude: series statistics (rad).
  double roll_mean = 0, roll_var = 0, pitch_mean = 0, pitch_var = 0, yaw_var = 0;
  double max_tilt = 0;           // rad, largest angle of the torso up axis from vertical
  double theta = 0;              // seed 002 eq. (2a): sqrt(var roll + var pitch + var yaw)
  double mean_torso_height = 0;  // m
  double low_torso_share = 0;    // share of time under the crawl height fraction
  // Falls.
  bool fell = false;
  double time_to_fall = 0;  // s, = duration when it did not fall
  // Which way it fell, from the torso accelerometer as the robot would tell (seed 001 3.2), at
  // the moment the fall was detected; kNone when it did not fall.
  FallDirection fall_direction = FallDirection::kNone;
  // Standing (Robot::getup(): torso at stand_height_share of the standing height, tilt within
  // upright_tilt): stood_up when the episode ends after at least getup().hold s of standing,
  // time_to_stand when that stretch began (= duration when it did not).
  bool stood_up = false;
  double time_to_stand = 0;
  double final_height_share = 0;  // torso height at the end / standing height
  double final_uprightness = 0;   // cosine of the torso's tilt at the end
  // Posture: min(1, torso height / standing height) x (1 + cos tilt) / 2, 1 standing, 0 on
  // the floor upside down; at the end and the best at any sample.
  double final_posture = 0, best_posture = 0;
  // Effort and wear (seed 003).
  double energy = 0;                   // J, sum |tau * qdot| dt over servos
  double cost_of_transport = 0;        // energy / (mass g distance), inf-safe (0 when no progress)
  int64_t servo_reversals = 0;         // sign changes of joint velocity, all servos
  double peak_torque = 0;              // N·m, largest |tau| of any servo
  double torque_limit_share = 0;       // largest share of time any one servo sits at its limit
  double mean_torque_limit_share = 0;  // mean over servos
  // Per servo, in Robot::joints() order (0 for a servo with no torque limit): which servo caps
  // a gait shows here, not in the worst share alone.
  std::vector<double> servo_limit_share;
  // Per servo, the mean of (motor torque / stall torque)^2: the motor's I^2 R heating as a share
  // of being stalled the whole episode (1), what overheats a servo rather than brief full-drive
  // bursts. Motor torque is the actuator force less the joint's damping torque, the servo
  // model's back-EMF (docs/robot-toml.md); 0 for a servo with no torque limit.
  std::vector<double> servo_heat;
  double max_servo_heat = 0;  // the hottest servo's
  // Per servo, the share of time its motor torque (as for the heat) is at its stall torque:
  // stalled, or braking a fast swing at full reverse drive. Full drive while moving is not.
  std::vector<double> servo_stall_share;
  // Feet.
  double foot_clearance = 0;               // m, mean over swing phases of the highest foot lift
  double foot_slip_speed = 0;              // m/s, mean horizontal speed of feet in contact
  double non_foot_contact = 0;             // share of time anything but a foot touches the ground
  std::vector<double> foot_contact_share;  // per foot
  // Health of the simulation.
  bool unstable = false;  // NaN or MuJoCo warnings: the episode was cut short
  std::string unstable_reason;
  int64_t steps = 0;  // MuJoCo steps taken
  TrackingMoments tracking;

  nlohmann::json ToJson() const;
  // The inverse of ToJson() (null reads back as NaN; the tracking moments are not in the JSON
  // and stay zero). The run store reloads the best evaluation with it when a run resumes.
  static Metrics FromJson(const nlohmann::json& j);
};

// A recorded episode, for replay and the report (issue #5).
struct Trajectory {
  double dt = 0;
  std::vector<std::vector<double>> qpos;  // one row per frame
  std::vector<double> time;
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
