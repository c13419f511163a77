#include "evogait/fitness/fitness.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "../test_util.hpp"

namespace evogait {
namespace {

// A clean walking episode: feet lift 2 cm, no slip, no crawling, servos free.
Metrics Walk(double delta, double theta) {
  Metrics m;
  m.duration = 10;
  m.foot_forward = delta;
  m.torso_forward = delta;
  m.mean_speed = delta / 10;
  m.trial_speed = delta / 10;
  m.theta = theta;
  m.foot_clearance = 0.02;
  return m;
}

using test::ErrorOf;

TEST(FitnessTest, DistanceStabilityIsSeed002Equation1) {
  auto f = MakeFitness("distance-stability");
  const Metrics m = Walk(3.0, 0.5);
  EXPECT_DOUBLE_EQ(f->Score(std::span<const Metrics>(&m, 1)), 3.0 / 1.5);
  EXPECT_EQ(f->episodes(), 1);
}

TEST(FitnessTest, RobustIsTheWorstOfMClampedAtDeltaMax) {
  // seed 002 Algorithm 1: f_i = min(delta_max, delta_i) / (1 + theta_i), return min f_i.
  auto f = MakeFitness("robust", {{"episodes", 3}, {"delta_max", 4.0}});
  EXPECT_EQ(f->episodes(), 3);
  EXPECT_TRUE(f->randomization().active());
  EXPECT_FALSE(f->randomization().SagsTorque());  // off unless asked for
  EXPECT_EQ(f->settings()["torque"], nlohmann::json({1.0, 1.0}));
  EXPECT_EQ(MakeFitness("robust", {{"torque", {0.8, 1.0}}})->randomization().torque_lo, 0.8);
  const std::vector<Metrics> runs = {Walk(6.0, 0.2), Walk(5.0, 0.0), Walk(3.0, 0.1)};
  EXPECT_DOUBLE_EQ(f->Score(runs), std::min({4.0 / 1.2, 4.0 / 1.0, 3.0 / 1.1}));
  EXPECT_EQ(ErrorOf([&] { f->Score(std::span<const Metrics>(runs.data(), 2)); }),
            "robust: Score() got 2 episodes, the function needs 3");
}

// Beside Algorithm 1's minimum: a lower quantile of the M scores, or mean - k sd; written into
// the settings only when chosen.
TEST(FitnessTest, RobustCanAggregateByAQuantileOrMeanMinusKSd) {
  const std::vector<Metrics> runs = {Walk(1.0, 0), Walk(2.0, 0), Walk(3.0, 0), Walk(4.0, 0)};
  auto q = MakeFitness("robust", {{"episodes", 4}, {"aggregate", "quantile"}, {"quantile", 0.25}});
  EXPECT_DOUBLE_EQ(q->Score(runs), 1.75);  // a quarter of the way from the 1st to the 4th
  EXPECT_EQ(q->settings()["aggregate"], "quantile");
  auto sd = MakeFitness("robust", {{"episodes", 4}, {"aggregate", "mean-sd"}, {"k", 1.0}});
  EXPECT_DOUBLE_EQ(sd->Score(runs), 2.5 - std::sqrt(5.0 / 3.0));
  auto min = MakeFitness("robust", {{"episodes", 4}});
  EXPECT_DOUBLE_EQ(min->Score(runs), 1.0);
  EXPECT_FALSE(min->settings().contains("aggregate"));
  EXPECT_EQ(ErrorOf([] {
              MakeFitness("robust", {{"aggregate", "median"}});
            }),
            "robust: setting 'aggregate' must be one of min, quantile, mean-sd, got 'median'");
  EXPECT_EQ(ErrorOf([] {
              MakeFitness("robust", {{"aggregate", "quantile"}, {"quantile", 2}});
            }),
            "robust: setting 'quantile' must be in [0, 1], got 2");
}

TEST(FitnessTest, CrawlingShufflingAndSlidingScoreLessThanWalking) {
  auto f = MakeFitness("distance-stability");
  const Metrics walk = Walk(2.0, 0.3);
  Metrics crawl = walk;
  crawl.non_foot_contact = 0.28;  // on its shins 28 % of the time
  Metrics shuffle = walk;
  shuffle.foot_clearance = 0.005;  // feet 5 mm off the ground
  Metrics slide = walk;
  slide.foot_slip_speed = 0.08;
  Metrics strain = walk;
  strain.torque_limit_share = 0.15;
  const double w = f->ScoreOne(walk);
  EvaluationFlags flags;
  // 28 % against 5 % allowed: an excess of 4.6 allowances, weight 2.
  EXPECT_DOUBLE_EQ(f->ScoreOne(crawl, &flags), w / (1 + 2 * 4.6));
  EXPECT_TRUE(flags.crawling);
  // Never exactly zero: a worse crawler still scores less than a better one.
  Metrics worse = crawl;
  worse.non_foot_contact = 0.6;
  EXPECT_GT(f->ScoreOne(worse), 0.0);
  EXPECT_LT(f->ScoreOne(worse), f->ScoreOne(crawl));
  // Half the clearance asked for, weight 3.
  EXPECT_DOUBLE_EQ(f->ScoreOne(shuffle, &flags), w / (1 + 3 * 0.5));
  EXPECT_TRUE(flags.shuffling);
  EXPECT_LT(f->ScoreOne(slide, &flags), w);
  EXPECT_TRUE(flags.sliding);
  EXPECT_LT(f->ScoreOne(strain, &flags), w);
  EXPECT_TRUE(flags.straining);
  // A little non-foot contact, under the allowed share, costs nothing.
  Metrics brush = walk;
  brush.non_foot_contact = 0.04;
  EXPECT_EQ(f->ScoreOne(brush), w);
  // With realism off, the paper's formula alone.
  EXPECT_EQ(MakeFitness("distance-stability", {{"realism", false}})->ScoreOne(crawl), w);
}

TEST(FitnessTest, UnstableEpisodesGetThePenaltyAndTheFlag) {
  auto f = MakeFitness("speed");
  Metrics m = Walk(2.0, 0);
  m.unstable = true;
  EvaluationFlags flags;
  EXPECT_EQ(f->ScoreOne(m, &flags), Fitness::kUnstableFitness);
  EXPECT_TRUE(flags.unstable);
}

TEST(FitnessTest, SpeedCountsTheWholeTrialSoLungingAndFallingDoesNotPay) {
  auto f = MakeFitness("speed");
  const Metrics walk = Walk(2.0, 0);  // 0.2 m/s for the 10 s trial
  Metrics lunge = Walk(0.5, 0);       // 0.5 m in 1 s, then a fall
  lunge.duration = 1;
  lunge.mean_speed = 0.5;
  lunge.trial_speed = 0.05;
  lunge.fell = true;
  EXPECT_DOUBLE_EQ(f->ScoreOne(walk), 0.2);
  EXPECT_DOUBLE_EQ(f->ScoreOne(lunge), 0.05);
}

TEST(FitnessTest, TrackingIsSeed001Equation5) {
  auto f = MakeFitness("tracking", {{"speed", 0.2}, {"kp", 1.0}, {"kd", 0.0}});
  // A torso exactly on the reference x = v t for 10 s: F = 0, fitness 1.
  Metrics m = Walk(2.0, 0);
  TrackingMoments& t = m.tracking;
  const double T = 10, v = 0.2;
  t.time = T;
  t.tt = T * T * T / 3;
  t.xt = v * T * T * T / 3;
  t.xx = v * v * T * T * T / 3;
  EXPECT_NEAR(f->ScoreOne(m), 1.0, 1e-12);
  // Standing still: F = 1/T ∫ (v t)² dt = v² T² / 3.
  Metrics still = m;
  still.tracking.xt = 0;
  still.tracking.xx = 0;
  EXPECT_NEAR(f->ScoreOne(still), 1.0 / (1.0 + v * v * T * T / 3), 1e-12);
}

TEST(FitnessTest, BadNamesAndSettingsAreNamed) {
  EXPECT_EQ(ErrorOf([] { MakeFitness("fastest"); }),
            "unknown fitness 'fastest'; valid: cost-of-transport, distance-stability, getup, "
            "robust, speed, tracking");
  EXPECT_EQ(ErrorOf([] {
              MakeFitness("robust", {{"episodes", 0}});
            }),
            "robust: setting 'episodes' must be >= 1, got 0");
  EXPECT_EQ(ErrorOf([] {
              MakeFitness("robust", {{"friction", {1.2, 0.8}}});
            }),
            "robust: setting 'friction' must be [lo, hi] with 0 < lo <= hi, got [1.2, 0.8]");
  // Multipliers are > 0, delays >= 0.
  EXPECT_EQ(ErrorOf([] {
              MakeFitness("robust", {{"mass", {0.0, 1.0}}});
            }),
            "robust: setting 'mass' must be [lo, hi] with 0 < lo <= hi, got [0, 1]");
  EXPECT_EQ(ErrorOf([] {
              MakeFitness("robust", {{"latency", {-0.1, 0.0}}});
            }),
            "robust: setting 'latency' must be [lo, hi] with 0 <= lo <= hi, got [-0.1, 0]");
  EXPECT_EQ(ErrorOf([] {
              MakeFitness("robust", {{"gain", {1.0}}});
            }),
            "robust: setting 'gain' must be [lo, hi] with 0 < lo <= hi, got [1.0]");
  EXPECT_EQ(ErrorOf([] {
              MakeFitness("robust", {{"torque", {0.0, 1.0}}});
            }),
            "robust: setting 'torque' must be [lo, hi] with 0 < lo <= hi, got [0, 1]");
  EXPECT_EQ(ErrorOf([] {
              MakeFitness("speed", {{"delta_max", 3}});
            }),
            "speed: unknown setting 'delta_max'; valid: crawl_share, max_heat, max_limit_share, "
            "max_slip, max_stall_share, min_clearance, realism");
  EXPECT_EQ(ErrorOf([] {
              MakeFitness("speed", {{"max_heat", -0.1}});
            }),
            "speed: setting 'max_heat' must be >= 0, got -0.1");
}

// The heat limit is off unless set; set, a servo heating past it is straining, as firmly as one
// at its limit too long.
TEST(FitnessTest, HeatLimitPenalizesOnlyWhenSet) {
  Metrics hot = Walk(2.0, 0.3);
  hot.max_servo_heat = 0.3;
  const double w = MakeFitness("distance-stability")->ScoreOne(Walk(2.0, 0.3));
  EvaluationFlags flags;
  EXPECT_EQ(MakeFitness("distance-stability")->ScoreOne(hot, &flags), w);
  EXPECT_FALSE(flags.straining);
  auto limited = MakeFitness("distance-stability", {{"max_heat", 0.2}});
  // 0.3 against 0.2 allowed: an excess of half an allowance, weight 4.
  EXPECT_DOUBLE_EQ(limited->ScoreOne(hot, &flags), w / (1 + 4 * 0.5));
  EXPECT_TRUE(flags.straining);
  hot.max_servo_heat = 0.2;
  EXPECT_EQ(limited->ScoreOne(hot, &flags), w);
  EXPECT_FALSE(flags.straining);
}

// So is the share of time at the stall torque, the worst servo's.
TEST(FitnessTest, StallLimitPenalizesOnlyWhenSet) {
  Metrics stuck = Walk(2.0, 0.3);
  stuck.servo_stall_share = {0.02, 0.15, 0.0};
  const double w = MakeFitness("distance-stability")->ScoreOne(Walk(2.0, 0.3));
  EXPECT_EQ(MakeFitness("distance-stability")->ScoreOne(stuck), w);
  auto limited = MakeFitness("distance-stability", {{"max_stall_share", 0.1}});
  EvaluationFlags flags;
  // 0.15 against 0.1 allowed: half an allowance, weight 4.
  EXPECT_DOUBLE_EQ(limited->ScoreOne(stuck, &flags), w / (1 + 4 * 0.5));
  EXPECT_TRUE(flags.straining);
  EXPECT_EQ(ErrorOf([] {
              MakeFitness("speed", {{"max_stall_share", 1.5}});
            }),
            "speed: setting 'max_stall_share' must be in [0, 1], got 1.5");
}

// Getting up: any get-up beats every failure, a sooner one scores more, and a robot that ends
// higher and more upright scores more among failures.
TEST(FitnessTest, GetupRewardsStandingSoonAndUpright) {
  const auto f = MakeFitness("getup");
  EXPECT_FALSE(f->realism().enabled);
  Metrics lying;
  lying.duration = 5;
  lying.final_posture = lying.best_posture = 0.1;
  Metrics kneeling = lying;  // got half up and stayed there
  kneeling.final_posture = 0.5;
  kneeling.best_posture = 0.6;
  Metrics stood = lying;
  stood.final_posture = stood.best_posture = 1.0;
  stood.stood_up = true;
  stood.time_to_stand = 3;
  Metrics sooner = stood;
  sooner.time_to_stand = 2;
  EXPECT_NEAR(f->ScoreOne(lying), 0.1, 1e-12);
  EXPECT_NEAR(f->ScoreOne(kneeling), 0.55, 1e-12);
  EXPECT_NEAR(f->ScoreOne(stood), 1 + 1 + 0.4, 1e-12);
  EXPECT_NEAR(f->ScoreOne(sooner), 1 + 1 + 0.6, 1e-12);
  // Upright at the end but not for long enough: posture only, below any get-up.
  Metrics wobbly = stood;
  wobbly.stood_up = false;
  EXPECT_LT(f->ScoreOne(wobbly), 1.0 + 1e-12);
}

}  // namespace
}  // namespace evogait
