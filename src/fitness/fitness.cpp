// Fitness functions over episode metrics (seed 002 eq. (1)-(2) and Algorithm 1, seed 001
// eq. (5)), with the realism factor that keeps optimizers away from gaits a real robot would
// not survive.
#include "evogait/fitness/fitness.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "evogait/core/settings.hpp"
#include "evogait/core/stats.hpp"
#include "evogait/core/suggest.hpp"

namespace evogait {
namespace {

// How far a value is past what is allowed, in units of the allowance (0 when within it).
double Excess(double value, double allowed) {
  if (allowed <= 0) return value > 0 ? 1.0 : 0.0;
  return std::max(0.0, (value - allowed) / allowed);
}

// Each penalty divides the fitness by (1 + weight * excess): smooth and never exactly zero, so
// that an optimizer always sees which of two bad gaits is less bad (a plateau of zeros would
// also fire CMA-ES's EqualFunVals), and firm enough that no crawler outscores a walker.
double Penalty(double excess, double weight) { return 1.0 / (1.0 + weight * excess); }

}  // namespace

RealismFactor Assess(const Metrics& m, const Realism& r) {
  RealismFactor out;
  if (!r.enabled) return out;
  const double crawl = std::max(m.non_foot_contact, m.low_torso_share);
  out.crawling = crawl > r.crawl_share;
  out.shuffling = m.foot_clearance < r.min_clearance;
  out.sliding = m.foot_slip_speed > r.max_slip;
  const bool hot = r.max_heat > 0 && m.max_servo_heat > r.max_heat;
  const double stall = m.servo_stall_share.empty() ? 0.0
                                                   : *std::max_element(m.servo_stall_share.begin(),
                                                                       m.servo_stall_share.end());
  const bool stalled = stall > r.max_stall_share;
  out.straining = m.torque_limit_share > r.max_limit_share || hot || stalled;
  double f = Penalty(Excess(crawl, r.crawl_share), 2.0);
  // Shuffling: the missing share of the clearance asked for, in [0, 1].
  if (out.shuffling && r.min_clearance > 0) {
    f *= Penalty((r.min_clearance - std::max(0.0, m.foot_clearance)) / r.min_clearance, 3.0);
  }
  f *= Penalty(Excess(m.foot_slip_speed, r.max_slip), 1.0);
  // A servo pinned at its limit overheats and strips gears on a real robot: as firm as crawling.
  f *= Penalty(Excess(m.torque_limit_share, r.max_limit_share), 4.0);
  // A motor that heats past its continuous rating burns out however it got there: as firm.
  if (hot) f *= Penalty(Excess(m.max_servo_heat, r.max_heat), 4.0);
  if (stalled) f *= Penalty(Excess(stall, r.max_stall_share), 4.0);
  out.factor = f;
  return out;
}

Fitness::Fitness(std::string name, int episodes, Realism realism, Randomization randomization)
    : name_(std::move(name)),
      episodes_(episodes),
      realism_(realism),
      randomization_(randomization) {}

Fitness::~Fitness() = default;

double Fitness::DoCombine(std::span<const double> scores) const {
  return *std::min_element(scores.begin(), scores.end());
}

double Fitness::ScoreOne(const Metrics& m, EvaluationFlags* flags) const {
  EvaluationFlags local;
  local.fell = m.fell;
  double score;
  if (m.unstable) {
    local.unstable = true;
    score = kUnstableFitness;
  } else {
    const RealismFactor realism = Assess(m, realism_);
    local.crawling = realism.crawling;
    local.shuffling = realism.shuffling;
    local.sliding = realism.sliding;
    local.straining = realism.straining;
    const double raw = DoScore(m);
    // A negative score (walking backwards) is not made better by the factor.
    score = raw > 0 ? raw * realism.factor : raw;
    if (!std::isfinite(score)) score = kUnstableFitness;
  }
  if (flags) *flags = local;
  return score;
}

double Fitness::Score(std::span<const Metrics> episodes, EvaluationFlags* flags) const {
  const size_t least =
      race_.episodes > 0 || curriculum_.full_at > 0 ? 1 : static_cast<size_t>(episodes_);
  if (episodes.size() < least || episodes.size() > static_cast<size_t>(episodes_)) {
    throw std::invalid_argument(fmt::format("{}: Score() got {} episodes, the function needs {}",
                                            name_, episodes.size(), episodes_));
  }
  EvaluationFlags all;
  std::vector<double> scores;
  scores.reserve(episodes.size());
  for (const Metrics& m : episodes) {
    EvaluationFlags one;
    scores.push_back(ScoreOne(m, &one));
    all.fell = all.fell || one.fell;
    all.unstable = all.unstable || one.unstable;
    all.crawling = all.crawling || one.crawling;
    all.shuffling = all.shuffling || one.shuffling;
    all.sliding = all.sliding || one.sliding;
    all.straining = all.straining || one.straining;
  }
  if (flags) *flags = all;
  return DoCombine(scores);
}

nlohmann::json Fitness::settings() const {
  nlohmann::json j = DoSettings();
  j["realism"] = realism_.enabled;
  j["crawl_share"] = realism_.crawl_share;
  j["min_clearance"] = realism_.min_clearance;
  j["max_slip"] = realism_.max_slip;
  j["max_limit_share"] = realism_.max_limit_share;
  j["max_heat"] = realism_.max_heat;
  j["max_stall_share"] = realism_.max_stall_share;
  return j;
}

namespace {

Realism ReadRealism(SettingsReader& r, bool enabled) {
  Realism out;
  out.enabled = enabled;
  out.enabled = r.Bool("realism", out.enabled);
  out.crawl_share = r.RealIn("crawl_share", out.crawl_share, 0, 1);
  out.min_clearance = r.RealAtLeast("min_clearance", out.min_clearance, 0);
  out.max_slip = r.RealAtLeast("max_slip", out.max_slip, 0);
  out.max_limit_share = r.RealIn("max_limit_share", out.max_limit_share, 0, 1);
  out.max_heat = r.RealAtLeast("max_heat", out.max_heat, 0);
  out.max_stall_share = r.RealIn("max_stall_share", out.max_stall_share, 0, 1);
  return out;
}

// seed 002 eq. (1): f = delta / (1 + theta).
class DistanceStability final : public Fitness {
 public:
  DistanceStability(Realism realism) : Fitness("distance-stability", 1, realism, {}) {}

