#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <vector>

#include "evogait/sim/metrics.hpp"
#include "evogait/sim/randomization.hpp"

namespace evogait {

// What makes a gait one a real robot would survive. A gait that crawls (non-foot ground
// contact, or a torso sunk under a fraction of its standing height), shuffles with its feet a
// few millimetres off the ground, slides, or holds its servos at their torque limit scores
// less, smoothly, so that optimizers are steered away rather than walled off.
struct Realism {
  double crawl_share = 0.05;     // allowed share of time with non-foot contact or a low torso
  double min_clearance = 0.01;   // m, foot lift in swing below this is shuffling
  double max_slip = 0.05;        // m/s, mean foot speed in contact above this is sliding
  double max_limit_share = 0.1;  // share of time a servo may sit at its torque limit
  // The hottest servo's Metrics::servo_heat allowed, mean (motor torque / stall torque)^2;
  // 0 leaves heat out (the default: the share at the limit above is the rule).
  double max_heat = 0;
  // Share of time the worst servo may sit at its stall torque (Metrics::servo_stall_share);
  // 1 leaves it out (the default).
  double max_stall_share = 1;
  bool enabled = true;
};

// The share of a positive fitness a gait keeps, in [0, 1], and which flags fired.
struct RealismFactor {
  double factor = 1;
  bool crawling = false, shuffling = false, sliding = false, straining = false;
};
RealismFactor Assess(const Metrics& m, const Realism& realism);

// The flag set an evaluation carries (recorded with every individual).
struct EvaluationFlags {
  bool fell = false, crawling = false, shuffling = false, sliding = false, straining = false;
  bool unstable = false;
};
// The JSON keys are the member names; missing keys read as false.
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(EvaluationFlags, fell, crawling, shuffling, sliding,
                                                straining, unstable)

// Racing the episodes of a generation (fitness robust's race, race_top): every candidate runs
// `episodes` episodes first; then, round by round, those among the best `top` share of the
// batch by their score so far that have not run all of theirs run the rest, until the best
// `top` share have all run every episode. With the minimum as the aggregate more episodes can
// only lower a score, so that share and its order are exactly what every candidate running all
// its episodes would give; the others keep the score of the episodes they ran.
struct Race {
  int episodes = 0;  // episodes of the first round; 0: no race
  double top = 0.5;  // the share decided exactly (CMA-ES's default mu is half of lambda)
};

// A curriculum on the randomized ranges (fitness robust's curriculum): the learning loop
// starts on nominal physics and widens the ranges as the population's median fitness rises,
// to their full width once the best median so far reaches `full_at` (the width is that
// median's share of it). Nominal physics takes one episode, the same M would all be.
struct Curriculum {
  double full_at = 0;  // 0: no curriculum
};

// A fitness function over the metrics of a candidate's episodes; always maximized. An
// unstable episode scores kUnstableFitness whatever the function.
class Fitness {
 public:
  virtual ~Fitness();
  const std::string& name() const { return name_; }
  // Episodes one evaluation needs (seed 002's Algorithm 1 uses M of them).
  int episodes() const { return episodes_; }
  // True when the episodes run under randomized physics.
  const Randomization& randomization() const { return randomization_; }
  const Realism& realism() const { return realism_; }
  const Race& race() const { return race_; }
  const Curriculum& curriculum() const { return curriculum_; }

  // Scores one candidate from its episodes (episodes().size() of them; under a race as few as
  // one).
  double Score(std::span<const Metrics> episodes, EvaluationFlags* flags = nullptr) const;
  // The score of one episode alone, realism factor included (Algorithm 1's f_i).
  double ScoreOne(const Metrics& m, EvaluationFlags* flags = nullptr) const;
  nlohmann::json settings() const;

  static constexpr double kUnstableFitness = -1e3;

 protected:
  Fitness(std::string name, int episodes, Realism realism, Randomization randomization);
  void set_race(const Race& race) { race_ = race; }
  void set_curriculum(const Curriculum& c) { curriculum_ = c; }

 private:
  // The fitness of one episode before the realism factor.
  virtual double DoScore(const Metrics& m) const = 0;
  // How the episodes' scores combine: the worst by default (Algorithm 1).
  virtual double DoCombine(std::span<const double> scores) const;
  virtual nlohmann::json DoSettings() const = 0;

  std::string name_;
  int episodes_;
  Realism realism_;
  Randomization randomization_;
  Race race_;
  Curriculum curriculum_;
};

// Fitness functions by name:
//   distance-stability  seed 002 eq. (1)-(2): delta / (1 + theta), delta = furthest foot in
//                       ground contact, theta = sqrt(var roll + var pitch + var yaw)
//   robust              seed 002 Algorithm 1: M episodes under randomized physics, delta
//                       clamped at delta_max, the worst of the M (or a lower quantile, or
//                       mean - k sd); race=K races the generation's episodes (Race);
//                       curriculum=F widens the ranges from nominal as learning goes
//                       (Curriculum)
//   tracking            seed 001 eq. (5): 1 / (1 + F), F the mean squared error of the torso
//                       against a reference moving straight ahead at a set speed and height
//   speed               mean forward speed of the torso, m/s
//   cost-of-transport   forward progress per unit of energy: speed / (1 + cost of transport)
//   getup               getting up (seed 001 3.2): posture (height share x (1 + cos tilt) / 2),
//                       half at the end and half the best, plus 1 + the share of the episode
//                       left when it stood up for good; realism off unless realism=true
// Settings are the function's own keys plus the realism keys (crawl_share, min_clearance,
// max_slip, max_limit_share, realism). Throws std::invalid_argument for an unknown name
// (listing the valid ones) or a bad setting.
std::unique_ptr<Fitness> MakeFitness(const std::string& name,
                                     const nlohmann::json& settings = nlohmann::json::object());
std::vector<std::string> FitnessNames();

}  // namespace evogait
