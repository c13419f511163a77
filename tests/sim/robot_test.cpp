#include "evogait/sim/robot.hpp"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <stdexcept>
#include <string>

#include "../test_util.hpp"
#include "test_models.hpp"

namespace evogait {
namespace {

constexpr double kDeg = std::numbers::pi / 180;

TEST(Robot, LoadsAndResolvesEveryName) {
  const auto robot = Robot::FromStrings(test::TinyMjcf(), test::kTinyToml);
  const mjModel* m = robot->model();
  EXPECT_EQ(robot->name(), "tiny");
  EXPECT_EQ(robot->torso_body(), mj_name2id(m, mjOBJ_BODY, "torso"));
  EXPECT_EQ(robot->accelerometer_adr(), m->sensor_adr[mj_name2id(m, mjOBJ_SENSOR, "torso_accel")]);
  EXPECT_EQ(robot->gyro_adr(), m->sensor_adr[mj_name2id(m, mjOBJ_SENSOR, "torso_gyro")]);
  ASSERT_EQ(robot->joints().size(), 8u);
  const ActuatedJoint& knee = robot->joints()[robot->JointIndex("rl_knee")];
  EXPECT_EQ(knee.name, "rl_knee");
  EXPECT_EQ(knee.joint_id, mj_name2id(m, mjOBJ_JOINT, "rl_knee"));
  EXPECT_EQ(knee.actuator_id, mj_name2id(m, mjOBJ_ACTUATOR, "rl_knee"));
  EXPECT_EQ(knee.qpos_adr, m->jnt_qposadr[knee.joint_id]);
  EXPECT_EQ(knee.dof_adr, m->jnt_dofadr[knee.joint_id]);
  EXPECT_NEAR(knee.lo, -90 * kDeg, 1e-12);
  EXPECT_NEAR(knee.hi, 90 * kDeg, 1e-12);
  EXPECT_NEAR(knee.standing, -40 * kDeg, 1e-12);
  EXPECT_DOUBLE_EQ(knee.torque, 0.5);
  EXPECT_NEAR(knee.speed, 400 * kDeg, 1e-12);
  EXPECT_EQ(robot->JointIndex("nope"), -1);
  ASSERT_EQ(robot->feet().size(), 4u);
  EXPECT_EQ(robot->feet()[2], mj_name2id(m, mjOBJ_GEOM, "rl_foot"));
  ASSERT_EQ(robot->legs().size(), 4u);
  EXPECT_EQ(robot->legs()[3].name, "rear_right");
  EXPECT_EQ(robot->legs()[3].foot, 3);
  EXPECT_EQ(robot->legs()[3].joints,
            (std::vector<int>{robot->JointIndex("rr_hip"), robot->JointIndex("rr_knee")}));
  ASSERT_EQ(robot->mirror().size(), 2u);
  EXPECT_EQ(robot->mirror()[1].left, robot->JointIndex("fl_knee"));
  EXPECT_EQ(robot->mirror()[1].right, robot->JointIndex("fr_knee"));
  EXPECT_EQ(robot->mirror()[1].sign, 1);
  EXPECT_DOUBLE_EQ(robot->standing_height(), 0.13);
  EXPECT_DOUBLE_EQ(robot->fall().min_torso_height, 0.05);
  EXPECT_NEAR(robot->fall().max_tilt, 60 * kDeg, 1e-12);
  EXPECT_DOUBLE_EQ(robot->fall().min_duration, 0.2);
  EXPECT_EQ(robot->defaults().gait, "oscillator");
  EXPECT_NEAR(robot->total_mass(), 0.5 + 4 * (0.04 + 0.03 + 0.01), 1e-9);
  EXPECT_EQ(robot->imu().up_axis, 2);
  EXPECT_EQ(robot->toml_text(), test::kTinyToml);
}

TEST(Robot, MjcfErrorCarriesMujocoMessageAndFile) {
  const std::string err = test::RobotError(
      test::Replace(test::TinyMjcf(), "type=\"box\"", "type=\"boxx\""), test::kTinyToml);
  EXPECT_EQ(err.rfind("model.xml: MuJoCo: ", 0), 0u) << err;
  EXPECT_NE(err.find("boxx"), std::string::npos) << err;
}

// Writes the tiny robot to a temporary folder.
struct TempRobot {
  std::filesystem::path dir;
  explicit TempRobot(const std::string& toml = test::kTinyToml,
                     const std::string& mjcf = test::TinyMjcf()) {
    dir = std::filesystem::temp_directory_path() /
          ("evogait_robot_test_" + std::to_string(reinterpret_cast<uintptr_t>(this)));
    std::filesystem::create_directories(dir / "robots" / "tiny");
    std::ofstream(dir / "robots" / "tiny" / "model.xml") << mjcf;
    std::ofstream(dir / "robots" / "tiny" / "robot.toml") << toml;
    std::filesystem::create_directories(dir / "robots" / "empty");  // no robot.toml: not listed
  }
  ~TempRobot() { std::filesystem::remove_all(dir); }
};

TEST(Robot, LoadsFromPathAndByBuiltInName) {
  TempRobot t;
  const auto by_path = Robot::Load((t.dir / "robots" / "tiny" / "robot.toml").string());
  EXPECT_EQ(by_path->name(), "tiny");
  EXPECT_EQ(by_path->joints().size(), 8u);
  EXPECT_EQ(by_path->model_text(), test::TinyMjcf());

  const char* old = std::getenv("EVOGAIT_DATA");
  const std::string saved = old ? old : "";
  setenv("EVOGAIT_DATA", t.dir.c_str(), 1);
  EXPECT_EQ(Robot::BuiltIn(), std::vector<std::string>{"tiny"});
  EXPECT_EQ(Robot::Load("tiny")->name(), "tiny");
  try {
    Robot::Load("tinyy");
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "unknown robot 'tinyy' (built-in: tiny); did you mean 'tiny'?");
  }
  // A folder of the built-in's name in the working folder does not shadow it; ./tiny names it.
  {
    std::filesystem::create_directories(t.dir / "work" / "tiny");
    test::InFolder work(t.dir / "work");
    EXPECT_EQ(Robot::Load("tiny")->joints().size(), 8u);
    EXPECT_THROW(Robot::Load("./tiny"), std::invalid_argument);  // the empty folder
  }
  if (old)
    setenv("EVOGAIT_DATA", saved.c_str(), 1);
  else
    unsetenv("EVOGAIT_DATA");
}

TEST(Robot, MjcfErrorFromFileNamesTheFile) {
  TempRobot t(test::kTinyToml, "<mujoco><worldbody><body></mujoco>");
  const auto file = t.dir / "robots" / "tiny" / "robot.toml";
  try {
    Robot::Load(file.string());
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    const std::string prefix = (t.dir / "robots" / "tiny" / "model.xml").string() + ": MuJoCo: ";
    EXPECT_EQ(std::string(e.what()).rfind(prefix, 0), 0u) << e.what();
  }
}

TEST(Robot, FromModelInfersTorsoJointsAndFeet) {
  TempRobot t;
  std::vector<std::string> inferred;
  const auto robot = Robot::FromModel(t.dir / "robots" / "tiny" / "model.xml", &inferred);
  const mjModel* m = robot->model();
  EXPECT_EQ(robot->name(), "model");
  EXPECT_EQ(robot->torso_body(), mj_name2id(m, mjOBJ_BODY, "torso"));
  EXPECT_EQ(robot->joints().size(), 8u);
  // The lowest geom of each leaf body (the shin bodies) is its sphere foot.
  ASSERT_EQ(robot->feet().size(), 4u);
  for (const char* foot : {"fl_foot", "fr_foot", "rl_foot", "rr_foot"}) {
    EXPECT_NE(
        std::find(robot->feet().begin(), robot->feet().end(), mj_name2id(m, mjOBJ_GEOM, foot)),
        robot->feet().end())
        << foot;
  }
  ASSERT_EQ(robot->legs().size(), 4u);
  EXPECT_EQ(robot->legs()[0].joints.size(), 2u);
  EXPECT_GE(robot->accelerometer_adr(), 0);
  EXPECT_GE(robot->gyro_adr(), 0);
  // Mirror pairs from the names, the sign from the (shared pitch) axes.
  ASSERT_EQ(robot->mirror().size(), 4u);
  EXPECT_EQ(robot->mirror()[0].left, robot->JointIndex("fl_hip"));
  EXPECT_EQ(robot->mirror()[0].right, robot->JointIndex("fr_hip"));
  EXPECT_EQ(robot->mirror()[0].sign, 1);
  EXPECT_EQ(robot->mirror()[3].left, robot->JointIndex("rl_knee"));
  EXPECT_EQ(robot->mirror()[3].right, robot->JointIndex("rr_knee"));
  // Legs straight down: torso origin 0.02 + 0.05 + 0.05 + 0.01 above the floor.
  EXPECT_NEAR(robot->standing_height(), 0.13, 1e-9);
  ASSERT_FALSE(inferred.empty());
  EXPECT_EQ(inferred[0], "torso: body 'torso' (it has the free joint)");
  EXPECT_NE(std::find(inferred.begin(), inferred.end(),
                      "foot: geom 'fl_foot' (the lowest geom of leaf body 'fl_shin')"),
            inferred.end());
}

}  // namespace
}  // namespace evogait
