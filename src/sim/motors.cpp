#include "motors.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "robot_parts.hpp"

namespace evogait::sim {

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
    const bool hinge = m->jnt_type[j] == mjJNT_HINGE;
    const double span = m->jnt_limited[j] ? m->jnt_range[2 * j + 1] - m->jnt_range[2 * j]
                                          : (hinge ? 2 * std::numbers::pi : 1.0);
    const double error = std::clamp(0.1 * span, 0.05, 0.35);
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
    const double kp =
        servo.kp_given ? it->second.kp : std::min(limit / error, inertia * (0.5 / h) * (0.5 / h));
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
