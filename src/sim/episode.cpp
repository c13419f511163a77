// One episode: the robot placed in its standing pose on the floor, settled, then driven by a
// gait controller at the control rate while the metrics accumulate (metrics_accumulator.cpp
// defines them).
//
// Choices:
// - The state is sampled at the start of every control step and once at the end; the
//   controller reads the same sample.
// - start_lying: the standing pose turned so that robot.toml's [fall] up_on_front, up_on_back or
//   up_on_left torso axis points up (right: up_on_left mirrored) before it is put on the floor;
//   the settle then lets it come to rest lying. push: added to the free joint's linear velocity
//   at the start of the control step at push_time.
// - Targets are clipped to the joint ranges, rate-limited to the servo speeds and (quantize)
//   rounded to the servo's step, then delayed by the randomized latency in whole control steps
//   plus the fixed latency and, for sequential updates, servo i's i/n of a control step, both
//   at the physics step: the ring keeps as many control steps' commands as the longest delay
//   spans (one more to interpolate from), and every physics step sets each servo from the row
//   its delay points at.
// - unstable: NaN or |qvel| > 1e4 in the state, or a MuJoCo warning (bad qpos/qvel/qacc/ctrl,
//   contact or constraint buffer full); the episode stops there with the reason.

#include "evogait/sim/episode.hpp"

#include <fmt/format.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <string>

#include "geometry.hpp"
#include "imu.hpp"
#include "metrics_accumulator.hpp"
#include "randomize.hpp"

namespace evogait {

namespace {

constexpr double kMaxSpeed = 1e4;  // rad/s or m/s: beyond this the simulation has diverged

struct ModelDel {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDel {
  void operator()(mjData* d) const { mj_deleteData(d); }
};

// MuJoCo's default warning handler prints and appends to MUJOCO_LOG.TXT in the working
// directory; the episode reports warnings itself (Metrics::unstable), so keep it quiet unless
// the application installed its own handler.
void QuietWarnings() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (!mju_user_warning) mju_user_warning = [](const char*) {};
  });
}

std::string SizeMessage(const char* key, size_t got, int want) {
  return "simulation state: '" + std::string(key) + "' has " + std::to_string(got) +
         " values, the model needs " + std::to_string(want);
}

const char* WarningName(int w) {
  switch (w) {
    case mjWARN_BADQPOS:
      return "bad qpos";
    case mjWARN_BADQVEL:
      return "bad qvel";
    case mjWARN_BADQACC:
      return "bad qacc";
    case mjWARN_BADCTRL:
      return "bad ctrl";
    case mjWARN_CONTACTFULL:
      return "contact buffer full";
    case mjWARN_CNSTRFULL:
      return "constraint buffer full";
    default:
      return "warning";
  }
}

constexpr int kWatched[] = {mjWARN_BADQPOS, mjWARN_BADQVEL,     mjWARN_BADQACC,
                            mjWARN_BADCTRL, mjWARN_CONTACTFULL, mjWARN_CNSTRFULL};

// Whether MuJoCo warned (at time t); says so in `out`.
bool Warned(const mjData* d, double t, Metrics* out) {
  for (int w : kWatched) {
    if (d->warning[w].number > 0) {
      out->unstable = true;
      out->unstable_reason =
          std::string("MuJoCo warning: ") + WarningName(w) + " at t = " + std::to_string(t) + " s";
      return true;
    }
  }
  return false;
}

// Whether the state has diverged (at time t); says so in `out`.
bool Diverged(const mjModel* m, const mjData* d, double t, Metrics* out) {
  for (int i = 0; i < m->nq; ++i) {
    if (!std::isfinite(d->qpos[i])) {
      out->unstable = true;
      out->unstable_reason = "NaN in qpos at t = " + std::to_string(t) + " s";
      return true;
    }
  }
  for (int i = 0; i < m->nv; ++i) {
    if (!(std::abs(d->qvel[i]) <= kMaxSpeed)) {
      out->unstable = true;
      out->unstable_reason = "diverged: |qvel| beyond 1e4 at t = " + std::to_string(t) + " s";
      return true;
    }
  }
  return false;
}

