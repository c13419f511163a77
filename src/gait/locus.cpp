// locus: seed 003's walk engine (after UNSW's rectangular locus): every foot follows a
// rectangle in its leg's sagittal plane and each 3-joint leg reaches it by inverse kinematics.
//
// How we read the paper (Table 1 names the 20 parameters; Fig. 6 only draws them):
// - Parameters 1-8 and 19-20 are shared by the left and right legs of the front or back pair
//   (section 2: "the values of the right and left legs are set the same"); 9-18 stand alone.
// - Shoulder height: the foot's depth below the shoulder (the point where the first two joint
//   axes meet) on the ground line. Step height: how far the foot lifts in swing. Step width:
//   the foot's lateral distance outwards from the shoulder. Forward factor: the locus centre's
//   forward offset from the shoulder (UNSW's ffO/bfO). Step length: the stroke on the ground.
// - Steps per second: locus cycles per second; each foot is on the ground half the cycle, so
//   the body speed is 2 x stroke x frequency, and the maximum forward speed caps the stroke at
//   v_max / (2 f).
// - Locus points (x1, y1, x2, y2) front and (x3, y3, x4, y4) back shift the two lifted corners
//   of the rectangle (x forward, y up): (x1, y1) the rear one where the foot lifts, (x2, y2)
//   the front one where it sets down. All zero is the plain rectangle.
// - The locus runs at constant speed along its outline: stance (front to rear on the ground)
//   half the cycle, swing (rear-up, forward, down) the other half. Trot: diagonal legs in
//   phase.
// - Lengths are in metres, bounds scaled by the leg's reach r (sum of its link lengths; AIBO
//   ERS-7: about 0.14 m): shoulder height [0.4, 1.0] r, step height [0, 0.3] r, width
//   [-0.2, 0.5] r, length [0, 0.8] r, locus points +-0.2 r, forward factor +-0.5 r; steps per
//   second [0.5, 4] Hz, maximum forward speed [0.02, 4 r/s]. The initial genome is the standing
//   pose's foot positions with a short, low step. Safe regions (seed 003 2.3.3, used by
//   directed-ga only): shoulder height [0.55, 0.95] r, step width >= -0.1 r, at most 3 steps
//   per second and 3 r/s, each widened to contain the initial value.
// IK: the foot position is a product of exponentials of the three joint rotations in the
// reference pose. The knee alone sets the shoulder-to-foot distance (a cosine equation); the
// first two joints then turn the foot onto the target (Paden-Kahan subproblem 2). Out-of-reach
// targets are moved along the ray from the shoulder to the nearest reachable distance.

#include <fmt/format.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "evogait/core/settings.hpp"
#include "evogait/gait/leg_kinematics.hpp"
#include "gait_internal.hpp"

