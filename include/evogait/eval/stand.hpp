#pragma once

#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "evogait/sim/robot.hpp"

namespace evogait {

struct StandSettings {
  double hold_s = 2.0;   // how long a pose must stand, s
  int64_t budget = 300;  // evaluations (episodes of hold_s)
  int workers = 2;       // results do not depend on it
  double sigma0 = 0.15;  // CMA-ES's first step, in shares of each joint's range
};

// A pose from which the robot, placed on the floor in it with its servos holding it, stays up
// for hold_s with its torso level, only its feet on the floor, as high as its legs allow while
// its joints keep off their limits.
struct StandResult {
  std::vector<double> pose;  // one angle per actuated joint (Robot::joints() order)
  bool stands = false;       // stood hold_s, tilt <= 15°, non-foot contact <= 1 %
  double score = 0;          // StandScore of the pose
  double time_up = 0;        // s the pose stayed up, at most the hold
  double torso_height = 0;   // m, mean over the hold
  double max_tilt = 0;       // rad
  double non_foot_contact = 0;
  double margin = 0;  // the smallest distance of a joint from an end of its range, in ranges
  int64_t evaluations = 0;
  double wall_s = 0;
  std::string stop_reason;  // "budget" or CMA-ES's stop criteria

  nlohmann::json ToJson(const Robot& robot) const;
};

// How well a pose stands, in [0, 1]: (time up / hold)^2 x cos(max tilt) x (1 - non-foot
// contact) x (0.25 + 0.75 min(torso height / standing height, 1.5) / 1.5) x (0.5 + 0.5
// min(margin / 0.1, 1)) x (1 - 0.5 torque-limit share).
double StandScore(const Robot& robot, const std::vector<double>& pose, double hold_s,
                  double time_up, double max_tilt, double non_foot_contact, double torso_height,
                  double torque_limit_share);

// Searches for such a pose with CMA-ES over the actuated joints within their ranges, from the
// robot's standing pose (evaluated first); the right joint of each mirror pair follows its left
// one, so the pose is symmetric. Same seed, same result, whatever `workers`. Throws
// std::invalid_argument for bad settings ("stand: budget must be >= 2, got 0").
StandResult FindStandingPose(const std::shared_ptr<const Robot>& robot,
                             const StandSettings& settings, uint64_t seed);

// The robot's own standing pose held for hold_s, measured as the search measures a pose (one
// evaluation, stop_reason "check"): does the pose a robot folder or a keyframe gives stand?
StandResult CheckStandingPose(const std::shared_ptr<const Robot>& robot, double hold_s);

// The pose as robot.toml's [standing] table (torso_height_m and pose_deg; slide joints in m).
std::string StandingToml(const Robot& robot, const StandResult& result);

}  // namespace evogait