std::string QuantizeRefusal(const Robot& robot) {
  return fmt::format(
      "episode.quantize: robot '{}' has no servo command step ({}); it needs a robot.toml "
      "[hardware] map with protocol ssc32, pwm or dynamixel2",
      robot.name(),
      robot.hardware().protocol.empty() ? "no [hardware] map"
                                        : "[hardware] protocol " + robot.hardware().protocol);
}

}  // namespace

struct Episode::Impl {
  explicit Impl(const Robot& robot) : metrics(robot) {}

  const mjModel* base = nullptr;
  std::unique_ptr<mjModel, ModelDel> randomized;  // made on the first randomized episode
  std::unique_ptr<mjData, DataDel> data;
  int free_qadr = -1;  // qpos address of the torso's free joint, -1 when fixed
  int free_vadr = -1;  // its qvel address
  double floor_z = 0;
  std::vector<int> foot_of_geom;     // per geom: index into feet, -1 when not a foot
  std::vector<uint8_t> robot_geom;   // per geom: belongs to the robot (not the world body)
  std::vector<int> servo_actuators;  // actuator ids of the robot's servos

  // Per-episode buffers, sized in the constructor (latency ring: on demand, outside the loop).
  std::vector<double> q, qdot, accel, gyro, targets, commanded, ring, ramp_from, initial;
  std::vector<int64_t> update_offset;  // per servo: physics steps after the control step
  std::vector<uint8_t> contact;
  sim::MetricsAccumulator metrics;
  sim::TorsoImu imu;         // for a model without an accelerometer or a gyro
  std::vector<double> pose;  // EpisodeSettings::pose, clamped; empty: the standing pose
  std::function<bool()> interrupt;

  // The standing pose with the lowest robot geom on the floor (qpos0's x, y and orientation),
  // or lying: that orientation turned (the shortest way) so that the torso axis robot.toml's
  // [fall] up_on_* names points up; a turn of 180° (a quadruped on its back) rolls about the
  // torso's forward axis.
  void PlaceStanding(const mjModel* m, mjData* d, const Robot& robot, FallDirection lying,
                     const std::vector<double>& pose) const {
    for (const ActuatedJoint& j : robot.joints()) d->qpos[j.qpos_adr] = j.standing;
    for (size_t i = 0; i < pose.size(); ++i) d->qpos[robot.joints()[i].qpos_adr] = pose[i];
    if (free_qadr < 0) return;
    if (lying != FallDirection::kNone) {
      const FallLimits& f = robot.fall();
      TorsoAxis up = lying == FallDirection::kFront  ? f.up_on_front
                     : lying == FallDirection::kBack ? f.up_on_back
                                                     : f.up_on_left;
      if (lying == FallDirection::kRight && up.axis == 1) up.sign = -up.sign;
      mjtNum* q0 = d->qpos + free_qadr + 3;
      mjtNum body[3] = {0, 0, 0}, a[3], forward[3];
      body[up.axis] = up.sign;
      mju_rotVecQuat(a, body, q0);  // that axis in the world, standing
      const mjtNum x[3] = {1, 0, 0};
      mju_rotVecQuat(forward, x, q0);
      // The rotation taking a to world z: about a x z by acos(a_z); for a biped's 90° turns this
      // is {sqrt(1/2), ±sqrt(1/2) about world x or y}, exactly.
      mjtNum axis[3] = {a[1], -a[0], 0};
      if (mju_norm3(axis) < 1e-9) std::copy(forward, forward + 3, axis);
      mju_normalize3(axis);
      const double c = std::clamp(a[2], -1.0, 1.0);
      const double cw = std::sqrt(0.5 * (1 + c)), sw = std::sqrt(0.5 * (1 - c));
      mjtNum turn[4] = {cw, sw * axis[0], sw * axis[1], sw * axis[2]};
      mjtNum q[4];
      mju_mulQuat(q, turn, q0);
      mju_normalize4(q);
      std::copy(q, q + 4, q0);
    }
    mj_kinematics(m, d);
    double lowest = std::numeric_limits<double>::infinity();
    for (int g = 0; g < m->ngeom; ++g) {
      if (robot_geom[g] && sim::Collides(m, g))
        lowest = std::min(lowest, sim::GeomLowestZ(m, d, g));
    }
    if (std::isfinite(lowest)) d->qpos[free_qadr + 2] -= lowest - floor_z;
  }

