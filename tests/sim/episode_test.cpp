#include "evogait/sim/episode.hpp"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <new>
#include <numbers>
#include <string>
#include <vector>

#include "../alloc_counter.hpp"
#include "../test_util.hpp"
#include "test_models.hpp"

namespace evogait {
namespace {

// Holds whatever was commanded last (the standing pose).
class Hold : public GaitController {
 public:
  void Targets(const SensorReadings&, std::span<double>) override {}
};

// A trot: diagonal legs in phase, hips and knees swinging about the standing pose.
class Trot : public GaitController {
 public:
  Trot(const Robot& robot, double amplitude = 0.5, double period = 0.4)
      : robot_(robot), amplitude_(amplitude), period_(period) {}
  void Targets(const SensorReadings& s, std::span<double> targets) override {
    const double w = 2 * std::numbers::pi * s.time / period_;
    for (size_t leg = 0; leg < robot_.legs().size(); ++leg) {
      const auto& joints = robot_.legs()[leg].joints;
      const double phase = (leg == 0 || leg == 3) ? 0 : std::numbers::pi;
      targets[joints[0]] = robot_.joints()[joints[0]].standing + amplitude_ * std::sin(w + phase);
      targets[joints[1]] = robot_.joints()[joints[1]].standing + amplitude_ * std::cos(w + phase);
    }
  }