namespace evogait {

using gait_internal::kPi;
using gait_internal::kTwoPi;
using gait_internal::Rotate;

namespace {

// The angle that turns a onto b about the unit axis w (Paden-Kahan subproblem 1).
double TurnAngle(const Eigen::Vector3d& w, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d ap = a - w * w.dot(a);
  const Eigen::Vector3d bp = b - w * w.dot(b);
  return std::atan2(w.dot(ap.cross(bp)), ap.dot(bp));
}

// The angle equal to x modulo 2 pi that is closest to near.
double Near(double x, double near) { return x + kTwoPi * std::round((near - x) / kTwoPi); }

}  // namespace

LegKinematics::LegKinematics(const Robot& robot, int leg_index, const std::string& gait_name) {
  const Leg& leg = robot.legs().at(leg_index);
  auto fail = [&](const std::string& what) {
    throw std::invalid_argument(
        fmt::format("{}: robot '{}' leg '{}' {}", gait_name, robot.name(), leg.name, what));
  };
  if (leg.joints.size() != 3) fail(fmt::format("has {} joints, needs 3", leg.joints.size()));
  if (leg.foot < 0) fail("has no foot");
  const mjModel* m = robot.model();
  for (int k = 0; k < 3; ++k) {
    const ActuatedJoint& j = robot.joints()[leg.joints[k]];
    if (m->jnt_type[j.joint_id] != mjJNT_HINGE)
      fail(fmt::format("joint '{}' is not a hinge", j.name));
    const gait_internal::JointFrame f = gait_internal::JointInTorso(robot, leg.joints[k]);
    axis_[k] = f.axis;
    point_[k] = f.anchor;
    ref_[k] = f.ref;
    lo_[k] = j.lo;
    hi_[k] = j.hi;
  }
  foot0_ = gait_internal::GeomInTorso(robot, robot.feet()[leg.foot]);
  // The shoulder: the closest points of the first two axes, which must meet.
  const Eigen::Vector3d n = axis_[0].cross(axis_[1]);
  const double nn = n.dot(n);
  if (nn < 1e-12) fail("has parallel first and second joint axes (needs rotator and abductor)");
  const Eigen::Vector3d d = point_[1] - point_[0];
  const double t0 = d.cross(axis_[1]).dot(n) / nn;
  const double t1 = d.cross(axis_[0]).dot(n) / nn;
  const Eigen::Vector3d c0 = point_[0] + axis_[0] * t0;
  const Eigen::Vector3d c1 = point_[1] + axis_[1] * t1;
  if ((c0 - c1).norm() > 1e-6) {
    fail(fmt::format("has first and second joint axes {:.4g} m apart; they must meet",
                     (c0 - c1).norm()));
  }
  shoulder_ = (c0 + c1) * 0.5;
  // Shoulder-to-foot distance over the knee's range (extremes at the ends or where the
  // distance's derivative vanishes).
  d_min_ = std::numeric_limits<double>::infinity();
  d_max_ = 0;
  auto dist = [&](double theta) {
    return (Rotate(axis_[2], theta, foot0_ - point_[2]) + point_[2] - shoulder_).norm();
  };
  const double lo = lo_[2] - ref_[2], hi = hi_[2] - ref_[2];
  std::vector<double> probes = {lo, hi};
  {
    const Eigen::Vector3d u = foot0_ - point_[2], v = shoulder_ - point_[2];
    const Eigen::Vector3d u_perp = u - axis_[2] * axis_[2].dot(u);
    const double a = v.dot(u_perp), b = v.dot(axis_[2].cross(u));
    const double alpha = std::atan2(b, a);
    for (int k = -3; k <= 3; ++k) {
      const double th = alpha + k * kPi;
      if (th > lo && th < hi) probes.push_back(th);
    }
  }
  for (double th : probes) {
    d_min_ = std::min(d_min_, dist(th));
    d_max_ = std::max(d_max_, dist(th));
  }
  reach_ = (point_[2] - shoulder_).norm() + (foot0_ - point_[2]).norm();
}

Eigen::Vector3d LegKinematics::Forward(const std::array<double, 3>& q) const {
  Eigen::Vector3d p = foot0_;
  for (int k = 2; k >= 0; --k) {
    p = Rotate(axis_[k], q[k] - ref_[k], p - point_[k]) + point_[k];
  }
  return p;
}

std::array<double, 3> LegKinematics::Inverse(const Eigen::Vector3d& target,
                                             const std::array<double, 3>& near) const {
  Eigen::Vector3d y = target - shoulder_;
  double delta = y.norm();
  if (delta < 1e-12) {
    y = {0, 0, -1};
    delta = 1;
  }
  // Knee: |R3(th) u + p3 - S| = delta  <=>  a cos th + b sin th = m - c0.
  const Eigen::Vector3d u = foot0_ - point_[2], v = shoulder_ - point_[2];
  const Eigen::Vector3d w3 = axis_[2];
  const Eigen::Vector3d u_perp = u - w3 * w3.dot(u);
  const double a = v.dot(u_perp), b = v.dot(w3.cross(u)), c0 = v.dot(w3 * w3.dot(u));
  const double m = 0.5 * (u.dot(u) + v.dot(v) - delta * delta);
  const double rho = std::hypot(a, b);
  double knee[2];
  int n_knee = 0;
  const double near3 = near[2] - ref_[2];
  if (rho < 1e-12) {
    knee[n_knee++] = near3;
  } else {
    const double alpha = std::atan2(b, a);
    const double c = std::acos(std::clamp((m - c0) / rho, -1.0, 1.0));
    knee[n_knee++] = alpha + c;
    knee[n_knee++] = alpha - c;
  }
  const double c12 = axis_[0].dot(axis_[1]);
  const Eigen::Vector3d n12 = axis_[0].cross(axis_[1]);
  std::array<double, 3> best{};
  double best_score = std::numeric_limits<double>::infinity();
  for (int i = 0; i < n_knee; ++i) {
    const double exact = Near(knee[i], near3);
    const double th3 = std::clamp(exact, lo_[2] - ref_[2], hi_[2] - ref_[2]);
    const double knee_out = std::abs(exact - th3);  // a clamped knee misses the distance
    const Eigen::Vector3d x = Rotate(w3, th3, u) + point_[2] - shoulder_;
    // The target moved along its ray to the distance this knee angle reaches.
    const Eigen::Vector3d yt = y * (x.norm() / delta);
    // Subproblem 2: R1(th1) R2(th2) x = yt, both axes through the shoulder.
    const double al = (axis_[0].dot(yt) - c12 * axis_[1].dot(x)) / (1 - c12 * c12);
    const double be = (axis_[1].dot(x) - c12 * axis_[0].dot(yt)) / (1 - c12 * c12);
    const double g2 = (x.dot(x) - al * al - be * be - 2 * al * be * c12) / n12.dot(n12);
    const double g = std::sqrt(std::max(0.0, g2));
    for (int s = -1; s <= 1; s += 2) {
      const Eigen::Vector3d z = axis_[0] * al + axis_[1] * be + n12 * (s * g);
      const double th2 = Near(TurnAngle(axis_[1], x, z), near[1] - ref_[1]);
      const double th1 = Near(TurnAngle(axis_[0], z, yt), near[0] - ref_[0]);
      const std::array<double, 3> q = {th1 + ref_[0], th2 + ref_[1], th3 + ref_[2]};
      double score = 100 * knee_out;
      for (int k = 0; k < 3; ++k) {
        const double out = std::max(0.0, std::max(lo_[k] - q[k], q[k] - hi_[k]));
        score += 100 * out + (q[k] - near[k]) * (q[k] - near[k]);
      }
      if (score < best_score) {
        best_score = score;
        best = q;
      }
    }
  }
  return best;
}

namespace {

struct Settings {
  static Settings FromJson(const nlohmann::json& j) {
    SettingsReader r("locus", j);
    r.Done();
    return {};
  }
};

// Per-leg facts the gait needs.
struct LegInfo {
  LegKinematics kin;
  bool front = false, left = false;
  std::array<int, 3> joints{};
  std::array<double, 3> standing{};
};

std::vector<LegInfo> Legs(const Robot& robot) {
  if (robot.legs().size() != 4) {
    throw std::invalid_argument(fmt::format(
        "locus: robot '{}' has {} legs, locus needs 4 legs of 3 joints (rotator, abductor, knee)",
        robot.name(), robot.legs().size()));
  }
  std::vector<LegInfo> legs;
  double mx = 0, my = 0;
  for (int l = 0; l < 4; ++l) {
    LegInfo info{LegKinematics(robot, l, "locus")};
    for (int k = 0; k < 3; ++k) {
      info.joints[k] = robot.legs()[l].joints[k];
      info.standing[k] = robot.joints()[info.joints[k]].standing;
    }
    mx += info.kin.shoulder()[0] / 4;
    my += info.kin.shoulder()[1] / 4;
    legs.push_back(info);
  }
  for (LegInfo& leg : legs) {
    leg.front = leg.kin.shoulder()[0] > mx;
    leg.left = leg.kin.shoulder()[1] > my;
  }
  int fronts = 0, lefts = 0;
  for (const LegInfo& leg : legs) {
    fronts += leg.front;
    lefts += leg.left;
  }
  if (fronts != 2 || lefts != 2) {
    throw std::invalid_argument(
        fmt::format("locus: robot '{}' legs are not two front and two back, two left and two right",
                    robot.name()));
  }
  return legs;
}

// Table 1, in order.
enum Index {
  kFrontHeight,
  kBackHeight,
  kFrontStepHeight,
  kBackStepHeight,
  kFrontWidth,
  kBackWidth,
  kFrontLength,
  kBackLength,
  kStepsPerSecond,
  kMaxSpeed,
  kFx1,
  kFy1,
  kFx2,
  kFy2,
  kBx3,
  kBy3,
  kBx4,
  kBy4,
  kFrontForward,
  kBackForward,
  kCount
};

class LocusController : public GaitController {
 public:
  struct LegPlan {
    LegKinematics kin;
    std::array<int, 3> joints;
    std::array<double, 3> last;  // previous solution: IK picks the branch closest to it
    Eigen::Vector3d neutral;     // centre of the locus on the ground line (torso frame)
    double half_length, height, phase;
    Eigen::Vector3d corner_back, corner_front;  // lifted corners, relative to neutral (x, 0, z)
  };
  LocusController(std::vector<double> standing, std::vector<LegPlan> legs, double frequency)
      : standing_(std::move(standing)), legs_(std::move(legs)), frequency_(frequency) {}