  // What the controller reads: foot contacts with the floor (geoms of the world body, over
  // d->ncon only), joint angles and speeds, the IMU (the model's sensors, or evogait's own at
  // the torso where the model has none). Returns whether anything but a foot touches the floor.
  bool ReadSensors(const mjModel* m, const mjData* d, const Robot& robot, double dt) {
    std::fill(contact.begin(), contact.end(), uint8_t{0});
    bool non_foot = false;
    for (int c = 0; c < d->ncon; ++c) {
      const int g1 = d->contact[c].geom1, g2 = d->contact[c].geom2;
      const bool w1 = !robot_geom[g1], w2 = !robot_geom[g2];
      if (w1 == w2) continue;  // world-world or robot self-contact
      const int f = foot_of_geom[w1 ? g2 : g1];
      if (f >= 0) {
        contact[f] = 1;
      } else {
        non_foot = true;
      }
    }
    const auto& joints = robot.joints();
    for (size_t i = 0; i < joints.size(); ++i) {
      q[i] = d->qpos[joints[i].qpos_adr];
      qdot[i] = d->qvel[joints[i].dof_adr];
    }
    if (robot.accelerometer_adr() >= 0) {
      const double* a = d->sensordata + robot.accelerometer_adr();
      std::copy(a, a + 3, accel.begin());
    }
    if (robot.gyro_adr() >= 0) {
      const double* g = d->sensordata + robot.gyro_adr();
      std::copy(g, g + 3, gyro.begin());
    }
    if (robot.accelerometer_adr() < 0 || robot.gyro_adr() < 0) {
      double a[3], g[3];
      imu.Read(m, d, dt, a, g);
      if (robot.accelerometer_adr() < 0) std::copy(a, a + 3, accel.begin());
      if (robot.gyro_adr() < 0) std::copy(g, g + 3, gyro.begin());
    }
    return non_foot;
  }

  // Control step k's targets (the controller's, in `targets`) as the servos are sent them:
  // clipped to the joint ranges, rate-limited to the servo speeds and, with `quantize`, rounded
  // to the servo's step inside its hard limits; kept as row k of the ring.
  void Command(int64_t k, int ring_rows, double cdt, const Robot& robot, bool quantize) {
    const auto& joints = robot.joints();
    const size_t n = joints.size();
    double* row = ring.data() + static_cast<size_t>(k % ring_rows) * n;
    for (size_t i = 0; i < n; ++i) {
      const ActuatedJoint& j = joints[i];
      double target = targets[i];
      if (!std::isfinite(target)) target = commanded[i];
      target = std::clamp(target, j.lo, j.hi);
      if (j.speed > 0) {
        const double step = j.speed * cdt;
        target = std::clamp(target, commanded[i] - step, commanded[i] + step);
      }
      if (quantize) {
        const HardwareMap& hw = robot.hardware();
        target = hw.Angle(i, std::round(hw.Command(i, target)));
      }
      commanded[i] = target;
      row[i] = target;
    }
  }

  // What the servos hold over physics step g of the gait (g = 0 its first): servo i the row of
  // the control step sent `delay` + update_offset[i] physics steps before (the start pose
  // before the first). Without latency or sequential updates that is row g / substeps.
  // With `interpolate`, the servo is on its way from the row before: (s + 1) / substeps of it
  // at the s-th physics step after the row arrived.
  void Apply(int64_t g, int substeps, int64_t delay, int ring_rows, bool interpolate,
             const Robot& robot, mjData* d) const {
    const auto& joints = robot.joints();
    const size_t n = joints.size();
    auto row = [&](int64_t r, size_t i) {
      return r < 0 ? initial[i] : ring[static_cast<size_t>(r % ring_rows) * n + i];
    };
    for (size_t i = 0; i < n; ++i) {
      const int64_t sent = g - delay - update_offset[i];
      double v = sent < 0 ? initial[i] : row(sent / substeps, i);
      if (interpolate && sent >= 0) {
        const double x = static_cast<double>(sent % substeps + 1) / substeps;
        const double from = row(sent / substeps - 1, i);
        v = from + x * (v - from);
      }
      d->ctrl[joints[i].actuator_id] = v;
    }
  }
};

