// The standing-pose search: CMA-ES (src/optim/cmaes.cpp) over the actuated joints, each
// candidate held for a short episode.
#include "evogait/eval/stand.hpp"

#include <fmt/format.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <mutex>
#include <numbers>
#include <stdexcept>
#include <thread>

#include "evogait/optim/registry.hpp"
#include "evogait/sim/controller.hpp"
#include "evogait/sim/episode.hpp"

namespace evogait {

namespace {

constexpr double kMaxTilt = 15 * std::numbers::pi / 180;

class Hold final : public GaitController {
 public:
  explicit Hold(const std::vector<double>& pose) : pose_(pose) {}
  void Targets(const SensorReadings&, std::span<double> targets) override {
    std::copy(pose_.begin(), pose_.end(), targets.begin());
  }

 private:
  const std::vector<double>& pose_;
};

double Margin(const Robot& robot, const std::vector<double>& pose) {
  double margin = 0.5;
  for (size_t i = 0; i < pose.size(); ++i) {
    const ActuatedJoint& j = robot.joints()[i];
    const double span = j.hi - j.lo;
    if (!(span > 0)) continue;
    margin = std::min(margin, std::min(pose[i] - j.lo, j.hi - pose[i]) / span);
  }
  return margin;
}

struct Trial {
  double score = 0, time_up = 0, tilt = 0, non_foot = 0, height = 0;
  bool stands = false;
};

Trial Evaluate(Episode& episode, const std::vector<double>& pose, double hold_s) {
  EpisodeSettings s;
  s.duration = hold_s;
  s.settle = 0.1;
  s.pose = pose;
  Hold hold(s.pose);
  const Metrics m = episode.Run(hold, s);
  Trial t;
  if (m.unstable) return t;  // a pose that blows the simulation up stands nowhere
  t.time_up = m.fell ? m.time_to_fall : hold_s;
  t.tilt = m.max_tilt;
  t.non_foot = m.non_foot_contact;
  t.height = m.mean_torso_height;
  t.score = StandScore(episode.robot(), pose, hold_s, t.time_up, t.tilt, t.non_foot, t.height,
                       m.torque_limit_share);
  t.stands = !m.fell && t.tilt <= kMaxTilt && t.non_foot <= 0.01;
  return t;
}

}  // namespace

double StandScore(const Robot& robot, const std::vector<double>& pose, double hold_s,
                  double time_up, double max_tilt, double non_foot_contact, double torso_height,
                  double torque_limit_share) {
  const double up = std::clamp(time_up / hold_s, 0.0, 1.0);
  const double level = std::max(0.0, std::cos(max_tilt));
  const double feet = std::clamp(1 - non_foot_contact, 0.0, 1.0);
  const double reference = std::max(robot.standing_height(), 1e-3);
  const double height = std::clamp(torso_height / reference, 0.0, 1.5) / 1.5;
  const double margin = std::clamp(Margin(robot, pose) / 0.1, 0.0, 1.0);
  const double torque = 1 - 0.5 * std::clamp(torque_limit_share, 0.0, 1.0);
  return up * up * level * feet * (0.25 + 0.75 * height) * (0.5 + 0.5 * margin) * torque;
}

StandResult FindStandingPose(const std::shared_ptr<const Robot>& robot,
                             const StandSettings& settings, uint64_t seed) {
  if (!robot) throw std::invalid_argument("stand: no robot");
  if (!(settings.hold_s > 0)) {
    throw std::invalid_argument(fmt::format("stand: hold_s must be > 0, got {}", settings.hold_s));
  }
  if (settings.budget < 2) {
    throw std::invalid_argument(fmt::format("stand: budget must be >= 2, got {}", settings.budget));
  }
  if (settings.workers < 1) {
    throw std::invalid_argument(
        fmt::format("stand: workers must be >= 1, got {}", settings.workers));
  }
  const auto& joints = robot->joints();
  if (joints.empty()) {
    throw std::invalid_argument("stand: robot '" + robot->name() + "' has no actuated joints");
  }
  const auto start = std::chrono::steady_clock::now();
  // The search runs in shares of each joint's range, so sigma0 means the same for every joint,
  // over the joints that are not the right one of a mirror pair: those follow their left
  // partner (right = standing + sign (left - standing), as a symmetric gait moves them), so the
  // pose found is symmetric.
  std::vector<int> follows(joints.size(), -1);  // the left joint a right one mirrors
  std::vector<double> sign(joints.size(), 1.0);
  for (const MirrorPair& p : robot->mirror()) {
    follows[p.right] = p.left;
    sign[p.right] = p.sign;
  }
  std::vector<Parameter> params;
  std::vector<int> searched;  // joint index of each parameter
  for (size_t i = 0; i < joints.size(); ++i) {
    if (follows[i] >= 0) continue;
    const ActuatedJoint& j = joints[i];
    Parameter p;
    p.name = j.name;
    p.lo = 0;
    p.hi = 1;
    p.init = j.hi > j.lo ? (j.standing - j.lo) / (j.hi - j.lo) : 0.5;
    params.push_back(p);
    searched.push_back(static_cast<int>(i));
  }
  const SearchSpace space(params);
  auto cmaes =
      MakeOptimizer("cmaes", space, seed, {{"sigma0", settings.sigma0}, {"eval_initial", true}});
  auto to_pose = [&](const Genome& x) {
    std::vector<double> pose(joints.size());
    for (size_t k = 0; k < searched.size(); ++k) {
      const ActuatedJoint& j = joints[searched[k]];
      pose[searched[k]] = j.lo + x[k] * (j.hi - j.lo);
    }
    for (size_t i = 0; i < joints.size(); ++i) {
      if (follows[i] < 0) continue;
      const ActuatedJoint& left = joints[follows[i]];
      pose[i] = std::clamp(joints[i].standing + sign[i] * (pose[follows[i]] - left.standing),
                           joints[i].lo, joints[i].hi);
    }
    return pose;
  };

  std::vector<std::unique_ptr<Episode>> episodes;
  for (int w = 0; w < settings.workers; ++w) episodes.push_back(std::make_unique<Episode>(robot));
  StandResult best;
  best.score = -1;
  std::vector<std::string> stop;
  while (best.evaluations < settings.budget) {
    stop = cmaes->Stop();
    if (!stop.empty()) break;
    const std::vector<Genome> asked = cmaes->Ask();
    std::vector<Trial> trials(asked.size());
    std::vector<std::thread> pool;
    std::exception_ptr error;
    std::mutex error_mutex;
    for (int w = 0; w < settings.workers; ++w) {
      pool.emplace_back([&, w] {
        try {
          for (size_t i = static_cast<size_t>(w); i < asked.size(); i += settings.workers) {
            trials[i] = Evaluate(*episodes[w], to_pose(asked[i]), settings.hold_s);
          }
        } catch (...) {
          const std::lock_guard<std::mutex> lock(error_mutex);
          if (!error) error = std::current_exception();
        }
      });
    }
    for (std::thread& t : pool) t.join();
    if (error) std::rethrow_exception(error);
    std::vector<double> fitness;
    for (size_t i = 0; i < asked.size(); ++i) {
      fitness.push_back(trials[i].score);
      // The best so far; ties keep the earliest, so the order of the workers does not matter.
      if (trials[i].score > best.score) {
        best.pose = to_pose(asked[i]);
        best.score = trials[i].score;
        best.stands = trials[i].stands;
        best.time_up = trials[i].time_up;
        best.torso_height = trials[i].height;
        best.max_tilt = trials[i].tilt;
        best.non_foot_contact = trials[i].non_foot;
        best.margin = Margin(*robot, best.pose);
      }
    }
    best.evaluations += static_cast<int64_t>(asked.size());
    cmaes->Tell(asked, fitness);
  }
  best.stop_reason = "budget";
  if (!stop.empty()) {
    best.stop_reason.clear();
    for (const std::string& c : stop)
      best.stop_reason += (best.stop_reason.empty() ? "" : ", ") + c;
  }
  best.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return best;
}

StandResult CheckStandingPose(const std::shared_ptr<const Robot>& robot, double hold_s) {
  if (!robot) throw std::invalid_argument("stand: no robot");
  if (!(hold_s > 0))
    throw std::invalid_argument(fmt::format("stand: hold_s must be > 0, got {}", hold_s));
  const auto start = std::chrono::steady_clock::now();
  Episode episode(robot);
  StandResult r;
  for (const ActuatedJoint& j : robot->joints()) r.pose.push_back(j.standing);
  const Trial t = Evaluate(episode, r.pose, hold_s);
  r.score = t.score;
  r.stands = t.stands;
  r.time_up = t.time_up;
  r.torso_height = t.height;
  r.max_tilt = t.tilt;
  r.non_foot_contact = t.non_foot;
  r.margin = Margin(*robot, r.pose);
  r.evaluations = 1;
  r.stop_reason = "check";
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

nlohmann::json StandResult::ToJson(const Robot& robot) const {
  nlohmann::json angles = nlohmann::json::object();
  for (size_t i = 0; i < pose.size(); ++i) angles[robot.joints()[i].name] = pose[i];
  return {{"pose", angles},
          {"stands", stands},
          {"time_up_s", time_up},
          {"score", score},
          {"torso_height_m", torso_height},
          {"max_tilt_deg", max_tilt * 180 / std::numbers::pi},
          {"non_foot_contact", non_foot_contact},
          {"margin", margin},
          {"evaluations", evaluations},
          {"wall_s", wall_s},
          {"stop_reason", stop_reason}};
}

std::string StandingToml(const Robot& robot, const StandResult& result) {
  std::string out = fmt::format(
      "# Found by `evogait stand`: {} for the hold, score {:.3f}, after {} evaluations.\n"
      "[standing]\ntorso_height_m = {:.4f}\n[standing.pose_deg]\n",
      result.stands ? "stands" : "does not stand", result.score, result.evaluations,
      result.torso_height);
  const mjModel* m = robot.model();
  for (size_t i = 0; i < result.pose.size(); ++i) {
    const ActuatedJoint& j = robot.joints()[i];
    const bool hinge = m->jnt_type[j.joint_id] == mjJNT_HINGE;
    const double unit = hinge ? std::numbers::pi / 180 : 1.0;
    // Rounded to 1e-4 of the unit, inwards at the ends, so that robot.toml reads it in range.
    double v = std::round(result.pose[i] / unit * 1e4) / 1e4;
    v = std::clamp(v, std::ceil(j.lo / unit * 1e4) / 1e4, std::floor(j.hi / unit * 1e4) / 1e4);
    out += fmt::format("{} = {}{}\n", j.name, v, hinge ? "" : "  # m (a slide joint)");
  }
  return out;
}

}  // namespace evogait