  static Eigen::Vector3d Lerp(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double s) {
    return a + (b - a) * s;
  }

  // The foot's point on the locus at cycle phase s, relative to the neutral point.
  static Eigen::Vector3d OnLocus(const LegPlan& p, double s) {
    const Eigen::Vector3d gf(p.half_length, 0, 0), gb(-p.half_length, 0, 0);
    if (s < 0.5) return Lerp(gf, gb, s / 0.5);  // stance: front to rear on the ground
    const double l1 = (p.corner_back - gb).norm(), l2 = (p.corner_front - p.corner_back).norm(),
                 l3 = (gf - p.corner_front).norm();
    const double total = l1 + l2 + l3;
    if (total < 1e-12) return gb;
    double d = (s - 0.5) / 0.5 * total;
    if (d < l1) return Lerp(gb, p.corner_back, d / l1);
    d -= l1;
    if (d < l2) return Lerp(p.corner_back, p.corner_front, d / l2);
    d -= l2;
    return l3 > 0 ? Lerp(p.corner_front, gf, std::min(1.0, d / l3)) : gf;
  }

  void Targets(const SensorReadings& sensors, std::span<double> targets) override {
    std::copy(standing_.begin(), standing_.end(), targets.begin());
    for (LegPlan& p : legs_) {
      const double s = gait_internal::CyclePhase(frequency_ * sensors.time + p.phase, 1.0);
      const Eigen::Vector3d target = p.neutral + OnLocus(p, s);
      p.last = p.kin.Inverse(target, p.last);
      for (int k = 0; k < 3; ++k) targets[p.joints[k]] = p.last[k];
    }
  }