Episode::Episode(std::shared_ptr<const Robot> robot) : robot_(std::move(robot)) {
  if (!robot_) throw std::invalid_argument("Episode: no robot");
  impl_ = std::make_unique<Impl>(*robot_);
  QuietWarnings();
  Impl& s = *impl_;
  const mjModel* m = robot_->model();
  s.base = m;
  s.data.reset(mj_makeData(m));
  if (!s.data) throw std::runtime_error("Episode: MuJoCo could not allocate mjData");
  for (int j = 0; j < m->njnt; ++j) {
    if (m->jnt_type[j] == mjJNT_FREE && m->jnt_bodyid[j] == robot_->torso_body()) {
      s.free_qadr = m->jnt_qposadr[j];
      s.free_vadr = m->jnt_dofadr[j];
    }
  }
  s.floor_z = sim::FloorZ(m);
  s.foot_of_geom.assign(m->ngeom, -1);
  for (size_t f = 0; f < robot_->feet().size(); ++f)
    s.foot_of_geom[robot_->feet()[f]] = static_cast<int>(f);
  s.robot_geom.assign(m->ngeom, 0);
  for (int g = 0; g < m->ngeom; ++g) s.robot_geom[g] = m->geom_bodyid[g] != 0;
  const size_t n = robot_->joints().size();
  for (const ActuatedJoint& j : robot_->joints()) s.servo_actuators.push_back(j.actuator_id);
  s.q.resize(n);
  s.qdot.resize(n);
  s.accel.resize(3);
  s.gyro.resize(3);
  s.targets.resize(n);
  s.commanded.resize(n);
  s.ramp_from.resize(n);
  s.initial.resize(n);
  s.update_offset.resize(n);
  s.contact.resize(robot_->feet().size());
}

Episode::~Episode() = default;

