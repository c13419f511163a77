#pragma once

// Torque motors driven as position servos (private to src/sim).

#include <mujoco/mujoco.h>

#include <map>
#include <string>
#include <vector>

namespace evogait::sim {

// For a bare model (robot folders keep their actuators as their robot.toml and recorded runs
// know them). Turns every torque motor of `m` (a <motor>, or a <general> with a fixed gain and no
// bias, on a hinge or slide joint) into the position servo evogait drives: force = kp (ctrl - q),
// clamped to the motor's torque limit, with kd as joint damping (integrated implicitly by MuJoCo,
// so the loop stays stable where an explicit one at the physics step would not) and the gear folded
// in (gear 1, the force is the joint torque). ctrl then is a joint angle, within the joint's range.
//
// The gains (seed-independent, a function of the model alone):
// - torque limit: the forcerange when force-limited, else the largest |ctrlrange| times |gear|;
// - kp = limit / 0.05, full torque at 0.05 rad (m for a slide) of error, at most I / h^2 so that
//   the spring's period stays above 2 pi physics steps h (I: the joint's diagonal of the mass
//   matrix at qpos0, armature included: the inertia it moves with every other joint held);
// - kd = 2 sqrt(kp I), critical damping of that inertia.
// `given` (a robot folder's [servo.joints.NAME] kp, kd, by joint name) replaces either gain of a
// joint; a gain of 0 or less there means "inferred". One line per motor goes to `said`, and
// what each got is returned in actuator order. Throws std::invalid_argument, prefixed with
// `where`, for a motor with neither a ctrlrange nor a forcerange (no torque limit to size the
// loop by).
struct MotorGains {
  double kp = 0;  // N·m/rad (N/m for a slide)
  double kd = 0;  // N·m·s/rad, added to the joint's damping
};
struct MotorServo {
  std::string actuator, joint;
  double limit = 0;    // N·m, the torque limit
  double error = 0;    // rad, the error at which the servo gives its full torque
  double inertia = 0;  // kg·m², the joint's diagonal of the mass matrix at qpos0
  MotorGains gains;
  bool kp_given = false, kd_given = false;
};
std::vector<MotorServo> ServosFromMotors(mjModel* m, const std::string& where,
                                         std::vector<std::string>* said,
                                         const std::map<std::string, MotorGains>& given = {});

// Whether actuator a is a torque motor ServosFromMotors converts.
bool IsTorqueMotor(const mjModel* m, int a);

}  // namespace evogait::sim