 private:
  const Robot& robot_;
  double amplitude_, period_;
};

std::shared_ptr<const Robot> Tiny(const test::TinyOptions& o = {}) {
  return Robot::FromStrings(test::TinyMjcf(o), test::kTinyToml);
}

void ExpectSame(const Metrics& a, const Metrics& b) {
  EXPECT_EQ(a.ToJson().dump(), b.ToJson().dump());
  // Bit for bit, not only to the printed digits.
  EXPECT_EQ(std::memcmp(&a.torso_forward, &b.torso_forward, sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(&a.energy, &b.energy, sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(&a.theta, &b.theta, sizeof(double)), 0);
}

// start_lying turns the standing pose so that robot.toml's [fall] up_on_* torso axis points up:
// by default as a biped lies (face down: back up; face up: front up), and a flat quadruped
// with up_on_back = "-z" lies upside down on its back. Sides: -y up on the left, +y on the right.
TEST(Episode, LyingPlacementFollowsTheRobotsUpAxes) {
  std::string quad_toml = test::kTinyToml;
  quad_toml.replace(quad_toml.find("[fall]\n"), 7, "[fall]\nup_on_back = \"-z\"\n");
  const auto biped = Tiny();
  const auto quad = Robot::FromStrings(test::TinyMjcf(), quad_toml);
  struct Case {
    std::shared_ptr<const Robot> robot;
    FallDirection lying;
    double forward, left, up;  // world up in the torso frame as placed
  };
  const Case cases[] = {
      {biped, FallDirection::kFront, -1, 0, 0}, {biped, FallDirection::kBack, 1, 0, 0},
      {biped, FallDirection::kLeft, 0, -1, 0},  {biped, FallDirection::kRight, 0, 1, 0},
      {quad, FallDirection::kBack, 0, 0, -1},   {quad, FallDirection::kLeft, 0, -1, 0},
      {quad, FallDirection::kFront, -1, 0, 0},
  };
  for (const Case& c : cases) {
    Episode episode(c.robot);
    Hold hold;
    EpisodeSettings s;
    s.start_lying = c.lying;
    s.settle = 0;  // the first frame is the placed pose
    s.stop_on_fall = false;
    s.duration = 0.02;
    s.record = true;
    Trajectory t;
    episode.Run(hold, s, {}, nullptr, &t);
    ASSERT_FALSE(t.qpos.empty());
    const UpInRobot up = UpFromQuaternion(t.qpos.front().data() + 3);
    const std::string what = std::string(FallDirectionName(c.lying)) + " " + c.robot->toml_text();
    EXPECT_NEAR(up.forward, c.forward, 1e-9) << what;
    EXPECT_NEAR(up.left, c.left, 1e-9) << what;
    EXPECT_NEAR(up.up, c.up, 1e-9) << what;
    EXPECT_EQ(Classify(up), c.lying) << what;
  }
}

TEST(Episode, DeterministicAndReusable) {
  const auto robot = Tiny();
  EpisodeSettings settings;
  settings.duration = 2;
  Episode episode(robot);
  Trot trot(*robot, 0.3, 0.5);
  const Metrics first = episode.Run(trot, settings);
  // The run store keeps metrics as JSON and reads them back.
  EXPECT_EQ(Metrics::FromJson(first.ToJson()).ToJson(), first.ToJson());
  EXPECT_FALSE(first.fell);
  EXPECT_GT(first.torso_forward, 0.2);  // the trot walks forward
  EXPECT_GT(first.foot_clearance, 0.002);
  Hold hold;
  episode.Run(hold, settings);  // something else in between
  const Metrics again = episode.Run(trot, settings);
  Episode fresh(robot);
  const Metrics other = fresh.Run(trot, settings);
  ExpectSame(first, again);
  ExpectSame(first, other);
  EXPECT_GT(first.energy, 0);
  EXPECT_GT(first.servo_reversals, 0);
  EXPECT_EQ(first.steps, 1000);
  EXPECT_DOUBLE_EQ(first.duration, 2.0);
  // One limit share per servo: the worst is torque_limit_share, their mean the mean share.
  ASSERT_EQ(first.servo_limit_share.size(), robot->joints().size());
  double sum = 0;
  for (double share : first.servo_limit_share) sum += share;
  EXPECT_EQ(*std::max_element(first.servo_limit_share.begin(), first.servo_limit_share.end()),
            first.torque_limit_share);
  EXPECT_DOUBLE_EQ(sum / first.servo_limit_share.size(), first.mean_torque_limit_share);
  EXPECT_GT(first.torque_limit_share, 0);  // the trot's fast swings reach the limit
}

// Two seconds that go on after a fall, for servo statistics.
EpisodeSettings TwoSecondsThrough() {
  EpisodeSettings settings;
  settings.duration = 2;
  settings.stop_on_fall = false;
  return settings;
}

// A torso too heavy for the servos: the robot sinks onto its legs, the hips pushing at full
// drive and going nowhere.
std::shared_ptr<const Robot> TooHeavyToStand() {
  test::TinyOptions heavy;
  heavy.torso_mass = 20;
  return Tiny(heavy);
}

// Heat and stall count what the motor delivers, not how hard it is driven: a stalled servo
// heats as if stalled the whole time, one at full drive through fast swings far less than its
// share of time at the limit (and is at its stall torque far less often), one holding a light
// robot up hardly at all.
TEST(Episode, ServoHeatIsMotorTorqueSquaredNotDrive) {
  const EpisodeSettings settings = TwoSecondsThrough();
  Hold hold;

  const auto sunk_robot = TooHeavyToStand();
  Episode sunk_episode(sunk_robot);
  const Metrics sunk = sunk_episode.Run(hold, settings);
  ASSERT_EQ(sunk.servo_heat.size(), sunk_robot->joints().size());
  for (size_t i = 0; i < sunk.servo_heat.size(); ++i) {
    if (!sunk_robot->joints()[i].name.ends_with("_hip")) continue;
    EXPECT_GT(sunk.servo_limit_share[i], 0.95) << i;
    EXPECT_NEAR(sunk.servo_heat[i], 1.0, 0.02) << i;
    EXPECT_GT(sunk.servo_stall_share[i], 0.9) << i;
  }
  EXPECT_EQ(*std::max_element(sunk.servo_heat.begin(), sunk.servo_heat.end()), sunk.max_servo_heat);

  // Servos with a back-EMF (damping = stall torque / no-load speed, as the built-in robots'),
  // in a trot faster than they can follow.
  test::TinyOptions servo;
  servo.damping = 0.5 / (400 * std::numbers::pi / 180);
  const auto robot = Tiny(servo);
  Episode episode(robot);
  Trot trot(*robot, 0.6, 0.25);
  const Metrics fast = episode.Run(trot, settings);
  ASSERT_EQ(fast.servo_heat.size(), robot->joints().size());
  for (size_t i = 0; i < fast.servo_heat.size(); ++i) {
    EXPECT_GT(fast.servo_limit_share[i], 0.5) << i;
    EXPECT_LT(fast.servo_heat[i], 0.5 * fast.servo_limit_share[i]) << i;
    EXPECT_LT(fast.servo_stall_share[i], 0.5 * fast.servo_limit_share[i]) << i;
  }
  EXPECT_EQ(Metrics::FromJson(fast.ToJson()).ToJson(), fast.ToJson());
  // Runs recorded before these metrics still read.
  nlohmann::json older = fast.ToJson();
  for (const char* key : {"servo_heat", "max_servo_heat", "servo_stall_share"}) older.erase(key);
  const Metrics old = Metrics::FromJson(older);
  EXPECT_TRUE(old.servo_heat.empty());
  EXPECT_TRUE(old.servo_stall_share.empty());
  EXPECT_EQ(old.torque_limit_share, fast.torque_limit_share);

  const Metrics still = episode.Run(hold, settings);
  EXPECT_GT(still.max_servo_heat, 0);
  EXPECT_LT(still.max_servo_heat, 0.01);
}

TEST(Episode, StandingStillGoesNowhereAndDoesNotSink) {
  const auto robot = Tiny();
  EpisodeSettings settings;
  settings.duration = 2;
  settings.record = true;
  Episode episode(robot);
  Hold hold;
  Trajectory trajectory;
  const Metrics m = episode.Run(hold, settings, {}, nullptr, &trajectory);
  EXPECT_FALSE(m.fell);
  EXPECT_FALSE(m.unstable);
  EXPECT_NEAR(m.torso_forward, 0, 1e-3);
  EXPECT_NEAR(m.foot_forward, 0, 1e-3);
  EXPECT_NEAR(m.lateral_drift, 0, 1e-3);
  EXPECT_LT(m.theta, 1e-3);
  EXPECT_DOUBLE_EQ(m.time_to_fall, m.duration);
  EXPECT_EQ(m.non_foot_contact, 0);
  EXPECT_EQ(m.low_torso_share, 0);
  EXPECT_LT(m.foot_slip_speed, 1e-3);
  for (double share : m.foot_contact_share) EXPECT_EQ(share, 1.0);
  EXPECT_LT(m.torque_limit_share, 0.01);

  // Feet rest on the floor, not in it: less than 1 mm of penetration in every frame.
  ASSERT_EQ(trajectory.time.size(), 61u);
  const mjModel* model = robot->model();
  mjData* d = mj_makeData(model);
  double deepest = 0;
  for (const auto& qpos : trajectory.qpos) {
    std::copy(qpos.begin(), qpos.end(), d->qpos);
    mj_kinematics(model, d);
    for (int g : robot->feet()) {
      deepest = std::min(deepest, d->geom_xpos[3 * g + 2] - model->geom_size[3 * g]);
    }
  }
  mj_deleteData(d);
  EXPECT_GT(deepest, -1e-3);
  EXPECT_LT(deepest, 0);  // in contact
}

TEST(Episode, TippedOverRobotHasFallen) {
  test::TinyOptions o;
  o.torso_euler = "90 0 0";  // lying on its side
  const auto robot = Tiny(o);
  EpisodeSettings settings;
  settings.duration = 3;
  Episode episode(robot);
  Hold hold;
  const Metrics m = episode.Run(hold, settings);
  EXPECT_TRUE(m.fell);
  EXPECT_FALSE(m.unstable);
  EXPECT_NEAR(m.time_to_fall, 0, 1e-9);
  // Stopped once the fall lasted min_duration_s (0.2 s).
  EXPECT_NEAR(m.duration, 0.2, 1e-9);
  // The trial's speed divides by the whole planned trial, not by the time until the fall.
  EXPECT_NEAR(m.trial_speed, m.torso_forward / 3, 1e-12);
  EXPECT_GT(m.max_tilt, 1.0);
  EXPECT_GT(m.non_foot_contact, 0.5);

  settings.stop_on_fall = false;
  const Metrics full = episode.Run(hold, settings);
  EXPECT_TRUE(full.fell);
  EXPECT_NEAR(full.duration, 3, 1e-9);
}

TEST(Episode, SlidingBoxIsPushedForward) {
  const std::string mjcf = R"(<mujoco>
  <option timestep="0.002"/>
  <worldbody>
    <geom name="floor" type="plane" size="5 5 0.1"/>
    <body name="cart" pos="0 0 0.02">
      <joint name="push" type="slide" axis="1 0 0" limited="true" range="-1 1" damping="1"/>
      <geom name="pad" type="box" size="0.05 0.05 0.02" mass="0.2"/>
      <site name="imu"/>
    </body>
  </worldbody>
  <actuator><position name="push" joint="push" kp="200" forcelimited="true" forcerange="-20 20"/></actuator>
  <sensor><accelerometer name="acc" site="imu"/><gyro name="gyro" site="imu"/></sensor>
</mujoco>)";
  const std::string toml = R"(name = "cart"
[torso]
body = "cart"
accelerometer = "acc"
gyro = "gyro"
[feet]
geoms = ["pad"]
[standing]
torso_height_m = 0.02
)";
  const auto robot = Robot::FromStrings(mjcf, toml);
  class Push : public GaitController {
    void Targets(const SensorReadings& s, std::span<double> t) override { t[0] = 0.2 * s.time; }
  } push;
  EpisodeSettings settings;
  settings.duration = 2;
  Episode episode(robot);
  const Metrics m = episode.Run(push, settings);
  EXPECT_FALSE(m.fell);
  EXPECT_NEAR(m.torso_forward, 0.4, 0.02);
  EXPECT_NEAR(m.foot_forward, m.torso_forward, 1e-9);
  EXPECT_NEAR(m.mean_speed, 0.2, 0.01);
  EXPECT_NEAR(m.trial_speed, m.mean_speed, 1e-12);  // no fall: the same
  EXPECT_NEAR(m.foot_slip_speed, 0.2, 0.02);        // the pad slides: all of its speed is slip
  EXPECT_EQ(m.foot_contact_share[0], 1.0);
  EXPECT_GT(m.cost_of_transport, 0);
}

TEST(Episode, TargetsAreClippedAndRateLimited) {
  const auto robot = Tiny();
  class Extreme : public GaitController {
   public:
    std::vector<double> seen;
    void Targets(const SensorReadings& s, std::span<double> t) override {
      if (s.time > 0) seen.push_back(s.q[0]);
      t[0] = 100;  // far beyond the hip's range
    }
  } extreme;
  EpisodeSettings settings;
  settings.duration = 1;
  settings.stop_on_fall = false;
  Episode episode(robot);
  episode.Run(extreme, settings);
  const ActuatedJoint& hip = robot->joints()[0];
  for (double q : extreme.seen) EXPECT_LT(q, hip.hi + 0.05);
  // 400 deg/s from 20 deg: the first control step's target is 28 deg, far from 60.
  EXPECT_LT(extreme.seen.front(), hip.standing + hip.speed * 0.02 + 0.01);
}

TEST(Episode, AnInterruptAbandonsTheEpisodeAndLeavesItReusable) {
  const auto robot = Tiny();
  EpisodeSettings settings;
  settings.duration = 3600;  // an hour: only the interrupt ends it in a test's time
  settings.stop_on_fall = false;
  Episode episode(robot);
  int asked = 0;
  episode.set_interrupt([&asked] { return ++asked > 100; });
  Hold hold;
  EXPECT_THROW(episode.Run(hold, settings), EpisodeInterrupted);
  EXPECT_EQ(asked, 101);
  // Interrupted while settling too (an hour of it).
  settings.settle = 3600;
  asked = 0;
  EXPECT_THROW(episode.Run(hold, settings), EpisodeInterrupted);
  // The next episode is the one a fresh Episode runs.
  episode.set_interrupt({});
  settings.duration = 0.5;
  settings.settle = 0.2;
  Trot a(*robot), b(*robot);
  Episode fresh(robot);
  ExpectSame(episode.Run(a, settings), fresh.Run(b, settings));
}

// episode.ramp eases the gait in from the start pose: a half cosine, the full target from the
// ramp's end on.
TEST(Episode, ARampEasesTheGaitInFromTheStartPose) {
  EXPECT_EQ(RampShare(0, 1), 0);
  EXPECT_NEAR(RampShare(0.5, 1), 0.5, 1e-15);
  EXPECT_EQ(RampShare(1, 1), 1);
  EXPECT_EQ(RampShare(0.3, 0), 1);
  const auto robot = Tiny();
  class Reach : public GaitController {
   public:
    explicit Reach(const Robot& r) : robot_(r) {}
    double seen_at_ramp_share = 0;  // joint 0's angle at t = 0.3 s
    void Targets(const SensorReadings& s, std::span<double> t) override {
      if (std::abs(s.time - 0.3) < 1e-9) seen_at_ramp_share = s.q[0];
      t[0] = robot_.joints()[0].standing + 0.4;
    }

   private:
    const Robot& robot_;
  };
  EpisodeSettings settings;
  settings.duration = 1;
  settings.stop_on_fall = false;
  Episode episode(robot);
  Reach direct(*robot), eased(*robot);
  episode.Run(direct, settings);
  settings.ramp = 1;
  episode.Run(eased, settings);
  const double standing = robot->joints()[0].standing;
  EXPECT_GT(direct.seen_at_ramp_share - standing, 0.2);
  // By 0.3 s of a 1 s ramp the target has moved 0.4 * 0.21 rad.
  EXPECT_LT(eased.seen_at_ramp_share - standing, 0.1);
}

// The tiny robot with a [hardware] map: SSC-32 pulses, 1 us = 1/636.6 rad, servo 1 mounted
// the other way round.
std::shared_ptr<const Robot> TinyOnServos() {
  std::string toml = test::kTinyToml;
  toml += "\n[hardware]\nprotocol = \"ssc32\"\nbaud = 115200\nrate_hz = 50\n";
  const char* joints[] = {"fl_hip", "fl_knee", "fr_hip", "fr_knee",
                          "rl_hip", "rl_knee", "rr_hip", "rr_knee"};
  for (int i = 0; i < 8; ++i) {
    toml += "[hardware.servo." + std::string(joints[i]) + "]\nchannel = " + std::to_string(i) +
            "\nzero = 1500\nper_rad = 636.6198\ndirection = " + (i == 1 ? "-1" : "1") +
            "\nmin = 500\nmax = 2500\n";
  }
  return Robot::FromStrings(test::TinyMjcf(), toml);
}

// Sends every joint its standing angle plus 0.001 rad per control step so far: what a servo
// holds at the end tells which step's command reached it.
class Count : public GaitController {
 public:
  explicit Count(const Robot& r) : robot_(r) {}
  void Targets(const SensorReadings& s, std::span<double> t) override {
    const double k = std::round(s.time / 0.02);
    for (size_t i = 0; i < t.size(); ++i) t[i] = robot_.joints()[i].standing + 0.001 * k;
  }

