// The episode's measurements (metrics.hpp names them). Definitions:
// - Forward is world +x (robots face +x in their MJCF), left is world +y; in live mode the
//   torso's heading at the start of the segment.
// - The state is sampled at the start of every control step and once at the end (after
//   settling, t = 0 is the first sample); series statistics are over these samples.
// - foot_forward (seed 002 eq. 2b, delta = max over feet of the foot's forward coordinate): the
//   largest forward displacement of a foot in ground contact, each foot measured from where it
//   stood at t = 0 (for a biped with its feet under the torso this is seed 002's delta; a
//   quadruped's front feet get no head start), at the last sample with any foot in contact.
// - roll, pitch, yaw: ZYX Euler angles of the torso quaternion, roll and yaw unwrapped;
//   population variances; theta = sqrt(var roll + var pitch + var yaw) (seed 002 eq. 2a).
// - A fall: torso origin below fall.min_torso_height above the floor, or its up axis more than
//   fall.max_tilt from vertical, at every sample for at least fall.min_duration; time_to_fall is
//   when that began. fall_direction: what a FallClassifier fed the accelerometer and gyro at
//   every sample says at that moment (seed 001 3.2), the robot's own account of the fall.
// - Standing: torso origin at least getup.stand_height_share of the standing height and tilt
//   within getup.upright_tilt at a sample; time_to_stand is when the last such unbroken stretch
//   began, stood_up when it reaches the last sample and lasted getup.hold.
// - energy = sum over MuJoCo steps of sum over servos |force * actuator velocity| * timestep;
//   cost_of_transport = energy / (total mass * 9.81 * torso_forward), 0 when torso_forward is
//   under 1 mm (no progress: a cost-of-transport fitness must look at the distance too).
// - servo_reversals: sign changes of a joint's velocity at the samples, ignoring speeds under
//   0.1 rad/s (a servo holding still jitters).
// - torque limit: a servo is at its limit in a MuJoCo step when |force| >= 0.98 * its torque.
//   A servo's full drive and stall count against the episode's torque (a sagged supply's), its
//   heat against the rated one, so that heat stays the motor's I²R whatever the supply.
// - foot_clearance: mean over completed swing phases (lift-off to touch-down) of the highest
//   lift of the foot geom's lowest point above the floor.
// - foot_slip_speed: mean over samples of a foot in contact at this and the previous sample of
//   the horizontal speed of the foot geom's centre.
// - non_foot_contact: share of samples with any robot geom other than a foot touching a geom of
//   the world body (the floor); low_torso_share: share under 0.5 * the standing height.

#include "metrics_accumulator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "geometry.hpp"