Metrics Episode::Run(GaitController& controller, const EpisodeSettings& settings,
                     const Randomization& randomization, Rng* rng, Trajectory* trajectory) {
  Impl& s = *impl_;
  const Robot& robot = *robot_;
  const auto& joints = robot.joints();
  const size_t n = joints.size();
  CheckEpisodeSettings(settings, robot);
  s.pose.clear();
  for (size_t i = 0; i < settings.pose.size(); ++i) {
    s.pose.push_back(std::clamp(settings.pose[i], joints[i].lo, joints[i].hi));
  }

  // The model: the shared one, or the private copy with this episode's physics.
  const mjModel* m = s.base;
  int latency_steps = 0;
  double torque_scale = 1;
  if (randomization.active()) {
    if (!rng) throw std::invalid_argument("episode: randomized physics needs an Rng");
    const sim::PhysicsDraw draw = sim::DrawPhysics(randomization, *rng);
    if (!s.randomized) {
      s.randomized.reset(mj_copyModel(nullptr, s.base));
      if (!s.randomized) throw std::runtime_error("Episode: MuJoCo could not copy the model");
    }
    sim::ApplyPhysics(draw, s.base, s.servo_actuators, s.randomized.get());
    m = s.randomized.get();
    latency_steps = static_cast<int>(std::lround(draw.latency / settings.control_dt));
    torque_scale = draw.torque_scale;
  }
  mjData* d = s.data.get();

  const double ts = m->opt.timestep;
  const int substeps = std::max(1, static_cast<int>(std::lround(settings.control_dt / ts)));
  const double cdt = substeps * ts;
  const int64_t control_steps = static_cast<int64_t>(std::ceil(settings.duration / cdt - 1e-9));
  // Each servo's delay in physics steps: the latency (randomized in whole control steps, the
  // fixed one at the physics step) and, for sequential updates, its place in the sweep.
  const int64_t delay = static_cast<int64_t>(latency_steps) * substeps +
                        static_cast<int64_t>(std::lround(settings.latency / ts));
  int64_t max_offset = 0;
  for (size_t i = 0; i < n; ++i) {
    s.update_offset[i] =
        settings.sequential ? static_cast<int64_t>(i) * substeps / static_cast<int64_t>(n) : 0;
    max_offset = std::max(max_offset, s.update_offset[i]);
  }
  const int ring_rows = static_cast<int>((delay + max_offset + substeps - 1) / substeps) + 1 +
                        (settings.interpolate ? 1 : 0);
  s.ring.resize(static_cast<size_t>(ring_rows) * n);
  // Without interpolation, sequential updates or a delay off the control step, what the servos
  // hold changes only at a control step's first physics step.
  const bool every_physics_step = settings.interpolate || max_offset > 0 || delay % substeps != 0;

  Metrics out;
  out.foot_contact_share.assign(robot.feet().size(), 0.0);
  int frames = 0;
  if (trajectory) {
    trajectory->dt = settings.record_dt;
    const size_t max_frames =
        static_cast<size_t>(std::ceil(settings.duration / settings.record_dt)) + 2;
    trajectory->time.assign(max_frames, 0.0);
    trajectory->fallen.assign(max_frames, 0);
    trajectory->qpos.resize(max_frames);
    for (auto& row : trajectory->qpos) row.assign(m->nq, 0.0);
  }

  if (settings.from_current) {
    // Go on from where the simulation is: the servos hold what they were last told; the
    // warnings of earlier segments are theirs. mj_forward recomputes every derived quantity
    // from the state, so a state restored from a checkpoint goes on bit for bit.
    for (size_t i = 0; i < n; ++i) s.commanded[i] = d->ctrl[joints[i].actuator_id];
    for (int w : kWatched) d->warning[w].number = 0;
  } else {
    // Reset, stand, settle.
    mj_resetData(m, d);
    s.PlaceStanding(m, d, robot, settings.start_lying, s.pose);
    for (size_t i = 0; i < n; ++i) {
      s.commanded[i] = s.pose.empty() ? joints[i].standing : s.pose[i];
      d->ctrl[joints[i].actuator_id] = s.commanded[i];
    }
  }
  std::copy(s.commanded.begin(), s.commanded.end(), s.initial.begin());
  mj_forward(m, d);

  const int64_t settle_steps =
      settings.from_current ? 0 : static_cast<int64_t>(std::lround(settings.settle / ts));
  for (int64_t i = 0; i < settle_steps; ++i) {
    if (i % 256 == 0 && s.interrupt && s.interrupt()) throw EpisodeInterrupted();
    mj_step(m, d);
    if (Warned(d, -settings.settle + (i + 1) * ts, &out)) break;
  }
  if (!out.unstable) Diverged(m, d, 0, &out);
  if (out.unstable) return out;

  // The gait.
  s.imu.Reset(s.free_qadr, s.free_vadr);
  s.metrics.Start(d, settings.from_current, cdt, s.floor_z, ts, torque_scale);
  const int64_t push_step = static_cast<int64_t>(std::ceil(settings.push_time / cdt - 1e-9));
  const bool pushing = settings.push[0] != 0 || settings.push[1] != 0 || settings.push[2] != 0;
  SensorReadings sensors;
  sensors.q = s.q;
  sensors.qdot = s.qdot;
  sensors.accel = s.accel;
  sensors.gyro = s.gyro;
  sensors.foot_contact = s.contact;
  double next_frame = 0;
  bool reached = false;
  for (int64_t k = 0;; ++k) {
    const double t = static_cast<double>(k) * cdt;
    const bool non_foot = s.ReadSensors(m, d, robot, k == 0 ? 0.0 : cdt);
    sensors.time = t;
    s.metrics.AddSample(m, d, sensors, non_foot);
    if (trajectory && t + 1e-12 >= next_frame &&
        frames < static_cast<int>(trajectory->time.size())) {
      trajectory->time[frames] = t;
      trajectory->fallen[frames] = s.metrics.down() ? 1 : 0;
      std::copy(d->qpos, d->qpos + m->nq, trajectory->qpos[frames].begin());
      ++frames;
      next_frame += settings.record_dt;
    }
    reached = settings.stop_distance > 0 && s.metrics.Forward() >= settings.stop_distance;
    const bool stood = settings.stop_on_stand && s.metrics.StoodAt(t);
    if (k >= control_steps || (s.metrics.fell() && settings.stop_on_fall) || reached || stood) {
      break;
    }

    if (s.interrupt && s.interrupt()) throw EpisodeInterrupted();
    std::copy(s.commanded.begin(), s.commanded.end(), s.targets.begin());
    controller.Targets(sensors, s.targets);
    if (settings.ramp > 0 && t < settings.ramp) {
      // From the pose the gait began in into the gait, as `servo export` starts the hardware.
      if (k == 0) std::copy(s.commanded.begin(), s.commanded.end(), s.ramp_from.begin());
      const double x = RampShare(t, settings.ramp);
      for (size_t i = 0; i < n; ++i) {
        s.targets[i] = s.ramp_from[i] + x * (s.targets[i] - s.ramp_from[i]);
      }
    }
    s.Command(k, ring_rows, cdt, robot, settings.quantize);
    if (pushing && k == push_step && s.free_vadr >= 0) {
      for (int i = 0; i < 3; ++i) d->qvel[s.free_vadr + i] += settings.push[i];
    }

    bool bad = false;
    for (int sub = 0; sub < substeps && !bad; ++sub) {
      if (sub == 0 || every_physics_step) {
        s.Apply(k * substeps + sub, substeps, delay, ring_rows, settings.interpolate, robot, d);
      }
      mj_step(m, d);
      s.metrics.AddPhysicsStep(m, d);
      bad = Warned(d, t + (sub + 1) * ts, &out);
    }
    if (bad || Diverged(m, d, t + cdt, &out)) break;
  }

  s.metrics.Finish(settings.duration, reached, &out);
  if (trajectory) {
    trajectory->time.resize(frames);
    trajectory->fallen.resize(frames);
    trajectory->qpos.resize(frames);
  }
  return out;
}