 private:
  double DoScore(const Metrics& m) const override { return m.foot_forward / (1.0 + m.theta); }
  nlohmann::json DoSettings() const override { return nlohmann::json::object(); }
};

// seed 002 Algorithm 1: f_i = min(delta_max, delta_i) / (1 + theta_i); the worst of M.
// How the M episodes' scores become one: Algorithm 1's minimum (seed 002, the default), a
// lower quantile (core Quantile: linear between order statistics), or mean - k sample sd.
struct Aggregate {
  std::string kind = "min";  // "min", "quantile", "mean-sd"
  double quantile = 0.25;
  double k = 1.0;
};

class Robust final : public Fitness {
 public:
  Robust(int m, double delta_max, Realism realism, Randomization randomization, Aggregate aggregate,
         Race race, Curriculum curriculum)
      : Fitness("robust", m, realism, randomization),
        delta_max_(delta_max),
        aggregate_(std::move(aggregate)) {
    set_race(race);
    set_curriculum(curriculum);
  }

 private:
  double DoScore(const Metrics& m) const override {
    return std::min(delta_max_, m.foot_forward) / (1.0 + m.theta);
  }
  double DoCombine(std::span<const double> scores) const override {
    const std::vector<double> v(scores.begin(), scores.end());
    if (aggregate_.kind == "quantile") return Quantile(v, aggregate_.quantile);
    if (aggregate_.kind == "mean-sd") return Mean(v) - aggregate_.k * SampleSd(v);
    return *std::min_element(v.begin(), v.end());
  }
  nlohmann::json DoSettings() const override {
    const Randomization& r = randomization();
    nlohmann::json j = {{"episodes", episodes()},
                        {"delta_max", delta_max_},
                        {"friction", {r.friction_lo, r.friction_hi}},
                        {"mass", {r.mass_lo, r.mass_hi}},
                        {"gain", {r.gain_lo, r.gain_hi}},
                        {"latency", {r.latency_lo, r.latency_hi}},
                        {"torque", {r.torque_lo, r.torque_hi}}};
    // Written only when chosen, so that the settings of runs with the minimum stay as they were.
    if (aggregate_.kind != "min") j["aggregate"] = aggregate_.kind;
    if (r.common) j["common_worlds"] = true;
    if (aggregate_.kind == "quantile") j["quantile"] = aggregate_.quantile;
    if (aggregate_.kind == "mean-sd") j["k"] = aggregate_.k;
    if (race().episodes > 0) {
      j["race"] = race().episodes;
      j["race_top"] = race().top;
    }
    if (curriculum().full_at > 0) j["curriculum"] = curriculum().full_at;
    return j;
  }
  double delta_max_;
  Aggregate aggregate_;
};

// seed 001 eq. (5): F = 1/T ∫ (Kp |Δx|² + Kd |Δẋ|²) dt against a reference moving straight
// ahead at `speed` at the standing height; fitness 1 / (1 + F).
class Tracking final : public Fitness {
 public:
  Tracking(double speed, double kp, double kd, Realism realism)
      : Fitness("tracking", 1, realism, {}), speed_(speed), kp_(kp), kd_(kd) {}