 private:
  const Robot& robot_;
};

std::vector<double> FinalCtrl(Episode& episode, const EpisodeSettings& settings) {
  Count count(episode.robot());
  episode.Run(count, settings);
  return episode.SaveState()["ctrl"].get<std::vector<double>>();
}

// episode.quantize: every command is a whole unit of the servo (1 us here), read back as an
// angle through the map, mounted either way round.
TEST(Episode, QuantizedCommandsAreWholeServoUnits) {
  const auto robot = TinyOnServos();
  EpisodeSettings settings;
  settings.duration = 0.2;
  settings.stop_on_fall = false;
  Episode episode(robot);
  const std::vector<double> plain = FinalCtrl(episode, settings);
  settings.quantize = true;
  const std::vector<double> quantized = FinalCtrl(episode, settings);
  const HardwareMap& hw = robot->hardware();
  for (size_t i = 0; i < robot->joints().size(); ++i) {
    const int a = robot->joints()[i].actuator_id;
    const double us = hw.Command(i, quantized[a]);
    EXPECT_NEAR(us, std::round(us), 1e-9) << robot->joints()[i].name;
    EXPECT_NEAR(quantized[a], plain[a], 0.5 / 636.6198 + 1e-12);
    EXPECT_NE(quantized[a], plain[a]);
  }
  // A robot without a servo map cannot be quantized: named before anything runs.
  EXPECT_EQ(test::ErrorOf([&] { CheckEpisodeSettings(settings, *Tiny()); }),
            "episode.quantize: robot 'tiny' has no servo command step (no [hardware] map); it "
            "needs a robot.toml [hardware] map with protocol ssc32, pwm or dynamixel2");
  Episode bare(Tiny());
  Hold hold;
  EXPECT_THROW(bare.Run(hold, settings), std::invalid_argument);
}

// episode.latency delays every command, at the physics step: one and a half control steps late,
// the last command has not arrived when the episode ends. A latency of one control step is the
// randomized latency's whole step, bit for bit.
TEST(Episode, LatencyDelaysCommandsAtThePhysicsStep) {
  const auto robot = TinyOnServos();
  const auto& joints = robot->joints();
  EpisodeSettings settings;
  settings.duration = 0.2;  // ten control steps: the last sent is step 9
  settings.stop_on_fall = false;
  Episode episode(robot);
  const std::vector<double> now = FinalCtrl(episode, settings);
  settings.latency = 0.03;
  const std::vector<double> late = FinalCtrl(episode, settings);
  for (size_t i = 0; i < joints.size(); ++i) {
    const int a = joints[i].actuator_id;
    EXPECT_NEAR(now[a] - joints[i].standing, 0.009, 1e-12);
    EXPECT_NEAR(late[a] - joints[i].standing, 0.008, 1e-12);
  }

  settings.duration = 1;
  settings.latency = 0.02;
  Trot a(*robot), b(*robot);
  const Metrics fixed = episode.Run(a, settings);
  settings.latency = 0;
  Randomization r;
  r.latency_lo = r.latency_hi = 0.02;
  Rng rng(3);
  ExpectSame(fixed, episode.Run(b, settings, r, &rng));
  EXPECT_EQ(test::ErrorOf([&] {
              settings.latency = -1;
              CheckEpisodeSettings(settings, *robot);
            }),
            "episode: latency must be in [0, 1] s, got -1");
}

// episode.interpolate: the servo is on its way from the command before, reaching the new one
// at the control step's last physics step.
TEST(Episode, InterpolatedCommandsAreReachedOverTheControlStep) {
  const auto robot = TinyOnServos();
  const auto& joints = robot->joints();
  EpisodeSettings settings;
  settings.duration = 0.2;
  settings.stop_on_fall = false;
  settings.interpolate = true;
  Episode episode(robot);
  const std::vector<double> end = FinalCtrl(episode, settings);
  for (size_t i = 0; i < joints.size(); ++i) {
    EXPECT_NEAR(end[joints[i].actuator_id] - joints[i].standing, 0.009, 1e-12);
  }
  // Half a control step of latency: the last physics step is half way from step 8's command
  // to step 9's (5 of 10 physics steps along).
  settings.latency = 0.01;
  const std::vector<double> half = FinalCtrl(episode, settings);
  for (size_t i = 0; i < joints.size(); ++i) {
    EXPECT_NEAR(half[joints[i].actuator_id] - joints[i].standing, 0.0085, 1e-12);
  }
  Trot a(*robot), b(*robot);
  settings.duration = 1;
  settings.latency = 0;
  const Metrics smooth = episode.Run(a, settings);
  settings.interpolate = false;
  EXPECT_NE(smooth.torso_forward, episode.Run(b, settings).torso_forward);
}

// episode.updates = sequential (seed 000, section 6): servo i of n takes its command i/n of a
// control step after servo 0. With half a step of latency on top, the last command reaches the
// first half of the sweep before the episode ends, the second half after.
TEST(Episode, SequentialUpdatesReachTheServosOneAfterAnother) {
  const auto robot = TinyOnServos();
  const auto& joints = robot->joints();
  EpisodeSettings settings;
  settings.duration = 0.2;
  settings.stop_on_fall = false;
  settings.latency = 0.01;
  settings.sequential = true;
  Episode episode(robot);
  const std::vector<double> ctrl = FinalCtrl(episode, settings);
  for (size_t i = 0; i < joints.size(); ++i) {
    const int a = joints[i].actuator_id;
    EXPECT_NEAR(ctrl[a] - joints[i].standing, i < joints.size() / 2 ? 0.009 : 0.008, 1e-12)
        << joints[i].name;
  }
  // A trot feels it: the same gait, another walk.
  settings.duration = 1;
  settings.latency = 0;
  Trot a(*robot), b(*robot);
  const Metrics sequential = episode.Run(a, settings);
  settings.sequential = false;
  EXPECT_NE(sequential.torso_forward, episode.Run(b, settings).torso_forward);
}

TEST(Episode, InstabilityIsFlaggedNotACrash) {
  test::TinyOptions o;
  o.kp = 1e9;  // far too stiff for a 2 ms step
  o.force = 1e9;
  std::string toml = test::kTinyToml;
  toml.replace(toml.find("torque_nm = 0.5"), 15, "torque_nm = 1e9");
  const auto robot = Robot::FromStrings(test::TinyMjcf(o), toml);
  EpisodeSettings settings;
  settings.duration = 2;
  Episode episode(robot);
  Trot trot(*robot);
  const Metrics m = episode.Run(trot, settings);
  EXPECT_TRUE(m.unstable);
  EXPECT_EQ(m.unstable_reason.rfind("MuJoCo warning: bad qacc at t = ", 0), 0u)
      << m.unstable_reason;
  EXPECT_LT(m.duration, 2);
  const std::string json = m.ToJson().dump();  // finite: no NaN or inf reaches the JSON
  EXPECT_EQ(json.find("NaN"), std::string::npos);
  // The same Episode still works afterwards.
  Episode fine(Tiny());
  Hold hold;
  EXPECT_FALSE(fine.Run(hold, settings).unstable);
}

TEST(Episode, RandomizationChangesResultsDeterministically) {
  const auto robot = Tiny();
  EpisodeSettings settings;
  settings.duration = 1.5;
  Randomization r;
  r.friction_lo = 0.4, r.friction_hi = 1.2;
  r.mass_lo = 0.8, r.mass_hi = 1.2;
  r.gain_lo = 0.6, r.gain_hi = 1.4;
  r.latency_lo = 0, r.latency_hi = 0.06;
  ASSERT_TRUE(r.active());
  Episode episode(robot);
  Trot trot(*robot);
  const Metrics plain = episode.Run(trot, settings);
  Rng a(7), b(7), c(8);
  const Metrics ra = episode.Run(trot, settings, r, &a);
  const Metrics rb = episode.Run(trot, settings, r, &b);
  const Metrics rc = episode.Run(trot, settings, r, &c);
  ExpectSame(ra, rb);
  EXPECT_NE(ra.ToJson().dump(), rc.ToJson().dump());
  EXPECT_NE(ra.ToJson().dump(), plain.ToJson().dump());
  // The shared model is untouched: a plain episode after randomized ones is the same.
  ExpectSame(plain, episode.Run(trot, settings));
  EXPECT_THROW(episode.Run(trot, settings, r, nullptr), std::invalid_argument);
}

// A sagging supply (Randomization's torque) lowers every servo's stall torque: full drive and
// stall count against the sagged torque, heat against the rated one, and a run without it
// keeps its random stream.
TEST(Episode, SaggedSupplyLowersTheStallTorque) {
  const EpisodeSettings settings = TwoSecondsThrough();
  Hold hold;
  const auto robot = TooHeavyToStand();
  Episode episode(robot);
  Randomization half;
  half.torque_lo = half.torque_hi = 0.5;
  ASSERT_TRUE(half.active());
  Rng rng(1);
  const Metrics sagged = episode.Run(hold, settings, half, &rng);
  EXPECT_LE(sagged.peak_torque, 0.5 * test::TinyOptions{}.force + 1e-9);
  for (size_t i = 0; i < sagged.servo_heat.size(); ++i) {
    if (!robot->joints()[i].name.ends_with("_hip")) continue;
    EXPECT_GT(sagged.servo_limit_share[i], 0.95) << i;
    EXPECT_GT(sagged.servo_stall_share[i], 0.9) << i;
    EXPECT_NEAR(sagged.servo_heat[i], 0.25, 0.01) << i;  // (0.5 stall / rated stall)²
  }
  // A run without the sag draws the four multipliers it always drew, and no fifth.
  Randomization others;
  others.friction_lo = 0.5, others.friction_hi = 1.5;
  Randomization sag = others;
  sag.torque_lo = 0.8;
  Trot trot(*robot);
  auto next_draw = [&](const Randomization& r) {
    Rng rng(5);
    episode.Run(trot, settings, r, &rng);
    return rng.Uniform(0, 1);
  };
  auto after_draws = [](int k) {
    Rng rng(5);
    for (int i = 0; i < k; ++i) rng.Uniform(0, 1);
    return rng.Uniform(0, 1);
  };
  EXPECT_EQ(next_draw(others), after_draws(4));
  EXPECT_EQ(next_draw(sag), after_draws(5));
  EXPECT_THROW(
      [&] {
        Randomization bad;
        bad.torque_lo = 0;
        Rng r(1);
        episode.Run(hold, settings, bad, &r);
      }(),
      std::invalid_argument);
}

TEST(Episode, PerStepLoopDoesNotAllocate) {
  const auto robot = Tiny();
  Episode episode(robot);
  Trot trot(*robot);
  EpisodeSettings settings;
  Randomization r;
  r.latency_hi = 0.04;
  Rng rng(3);
  auto count = [&](double duration) {
    settings.duration = duration;
    const int64_t before = test::Allocations();
    episode.Run(trot, settings, r, &rng);
    return test::Allocations() - before;
  };
  count(0.5);  // warm up
  EXPECT_EQ(count(0.5), count(3.0));
}

// A curriculum's stage: the ranges pulled towards the nominal world (multipliers to 1,
// latency to 0) by the share asked; 0 is nominal physics.
TEST(RandomizationTest, NarrowedRangesMoveTowardsTheNominalWorld) {
  Randomization r;
  r.friction_lo = 0.5;
  r.friction_hi = 1.5;
  r.latency_lo = r.latency_hi = 0.04;
  r.torque_lo = 0.8;
  r.common = true;
  const Randomization half = r.Narrowed(0.5);
  EXPECT_DOUBLE_EQ(half.friction_lo, 0.75);
  EXPECT_DOUBLE_EQ(half.friction_hi, 1.25);
  EXPECT_DOUBLE_EQ(half.latency_hi, 0.02);
  EXPECT_DOUBLE_EQ(half.torque_lo, 0.9);
  EXPECT_TRUE(half.common);
  EXPECT_FALSE(r.Narrowed(0).active());
  EXPECT_EQ(r.Narrowed(1).friction_lo, 0.5);
  EXPECT_EQ(r.Narrowed(7).friction_hi, 1.5);  // clamped to the full ranges
}

}  // namespace
}  // namespace evogait
