#include "motors.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "robot_parts.hpp"

namespace evogait::sim {

namespace {

// The servo's proportional band: full torque at this error (rad, m for a slide). A pose held
// open-loop against gravity needs stiff joints: a biped's ankles hold its weight m g h per
// radian of lean only when kp exceeds it, and no balance controller helps them.
constexpr double kFullTorqueError = 0.05;

}  // namespace

bool IsTorqueMotor(const mjModel* m, int a) {
  if (m->actuator_trntype[a] != mjTRN_JOINT) return false;
  const int j = m->actuator_trnid[2 * a];
  if (m->jnt_type[j] != mjJNT_HINGE && m->jnt_type[j] != mjJNT_SLIDE) return false;
  return m->actuator_dyntype[a] == mjDYN_NONE && m->actuator_gaintype[a] == mjGAIN_FIXED &&
         m->actuator_biastype[a] == mjBIAS_NONE && m->actuator_gainprm[a * mjNGAIN] != 0;
}

std::vector<MotorServo> ServosFromMotors(mjModel* m, const std::string& where,
                                         std::vector<std::string>* said,
                                         const std::map<std::string, MotorGains>& given) {
  std::vector<MotorServo> out;
  mjData* d = nullptr;
  for (int a = 0; a < m->nu; ++a) {
    if (!IsTorqueMotor(m, a)) continue;
    const std::string name = ObjectName(m, mjOBJ_ACTUATOR, a);
    const int j = m->actuator_trnid[2 * a];
    const int dof = m->jnt_dofadr[j];
    // The torque per unit of ctrl: gain times gear.
    const double per_ctrl = std::abs(m->actuator_gainprm[a * mjNGAIN] * m->actuator_gear[6 * a]);
    double limit = 0;
    if (m->actuator_forcelimited[a]) {
      limit = std::max(std::abs(m->actuator_forcerange[2 * a]),
                       std::abs(m->actuator_forcerange[2 * a + 1])) *
              std::abs(m->actuator_gear[6 * a]);
    } else if (m->actuator_ctrllimited[a]) {
      limit = std::max(std::abs(m->actuator_ctrlrange[2 * a]),
                       std::abs(m->actuator_ctrlrange[2 * a + 1])) *
              per_ctrl;
    }
    if (!(limit > 0)) {
      throw std::invalid_argument(fmt::format(
          "{}: actuator '{}' is a <motor> with neither a ctrlrange nor a forcerange: its torque "
          "has no limit to size a position loop by",
          where, name));
    }
    if (!d) {
      d = mj_makeData(m);
      mj_forward(m, d);
    }
    const double inertia = d->qM[m->dof_Madr[dof]];
    const double error = kFullTorqueError;
    const double h = m->opt.timestep;
    MotorServo servo;
    servo.actuator = name;
    servo.joint = ObjectName(m, mjOBJ_JOINT, j);
    servo.limit = limit;
    servo.error = error;
    servo.inertia = inertia;
    const auto it = given.find(servo.joint);
    servo.kp_given = it != given.end() && it->second.kp > 0;
    servo.kd_given = it != given.end() && it->second.kd > 0;
    const double kp = servo.kp_given ? it->second.kp : std::min(limit / error, inertia / (h * h));
    const double kd = servo.kd_given ? it->second.kd : 2 * std::sqrt(kp * inertia);
    servo.gains = {kp, kd};

    m->actuator_gear[6 * a] = 1;
    m->actuator_gainprm[a * mjNGAIN] = kp;
    m->actuator_biastype[a] = mjBIAS_AFFINE;
    m->actuator_biasprm[a * mjNBIAS] = 0;
    m->actuator_biasprm[a * mjNBIAS + 1] = -kp;
    m->actuator_biasprm[a * mjNBIAS + 2] = 0;
    m->actuator_forcelimited[a] = 1;
    m->actuator_forcerange[2 * a] = -limit;
    m->actuator_forcerange[2 * a + 1] = limit;
    m->actuator_ctrllimited[a] = m->jnt_limited[j];
    m->actuator_ctrlrange[2 * a] = m->jnt_range[2 * j];
    m->actuator_ctrlrange[2 * a + 1] = m->jnt_range[2 * j + 1];
    m->dof_damping[dof] += kd;
    if (said) {
      said->push_back(fmt::format(
          "actuator '{}': a torque motor ({:.4g} N·m) driven as a position servo: kp {:.4g} "
          "N·m/rad{}, kd {:.4g} N·m·s/rad{} (inertia {:.3g} kg·m² below the joint)",
          name, limit, kp, servo.kp_given ? " (given)" : "", kd, servo.kd_given ? " (given)" : "",
          inertia));
    }
    out.push_back(std::move(servo));
  }
  if (d) mj_deleteData(d);
  return out;
}

}  // namespace evogait::sim