 private:
  double DoScore(const Metrics& m) const override {
    const TrackingMoments& t = m.tracking;
    if (t.time <= 0) return 0;
    const double v = speed_;
    // ∫(x - v t)² = ∫x² - 2v∫x t + v²∫t², and likewise for the velocity error.
    const double ex = t.xx - 2 * v * t.xt + v * v * t.tt + t.yy + t.zz;
    const double ev = t.vxvx - 2 * v * t.vx + v * v * t.time + t.vyvy + t.vzvz;
    const double f = (kp_ * ex + kd_ * ev) / t.time;
    return 1.0 / (1.0 + std::max(0.0, f));
  }
  nlohmann::json DoSettings() const override {
    return {{"speed", speed_}, {"kp", kp_}, {"kd", kd_}};
  }
  double speed_, kp_, kd_;
};

// The forward speed over the whole trial: a gait that lunges and falls keeps only what it
// covered before the fall.
class Speed final : public Fitness {
 public:
  explicit Speed(Realism realism) : Fitness("speed", 1, realism, {}) {}

 private:
  double DoScore(const Metrics& m) const override { return m.trial_speed; }
  nlohmann::json DoSettings() const override { return nlohmann::json::object(); }
};

// Getting up (seed 001 3.2): standing upright at standing height, soon, and stable. Up to 1 for
// posture (Metrics: height share capped at 1 x (1 + cos tilt) / 2), half the posture at the end
// and half the best reached on the way (a partial get-up shows progress), plus 1 + the share of
// the episode left when it stood up for good (stood_up: upright for the robot's [getup] hold_s
// until the end), so any get-up outscores every failure and a sooner one more.
class Getup final : public Fitness {
 public:
  explicit Getup(Realism realism) : Fitness("getup", 1, realism, {}) {}

 private:
  double DoScore(const Metrics& m) const override {
    const double posture = 0.5 * m.final_posture + 0.5 * m.best_posture;
    if (!m.stood_up || !(m.duration > 0)) return posture;
    return posture + 1 + std::clamp(1 - m.time_to_stand / m.duration, 0.0, 1.0);
  }
  nlohmann::json DoSettings() const override { return nlohmann::json::object(); }
};

// Forward speed discounted by the energy spent per unit weight and distance.
class CostOfTransport final : public Fitness {
 public:
  explicit CostOfTransport(Realism realism) : Fitness("cost-of-transport", 1, realism, {}) {}