void CheckEpisodeSettings(const EpisodeSettings& e, const Robot& robot) {
  const size_t n = robot.joints().size();
  if (!(e.duration >= 0) || !(e.control_dt > 0) || !(e.settle >= 0) ||
      (e.record && !(e.record_dt > 0))) {
    throw std::invalid_argument(
        "episode: duration and settle must be >= 0, control_dt and record_dt > 0");
  }
  if (!(e.latency >= 0 && e.latency <= 1)) {
    throw std::invalid_argument(
        fmt::format("episode: latency must be in [0, 1] s, got {}", e.latency));
  }
  if (e.quantize && (robot.hardware().protocol.empty() || robot.hardware().protocol == "angles")) {
    throw std::invalid_argument(QuantizeRefusal(robot));
  }
  if (!e.pose.empty() && e.pose.size() != n) {
    throw std::invalid_argument("episode: the pose has " + std::to_string(e.pose.size()) +
                                " angles, the robot " + std::to_string(n) + " actuated joints");
  }
}

double RampShare(double t, double ramp) {
  if (!(ramp > 0) || t >= ramp) return 1;
  if (t <= 0) return 0;
  return 0.5 - 0.5 * std::cos(std::numbers::pi * t / ramp);
}

void Episode::set_interrupt(std::function<bool()> interrupt) {
  impl_->interrupt = std::move(interrupt);
}

nlohmann::json Episode::SaveState() const {
  const mjModel* m = impl_->base;
  const mjData* d = impl_->data.get();
  auto vec = [](const mjtNum* p, int size) { return std::vector<double>(p, p + size); };
  return {{"time", d->time},
          {"qpos", vec(d->qpos, m->nq)},
          {"qvel", vec(d->qvel, m->nv)},
          {"act", vec(d->act, m->na)},
          {"ctrl", vec(d->ctrl, m->nu)},
          {"qacc_warmstart", vec(d->qacc_warmstart, m->nv)}};
}

void Episode::RestoreState(const nlohmann::json& state) {
  const mjModel* m = impl_->base;
  mjData* d = impl_->data.get();
  auto read = [&](const char* key, mjtNum* p, int size) {
    const std::vector<double> v = state.at(key).get<std::vector<double>>();
    if (static_cast<int>(v.size()) != size) {
      throw std::invalid_argument(SizeMessage(key, v.size(), size));
    }
    std::copy(v.begin(), v.end(), p);
  };
  mj_resetData(m, d);
  d->time = state.at("time").get<double>();
  read("qpos", d->qpos, m->nq);
  read("qvel", d->qvel, m->nv);
  read("act", d->act, m->na);
  read("ctrl", d->ctrl, m->nu);
  read("qacc_warmstart", d->qacc_warmstart, m->nv);
  // Positions only: mj_forward here would run the constraint solver once more from the warm
  // start than the session never interrupted did (Run's own mj_forward does it once).
  mj_kinematics(m, d);
}

std::array<double, 3> Episode::TorsoPosition() const {
  const mjData* d = impl_->data.get();
  const int t = robot_->torso_body();
  return {d->xpos[3 * t], d->xpos[3 * t + 1], d->xpos[3 * t + 2]};
}

}  // namespace evogait