namespace evogait::sim {

namespace {

constexpr double kGravity = 9.81;
constexpr double kReversalDeadband = 0.1;  // rad/s
constexpr double kAtLimit = 0.98;

double Wrap(double a) {
  while (a > std::numbers::pi) a -= 2 * std::numbers::pi;
  while (a < -std::numbers::pi) a += 2 * std::numbers::pi;
  return a;
}

}  // namespace

MetricsAccumulator::MetricsAccumulator(const Robot& robot) : robot_(robot), classifier_(robot) {
  const size_t n = robot.joints().size(), nf = robot.feet().size();
  contact_samples_.resize(nf);
  prev_contact_.resize(nf);
  in_swing_.resize(nf);
  foot_start_x_.resize(nf);
  foot_prev_x_.resize(nf);
  foot_prev_y_.resize(nf);
  swing_peak_.resize(nf);
  vel_sign_.resize(n);
  at_limit_steps_.resize(n);
  heat_.resize(n);
  stalled_.resize(n);
}

void MetricsAccumulator::Start(const mjData* d, bool turned, double control_dt, double floor_z,
                               double timestep, double torque_scale) {
  cdt_ = control_dt;
  floor_z_ = floor_z;
  ts_ = timestep;
  at_limit_ = kAtLimit * torque_scale;
  const int torso = robot_.torso_body();
  x0_ = d->xpos[3 * torso];
  y0_ = d->xpos[3 * torso + 1];
  last_x_ = x0_;
  last_y_ = y0_;
  turned_ = turned;
  hx_ = 1;
  hy_ = 0;
  if (turned) {
    const double ax = d->xmat[9 * torso], ay = d->xmat[9 * torso + 3];
    const double norm = std::hypot(ax, ay);
    if (norm > 1e-6) {
      hx_ = ax / norm;
      hy_ = ay / norm;
    }
  }
  const std::vector<int>& feet = robot_.feet();
  for (size_t f = 0; f < feet.size(); ++f) {
    foot_start_x_[f] = Fwd(d->geom_xpos[3 * feet[f]], d->geom_xpos[3 * feet[f] + 1]);
    foot_prev_x_[f] = foot_start_x_[f];
    foot_prev_y_[f] = d->geom_xpos[3 * feet[f] + 1];
    prev_contact_[f] = 0;
    in_swing_[f] = 0;
    swing_peak_[f] = 0;
  }
  std::fill(contact_samples_.begin(), contact_samples_.end(), int64_t{0});
  std::fill(vel_sign_.begin(), vel_sign_.end(), int8_t{0});
  std::fill(at_limit_steps_.begin(), at_limit_steps_.end(), int64_t{0});
  std::fill(heat_.begin(), heat_.end(), 0.0);
  std::fill(stalled_.begin(), stalled_.end(), int64_t{0});
  last_z_ = last_t_ = last_tilt_ = 0;
  tracking_ = {};
  roll_ = pitch_ = yaw_ = height_ = {};
  roll_prev_ = yaw_prev_ = roll_unwrapped_ = yaw_unwrapped_ = yaw_start_ = 0;
  max_tilt_ = 0;
  classifier_ = FallClassifier(robot_);
  fell_ = down_ = false;
  fall_onset_ = -1;
  time_to_fall_ = 0;
  fall_direction_ = FallDirection::kNone;
  upright_since_ = -1;
  best_posture_ = final_posture_ = 0;
  samples_ = low_samples_ = non_foot_samples_ = 0;
  swings_ = slip_samples_ = 0;
  swing_sum_ = slip_sum_ = foot_forward_ = 0;
  reversals_ = physics_steps_ = 0;
  energy_ = peak_torque_ = 0;
}

void MetricsAccumulator::AddSample(const mjModel* m, const mjData* d, const SensorReadings& sensors,
                                   bool non_foot) {
  const bool first = samples_ == 0;
  const double t = sensors.time;
  const int torso = robot_.torso_body();
  const double standing_height = robot_.standing_height();

  // Attitude.
  const double* quat = d->xquat + 4 * torso;
  const double qw = quat[0], qx = quat[1], qy = quat[2], qz = quat[3];
  const double r = std::atan2(2 * (qw * qx + qy * qz), 1 - 2 * (qx * qx + qy * qy));
  const double p = std::asin(std::clamp(2 * (qw * qy - qz * qx), -1.0, 1.0));
  const double yw = std::atan2(2 * (qw * qz + qx * qy), 1 - 2 * (qy * qy + qz * qz));
  if (first) {
    roll_unwrapped_ = r;
    yaw_unwrapped_ = yaw_start_ = yw;
  } else {
    roll_unwrapped_ += Wrap(r - roll_prev_);
    yaw_unwrapped_ += Wrap(yw - yaw_prev_);
  }
  roll_prev_ = r;
  yaw_prev_ = yw;
  roll_.Add(roll_unwrapped_);
  pitch_.Add(p);
  yaw_.Add(yaw_unwrapped_);
  const double tilt = std::acos(std::clamp(d->xmat[9 * torso + 8], -1.0, 1.0));
  max_tilt_ = std::max(max_tilt_, tilt);

  // Position, and the moments for seed 001's eq. (5) (fitness "tracking"), each sample weighing
  // one control step; velocities by finite differences between samples.
  const double z = d->xpos[3 * torso + 2] - floor_z_;
  const double prev_x = last_x_, prev_y = last_y_, prev_z = first ? z : last_z_;
  last_x_ = d->xpos[3 * torso];
  last_y_ = d->xpos[3 * torso + 1];
  height_.Add(z);
  TrackingMoments& tm = tracking_;
  const double tx = Fwd(last_x_ - x0_, last_y_ - y0_), ty = Side(last_x_ - x0_, last_y_ - y0_);
  const double tz = z - standing_height;
  const double vx = !first ? Fwd(last_x_ - prev_x, last_y_ - prev_y) / cdt_ : 0.0;
  const double vy = !first ? Side(last_x_ - prev_x, last_y_ - prev_y) / cdt_ : 0.0;
  const double vz = !first ? (z - prev_z) / cdt_ : 0.0;
  tm.time += cdt_;
  tm.tt += t * t * cdt_;
  tm.xt += tx * t * cdt_;
  tm.xx += tx * tx * cdt_;
  tm.yy += ty * ty * cdt_;
  tm.zz += tz * tz * cdt_;
  tm.vx += vx * cdt_;
  tm.vxvx += vx * vx * cdt_;
  tm.vyvy += vy * vy * cdt_;
  tm.vzvz += vz * vz * cdt_;
  ++samples_;
  if (z < 0.5 * standing_height) ++low_samples_;
  if (non_foot) ++non_foot_samples_;

  AddFeet(m, d, sensors.foot_contact, first);

  for (size_t i = 0; i < sensors.qdot.size(); ++i) {
    const double v = sensors.qdot[i];
    const int8_t sign = v > kReversalDeadband ? 1 : (v < -kReversalDeadband ? -1 : 0);
    if (sign != 0) {
      if (vel_sign_[i] != 0 && sign != vel_sign_[i]) ++reversals_;
      vel_sign_[i] = sign;
    }
  }

  // Falls, and standing.
  classifier_.Update(cdt_, sensors.accel, sensors.gyro);
  const FallLimits& fall = robot_.fall();
  const bool down = z < fall.min_torso_height || tilt > fall.max_tilt;
  if (down) {
    if (fall_onset_ < 0) fall_onset_ = t;
    down_ = t - fall_onset_ >= fall.min_duration - 1e-9;
    if (!fell_ && down_) {
      fell_ = true;
      time_to_fall_ = fall_onset_;
      // The direction as the accelerometer says it (seed 001 3.2); a fall by height alone with
      // the filtered tilt under the limit is still classified by its larger component.
      fall_direction_ = Classify(classifier_.up());
    }
  } else {
    fall_onset_ = -1;
    down_ = false;
  }
  const GetupSettings& getup = robot_.getup();
  const bool upright =
      z >= getup.stand_height_share * standing_height && tilt <= getup.upright_tilt;
  if (!upright) {
    upright_since_ = -1;
  } else if (upright_since_ < 0) {
    upright_since_ = t;
  }
  last_t_ = t;
  last_tilt_ = tilt;
  last_z_ = z;
  const double posture = std::clamp(z / standing_height, 0.0, 1.0) * (1 + std::cos(tilt)) / 2;
  best_posture_ = std::max(best_posture_, posture);
  final_posture_ = posture;
}

void MetricsAccumulator::AddFeet(const mjModel* m, const mjData* d,
                                 std::span<const uint8_t> contact, bool first) {
  const std::vector<int>& feet = robot_.feet();
  bool any_contact = false;
  double best_forward = -std::numeric_limits<double>::infinity();
  for (size_t f = 0; f < feet.size(); ++f) {
    const int g = feet[f];
    const double fx = d->geom_xpos[3 * g], fy = d->geom_xpos[3 * g + 1];
    if (contact[f]) {
      ++contact_samples_[f];
      any_contact = true;
      best_forward = std::max(best_forward, Fwd(fx, fy) - foot_start_x_[f]);
      if (in_swing_[f]) {  // touch-down ends a swing
        swing_sum_ += swing_peak_[f];
        ++swings_;
        in_swing_[f] = 0;
      }
      if (prev_contact_[f] && !first) {
        slip_sum_ += std::hypot(fx - foot_prev_x_[f], fy - foot_prev_y_[f]) / cdt_;
        ++slip_samples_;
      }
    } else {
      const double lift = GeomLowestZ(m, d, g) - floor_z_;
      if (!in_swing_[f] && !first) {
        in_swing_[f] = 1;
        swing_peak_[f] = lift;
      } else if (in_swing_[f]) {
        swing_peak_[f] = std::max(swing_peak_[f], lift);
      }
    }
    prev_contact_[f] = contact[f];
    foot_prev_x_[f] = fx;
    foot_prev_y_[f] = fy;
  }
  if (any_contact) foot_forward_ = best_forward;
}

void MetricsAccumulator::AddPhysicsStep(const mjModel* m, const mjData* d) {
  ++physics_steps_;
  const std::vector<ActuatedJoint>& joints = robot_.joints();
  for (size_t i = 0; i < joints.size(); ++i) {
    const int a = joints[i].actuator_id;
    const double force = d->actuator_force[a];
    energy_ += std::abs(force * d->actuator_velocity[a]) * ts_;
    const double af = std::abs(force);
    peak_torque_ = std::max(peak_torque_, af);
    if (joints[i].torque > 0) {
      if (af >= at_limit_ * joints[i].torque) ++at_limit_steps_[i];
      const int dof = joints[i].dof_adr;
      const double motor = (force - m->dof_damping[dof] * d->qvel[dof]) / joints[i].torque;
      heat_[i] += motor * motor;
      if (std::abs(motor) >= at_limit_) ++stalled_[i];
    }
  }
}

double MetricsAccumulator::Forward() const { return Fwd(last_x_ - x0_, last_y_ - y0_); }

bool MetricsAccumulator::StoodAt(double t) const {
  return upright_since_ >= 0 && t - upright_since_ >= robot_.getup().hold - 1e-9;
}

void MetricsAccumulator::Finish(double planned_length, bool reached, Metrics* out) const {
  const std::vector<ActuatedJoint>& joints = robot_.joints();
  const size_t n = joints.size(), nf = robot_.feet().size();
  const double standing_height = robot_.standing_height();
  out->steps = physics_steps_;
  out->duration = static_cast<double>(physics_steps_) * ts_;
  out->fell = fell_;
  out->time_to_fall = fell_ ? time_to_fall_ : out->duration;
  out->fall_direction = fall_direction_;
  out->stood_up = StoodAt(last_t_);
  out->time_to_stand = out->stood_up ? upright_since_ : out->duration;
  out->final_height_share = standing_height > 0 ? last_z_ / standing_height : 0;
  out->final_uprightness = std::cos(last_tilt_);
  out->final_posture = final_posture_;
  out->best_posture = best_posture_;
  out->torso_forward = Forward();
  out->lateral_drift = Side(last_x_ - x0_, last_y_ - y0_);
  out->foot_forward = foot_forward_;
  out->mean_speed = out->duration > 0 ? out->torso_forward / out->duration : 0.0;
  // A segment that walked its distance took the time it took; any other ran the clock out.
  const double planned = reached ? out->duration : std::max(planned_length, out->duration);
  out->trial_speed = planned > 0 ? out->torso_forward / planned : 0.0;
  out->heading_change = yaw_unwrapped_ - yaw_start_;
  out->roll_mean = roll_.mean;
  out->roll_var = roll_.Var();
  out->pitch_mean = pitch_.mean;
  out->pitch_var = pitch_.Var();
  out->yaw_var = yaw_.Var();
  out->theta = std::sqrt(out->roll_var + out->pitch_var + out->yaw_var);
  out->max_tilt = max_tilt_;
  out->mean_torso_height = height_.mean;
  const double ns = static_cast<double>(std::max<int64_t>(samples_, 1));
  out->low_torso_share = static_cast<double>(low_samples_) / ns;
  out->non_foot_contact = static_cast<double>(non_foot_samples_) / ns;
  out->foot_contact_share.assign(nf, 0.0);
  for (size_t f = 0; f < nf; ++f) {
    out->foot_contact_share[f] = static_cast<double>(contact_samples_[f]) / ns;
  }
  out->energy = energy_;
  const double mg = robot_.total_mass() * kGravity;
  out->cost_of_transport =
      out->torso_forward > 1e-3 && mg > 0 ? out->energy / (mg * out->torso_forward) : 0.0;
  out->servo_reversals = reversals_;
  out->peak_torque = peak_torque_;
  double share_sum = 0;
  int limited = 0;
  out->servo_limit_share.assign(n, 0.0);
  out->servo_heat.assign(n, 0.0);
  out->servo_stall_share.assign(n, 0.0);
  out->torque_limit_share = 0;
  out->max_servo_heat = 0;
  // With no step every count is 0, and so is every share.
  const double steps = static_cast<double>(std::max<int64_t>(physics_steps_, 1));
  for (size_t i = 0; i < n; ++i) {
    if (joints[i].torque <= 0) continue;
    const double share = static_cast<double>(at_limit_steps_[i]) / steps;
    out->servo_limit_share[i] = share;
    out->servo_heat[i] = heat_[i] / steps;
    out->max_servo_heat = std::max(out->max_servo_heat, out->servo_heat[i]);
    out->servo_stall_share[i] = static_cast<double>(stalled_[i]) / steps;
    out->torque_limit_share = std::max(out->torque_limit_share, share);
    share_sum += share;
    ++limited;
  }
  out->mean_torque_limit_share = limited > 0 ? share_sum / limited : 0.0;
  out->foot_clearance = swings_ > 0 ? swing_sum_ / static_cast<double>(swings_) : 0.0;
  out->foot_slip_speed = slip_samples_ > 0 ? slip_sum_ / static_cast<double>(slip_samples_) : 0.0;
  out->tracking = tracking_;
  if (out->unstable) {
    // Whatever the diverged state says is meaningless: keep it finite for the JSON and the
    // fitness (which penalizes the flag).
    for (double* v : {&out->torso_forward,
                      &out->foot_forward,
                      &out->mean_speed,
                      &out->trial_speed,
                      &out->lateral_drift,
                      &out->heading_change,
                      &out->roll_mean,
                      &out->roll_var,
                      &out->pitch_mean,
                      &out->pitch_var,
                      &out->yaw_var,
                      &out->max_tilt,
                      &out->theta,
                      &out->mean_torso_height,
                      &out->energy,
                      &out->cost_of_transport,
                      &out->peak_torque,
                      &out->foot_clearance,
                      &out->foot_slip_speed,
                      &out->final_height_share,
                      &out->final_uprightness,
                      &out->final_posture,
                      &out->best_posture,
                      &out->max_servo_heat}) {
      if (!std::isfinite(*v)) *v = 0;
    }
    for (double& v : out->servo_heat) {
      if (!std::isfinite(v)) v = 0;
    }
  }
}

}  // namespace evogait::sim