 private:
  double DoScore(const Metrics& m) const override {
    return m.trial_speed / (1.0 + m.cost_of_transport);
  }
  nlohmann::json DoSettings() const override { return nlohmann::json::object(); }
};

// A range [lo, hi] of finite numbers: a multiplier's (friction, mass, gain, torque) with
// 0 < lo, a delay's (latency) with 0 <= lo.
std::pair<double, double> ReadRange(SettingsReader& r, const std::string& key, double lo, double hi,
                                    bool multiplier) {
  std::optional<std::vector<double>> v = r.OptionalRealVector(key);
  if (!v) return {lo, hi};
  const bool ok = v->size() == 2 && std::isfinite((*v)[0]) && std::isfinite((*v)[1]) &&
                  (*v)[0] <= (*v)[1] && (multiplier ? (*v)[0] > 0 : (*v)[0] >= 0);
  if (!ok) {
    r.Fail(key,
           fmt::format("must be [lo, hi] with {} lo <= hi, got {}", multiplier ? "0 <" : "0 <=",
                       v->size() == 2 ? fmt::format("[{}, {}]", (*v)[0], (*v)[1])
                                      : nlohmann::json(*v).dump()));
  }
  return {(*v)[0], (*v)[1]};
}

}  // namespace

std::vector<std::string> FitnessNames() {
  return {"cost-of-transport", "distance-stability", "getup", "robust", "speed", "tracking"};
}

std::unique_ptr<Fitness> MakeFitness(const std::string& name, const nlohmann::json& settings) {
  const std::vector<std::string> names = FitnessNames();
  if (std::find(names.begin(), names.end(), name) == names.end()) {
    throw std::invalid_argument(fmt::format("unknown fitness '{}'; valid: {}{}", name,
                                            fmt::join(names, ", "), DidYouMean(name, names)));
  }
  SettingsReader r(name, settings);
  // Getting up touches the ground with everything: no realism factor unless asked for.
  const Realism realism = ReadRealism(r, name != "getup");
  std::unique_ptr<Fitness> out;
  if (name == "distance-stability") {
    out = std::make_unique<DistanceStability>(realism);
  } else if (name == "robust") {
    // seed 002 4.2: delta_max 4 m, M = 3 episodes.
    const int64_t m = r.IntAtLeast("episodes", 3, 1);
    const double delta_max = r.RealAbove("delta_max", 4.0, 0);
    Randomization rz;
    std::tie(rz.friction_lo, rz.friction_hi) = ReadRange(r, "friction", 0.7, 1.3, true);
    std::tie(rz.mass_lo, rz.mass_hi) = ReadRange(r, "mass", 0.9, 1.1, true);
    std::tie(rz.gain_lo, rz.gain_hi) = ReadRange(r, "gain", 0.8, 1.2, true);
    std::tie(rz.latency_lo, rz.latency_hi) = ReadRange(r, "latency", 0.0, 0.02, false);
    // Off by default (seed 002 randomizes none of it); [0.8, 1] is a battery's sag.
    std::tie(rz.torque_lo, rz.torque_hi) = ReadRange(r, "torque", 1.0, 1.0, true);
    rz.common = r.Bool("common_worlds", false);
    Aggregate aggregate;
    aggregate.kind = r.String("aggregate", "min", {"min", "quantile", "mean-sd"});
    if (aggregate.kind == "quantile") aggregate.quantile = r.RealIn("quantile", 0.25, 0, 1);
    if (aggregate.kind == "mean-sd") aggregate.k = r.RealAtLeast("k", 1.0, 0);
    Race race;
    race.episodes = static_cast<int>(r.IntAtLeast("race", 0, 0));
    race.top = r.RealIn("race_top", race.top, 0, 1);
    if (race.episodes > 0 && race.episodes >= m) {
      throw std::invalid_argument(fmt::format(
          "robust: setting 'race' must be below episodes ({}), got {}", m, race.episodes));
    }
    if (race.episodes > 0 && aggregate.kind != "min") {
      // Only the minimum never rises with more episodes: the race is exact for it alone.
      throw std::invalid_argument(fmt::format(
          "robust: setting 'race' needs aggregate min, got aggregate {}", aggregate.kind));
    }
    if (race.episodes > 0 && !(race.top > 0)) {
      throw std::invalid_argument(
          fmt::format("robust: setting 'race_top' must be > 0, got {}", race.top));
    }
    Curriculum curriculum;
    curriculum.full_at = r.RealAtLeast("curriculum", 0, 0);
    out = std::make_unique<Robust>(static_cast<int>(m), delta_max, realism, rz,
                                   std::move(aggregate), race, curriculum);
  } else if (name == "tracking") {
    const double speed = r.Real("speed", 0.2);
    const double kp = r.RealAtLeast("kp", 1.0, 0);
    const double kd = r.RealAtLeast("kd", 0.1, 0);
    out = std::make_unique<Tracking>(speed, kp, kd, realism);
  } else if (name == "speed") {
    out = std::make_unique<Speed>(realism);
  } else if (name == "getup") {
    out = std::make_unique<Getup>(realism);
  } else {
    out = std::make_unique<CostOfTransport>(realism);
  }
  r.Done();
  return out;
}

}  // namespace evogait