  double period() const override { return frequency_ > 0 ? 1.0 / frequency_ : 0.0; }

 private:
  std::vector<double> standing_;
  std::vector<LegPlan> legs_;
  double frequency_;
};

class LocusGait : public Gait {
 public:
  const std::string& name() const override { return name_; }

  SearchSpace Space(const Robot& robot) const override {
    const std::vector<LegInfo> legs = Legs(robot);
    // Per pair (0 front, 1 back): reach and the standing foot's place relative to the shoulder.
    double r[2] = {0, 0}, h[2] = {0, 0}, w[2] = {0, 0}, f[2] = {0, 0};
    for (const LegInfo& leg : legs) {
      const int g = leg.front ? 0 : 1;
      const Eigen::Vector3d rel = leg.kin.Forward(leg.standing) - leg.kin.shoulder();
      r[g] += leg.kin.reach() / 2;
      h[g] += -rel[2] / 2;
      w[g] += (leg.left ? rel[1] : -rel[1]) / 2;
      f[g] += rel[0] / 2;
    }
    const double rm = 0.5 * (r[0] + r[1]);
    auto box = [](const std::string& name, double lo, double hi, double init) {
      return gait_internal::Param(name, lo, hi, std::clamp(init, lo, hi));
    };
    std::vector<Parameter> p(kCount);
    const char* pair[2] = {"front", "back"};
    for (int g = 0; g < 2; ++g) {
      const std::string n = pair[g];
      p[kFrontHeight + g] = box(n + "_shoulder_height_m", 0.4 * r[g], 1.0 * r[g], h[g]);
      p[kFrontStepHeight + g] = box(n + "_step_height_m", 0, 0.3 * r[g], 0.1 * r[g]);
      p[kFrontWidth + g] = box(n + "_step_width_m", -0.2 * r[g], 0.5 * r[g], w[g]);
      p[kFrontLength + g] = box(n + "_step_length_m", 0, 0.8 * r[g], 0.25 * r[g]);
      p[kFrontForward + g] = box(n + "_forward_factor_m", -0.5 * r[g], 0.5 * r[g], f[g]);
    }
    p[kStepsPerSecond] = box("steps_per_s_hz", 0.5, 4, 1.5);
    p[kMaxSpeed] = box("max_forward_speed_mps", 0.02, 4 * rm, 2 * rm);
    // Seed 003's safe regions (section 2.3.3, its invalid parameters (1)-(3)): shoulders so
    // high the legs straighten and jump or so low they drag, steps so narrow the legs rub the
    // body, and step rates and speeds beyond what the servos' torque follows. directed-ga keeps
    // its candidates inside them; `servo export` clamps into them. The bounds are our estimates at
    // the leg's scale; each contains the initial (standing) value, which is safe by definition.
    auto safe = [](Parameter& q, double lo, double hi) {
      q.safe_lo = std::clamp(std::min(lo, q.init), q.lo, q.hi);
      q.safe_hi = std::clamp(std::max(hi, q.init), q.lo, q.hi);
    };
    for (int g = 0; g < 2; ++g) {
      safe(p[kFrontHeight + g], 0.55 * r[g], 0.95 * r[g]);
      safe(p[kFrontWidth + g], -0.1 * r[g], 0.5 * r[g]);
    }
    safe(p[kStepsPerSecond], 0.5, 3.0);
    safe(p[kMaxSpeed], 0.02, 3 * rm);
    const char* pts[8] = {"front_x1_m", "front_y1_m", "front_x2_m", "front_y2_m",
                          "back_x3_m",  "back_y3_m",  "back_x4_m",  "back_y4_m"};
    for (int i = 0; i < 8; ++i) {
      const double rg = r[i < 4 ? 0 : 1];
      p[kFx1 + i] = box(pts[i], -0.2 * rg, 0.2 * rg, 0);
    }
    return SearchSpace(std::move(p));
  }

