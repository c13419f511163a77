// Torque motors driven as position servos: the gains by the rule motors.hpp writes down, gains
// given per joint, and a torque-motor biped that holds its keyframe pose on its own feet.

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "evogait/sim/robot.hpp"
#include "hold_standing.hpp"

namespace evogait {
namespace {

// A 40 cm biped of torque motors (hip pitch and roll, knee, ankle pitch per leg; gear 10,
// ctrl in [-1, 1]), flat box feet, no sensors, its standing pose in a keyframe: the way
// torque-controlled humanoids are published for learning.
constexpr const char* kTorqueBiped = R"(<mujoco model="torque_biped">
  <compiler angle="degree" autolimits="true"/>
  <option timestep="0.002"/>
  <default>
    <joint damping="0.05" armature="0.005"/>
    <motor gear="10" ctrlrange="-1 1"/>
    <geom friction="1 0.005 0.0001"/>
  </default>
  <worldbody>
    <geom name="floor" type="plane" size="5 5 0.1"/>
    <body name="pelvis" pos="0 0 0.42">
      <freejoint/>
      <geom type="box" size="0.05 0.09 0.04" mass="2"/>
      <body name="chest" pos="0 0 0.12"><geom name="chest" type="box" size="0.05 0.1 0.08" mass="2"/></body>
      LEGS
    </body>
  </worldbody>
  <actuator>ACTUATORS</actuator>
  <keyframe><key name="home" qpos="0 0 0.4 1 0 0 0 POSE"/></keyframe>
</mujoco>
)";

std::string TorqueBiped() {
  std::string legs, actuators, pose;
  for (const auto& [side, y] : {std::pair{"L", 0.06}, std::pair{"R", -0.06}}) {
    const std::string s = side;
    legs += "<body name=\"" + s + "_thigh\" pos=\"0 " + std::to_string(y) + " -0.04\">" +
            "<joint name=\"" + s + "_hip_roll\" axis=\"1 0 0\" range=\"-30 30\"/>" +
            "<joint name=\"" + s + "_hip_pitch\" axis=\"0 1 0\" range=\"-90 60\"/>" +
            "<geom type=\"capsule\" fromto=\"0 0 0 0 0 -0.17\" size=\"0.02\" mass=\"0.5\"/>" +
            "<body name=\"" + s + "_shin\" pos=\"0 0 -0.17\">" + "<joint name=\"" + s +
            "_knee\" axis=\"0 1 0\" range=\"0 120\"/>" +
            "<geom type=\"capsule\" fromto=\"0 0 0 0 0 -0.17\" size=\"0.018\" mass=\"0.4\"/>" +
            "<body name=\"" + s + "_foot\" pos=\"0 0 -0.17\">" + "<joint name=\"" + s +
            "_ankle\" axis=\"0 1 0\" range=\"-45 45\"/>" + "<geom name=\"" + s +
            "_sole\" type=\"box\" pos=\"0.02 0 -0.02\" size=\"0.07 0.035 0.01\" mass=\"0.2\"/>" +
            "</body></body></body>";
    for (const char* j : {"_hip_roll", "_hip_pitch", "_knee", "_ankle"}) {
      actuators += "<motor name=\"" + s + j + "\" joint=\"" + s + j + "\"/>";
    }
    pose += " 0 -0.2 0.4 -0.2";  // radians: a slight crouch, the feet flat
  }
  std::string xml = kTorqueBiped;
  xml.replace(xml.find("LEGS"), 4, legs);
  xml.replace(xml.find("ACTUATORS"), 9, actuators);
  xml.replace(xml.find("POSE"), 4, pose.substr(1));
  return xml;
}

// kp = limit / 0.05 rad, within the stability bound I / h^2; kd = 2 sqrt(kp I) on top of the
// joint's own damping; gear folded in.
TEST(Motors, GainsFollowTheRule) {
  std::vector<std::string> said;
  const auto robot = Robot::FromModelString(TorqueBiped(), "torque_biped", &said);
  const mjModel* m = robot->model();
  ASSERT_EQ(robot->joints().size(), 8u);
  mjData* d = mj_makeData(m);
  mj_forward(m, d);
  for (const ActuatedJoint& j : robot->joints()) {
    const int a = j.actuator_id;
    const double inertia = d->qM[m->dof_Madr[j.dof_adr]];
    const double kp = std::min(10 / 0.05, inertia / (0.002 * 0.002));
    EXPECT_DOUBLE_EQ(m->actuator_gainprm[a * mjNGAIN], kp) << j.name;
    EXPECT_EQ(m->actuator_biasprm[a * mjNBIAS + 1], -m->actuator_gainprm[a * mjNGAIN]);
    EXPECT_EQ(m->actuator_gear[6 * a], 1.0);
    EXPECT_EQ(j.torque, 10.0);
    EXPECT_NEAR(m->dof_damping[j.dof_adr], 0.05 + 2 * std::sqrt(kp * inertia), 1e-9) << j.name;
  }
  mj_deleteData(d);
  EXPECT_EQ(std::count_if(said.begin(), said.end(),
                          [](const std::string& s) { return s.find("a torque motor") != s.npos; }),
            8);
}

// A torque-motor biped stands on its own feet in its keyframe pose, its motors holding it.
TEST(Motors, ATorqueBipedHoldsItsPose) {
  const auto robot = Robot::FromModelString(TorqueBiped(), "torque_biped");
  EXPECT_EQ(robot->standing_source(), "keyframe 'home'");
  ASSERT_EQ(robot->feet().size(), 2u);
  EXPECT_EQ(robot->mirror().size(), 4u);
  const Metrics metrics = test::HoldStandingFor(robot, 3.0);
  EXPECT_FALSE(metrics.unstable) << metrics.unstable_reason;
  EXPECT_FALSE(metrics.fell);
  EXPECT_LT(metrics.non_foot_contact, 0.01);
}

}  // namespace
}  // namespace evogait