  std::unique_ptr<GaitController> Controller(const Robot& robot, const Genome& g) const override {
    Space(robot).CheckGenome(g);
    const double freq = g[kStepsPerSecond];
    std::vector<LocusController::LegPlan> plans;
    for (const LegInfo& leg : Legs(robot)) {
      const int o = leg.front ? 0 : 1;
      const int pts = leg.front ? kFx1 : kBx3;
      const double length = std::min(g[kFrontLength + o], g[kMaxSpeed] / (2 * freq));
      const double lift = g[kFrontStepHeight + o];
      const Eigen::Vector3d& s = leg.kin.shoulder();
      const double side = leg.left ? 1 : -1;
      LocusController::LegPlan plan{
          .kin = leg.kin,
          .joints = leg.joints,
          .last = leg.standing,
          .neutral = {s[0] + g[kFrontForward + o], s[1] + side * g[kFrontWidth + o],
                      s[2] - g[kFrontHeight + o]},
          .half_length = 0.5 * length,
          .height = lift,
          .phase = leg.front == leg.left ? 0.0 : 0.5,  // trot: diagonal legs in phase
          .corner_back = {-0.5 * length + g[pts], 0, lift + g[pts + 1]},
          .corner_front = {0.5 * length + g[pts + 2], 0, lift + g[pts + 3]},
      };
      plans.push_back(plan);
    }
    return std::make_unique<LocusController>(gait_internal::StandingPose(robot), std::move(plans),
                                             freq);
  }

 private:
  std::string name_ = "locus";
};

}  // namespace

std::unique_ptr<Gait> MakeLocusGait(const nlohmann::json& settings) {
  Settings::FromJson(settings);
  return std::make_unique<LocusGait>();
}

}  // namespace evogait
