// A bare model written as a robot folder: the folder loads to the same model and the same parts,
// to the last bit, whatever style the model came in.

#include "evogait/sim/robot_folder.hpp"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "../test_util.hpp"
#include "evogait/sim/robot.hpp"
#include "menagerie_quadruped.hpp"
#include "numbered_urdf.hpp"

namespace evogait {
namespace {

namespace fs = std::filesystem;
using test::ReplaceAll;

using Scratch = test::ScratchDir;

// Writes `folder` under `dir` as `robot init` does and loads it.
std::shared_ptr<const Robot> WriteAndLoad(const RobotFolder& folder, const fs::path& dir) {
  fs::create_directories(dir);
  std::ofstream(dir / "model.xml", std::ios::binary) << folder.model_xml;
  std::ofstream(dir / "robot.toml", std::ios::binary) << folder.robot_toml;
  for (const auto& [from, to] : folder.files) {
    fs::create_directories((dir / to).parent_path());
    fs::copy_file(from, dir / to);
  }
  return Robot::Load((dir / "robot.toml").string());
}

// Every part a run depends on, compared exactly.
void ExpectSameRobot(const Robot& a, const Robot& b) {
  EXPECT_EQ(a.name(), b.name());
  EXPECT_EQ(a.torso_body(), b.torso_body());
  EXPECT_EQ(a.accelerometer_adr(), b.accelerometer_adr());
  EXPECT_EQ(a.gyro_adr(), b.gyro_adr());
  ASSERT_EQ(a.joints().size(), b.joints().size());
  for (size_t i = 0; i < a.joints().size(); ++i) {
    const ActuatedJoint &x = a.joints()[i], &y = b.joints()[i];
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.actuator_id, y.actuator_id);
    EXPECT_EQ(x.lo, y.lo) << x.name;
    EXPECT_EQ(x.hi, y.hi) << x.name;
    EXPECT_EQ(x.standing, y.standing) << x.name;
    EXPECT_EQ(x.torque, y.torque) << x.name;
    EXPECT_EQ(x.speed, y.speed) << x.name;
  }
  EXPECT_EQ(a.feet(), b.feet());
  ASSERT_EQ(a.legs().size(), b.legs().size());
  for (size_t l = 0; l < a.legs().size(); ++l) {
    EXPECT_EQ(a.legs()[l].joints, b.legs()[l].joints);
    EXPECT_EQ(a.legs()[l].foot, b.legs()[l].foot);
  }
  ASSERT_EQ(a.mirror().size(), b.mirror().size());
  for (size_t p = 0; p < a.mirror().size(); ++p) {
    EXPECT_EQ(a.mirror()[p].left, b.mirror()[p].left);
    EXPECT_EQ(a.mirror()[p].right, b.mirror()[p].right);
    EXPECT_EQ(a.mirror()[p].sign, b.mirror()[p].sign);
  }
  EXPECT_EQ(a.standing_height(), b.standing_height());
  EXPECT_EQ(a.fall().min_torso_height, b.fall().min_torso_height);
  EXPECT_EQ(a.fall().max_tilt, b.fall().max_tilt);
  EXPECT_EQ(a.fall().min_duration, b.fall().min_duration);
  const mjModel *ma = a.model(), *mb = b.model();
  ASSERT_EQ(ma->nu, mb->nu);
  ASSERT_EQ(ma->nv, mb->nv);
  for (int u = 0; u < ma->nu; ++u) {
    EXPECT_EQ(ma->actuator_gainprm[u * mjNGAIN], mb->actuator_gainprm[u * mjNGAIN]) << u;
    EXPECT_EQ(ma->actuator_biasprm[u * mjNBIAS + 1], mb->actuator_biasprm[u * mjNBIAS + 1]) << u;
    EXPECT_EQ(ma->actuator_forcerange[2 * u + 1], mb->actuator_forcerange[2 * u + 1]) << u;
    EXPECT_EQ(ma->actuator_gear[6 * u], mb->actuator_gear[6 * u]) << u;
  }
  for (int v = 0; v < ma->nv; ++v) EXPECT_EQ(ma->dof_damping[v], mb->dof_damping[v]) << v;
  EXPECT_EQ(a.total_mass(), b.total_mass());
}

TEST(RobotFolder, AMenagerieModelLoadsAsItsFolder) {
  Scratch s;
  const fs::path model = s.Write("quad.xml", test::MenagerieQuadruped());
  const RobotFolder folder = RobotFolderOf(model);
  EXPECT_EQ(folder.model_xml, test::MenagerieQuadruped());  // named feet: copied as it is
  EXPECT_TRUE(folder.files.empty());
  EXPECT_TRUE(folder.notes.empty());
  const auto bare = Robot::FromModel(model);
  const auto loaded = WriteAndLoad(folder, s.dir / "quad");
  ExpectSameRobot(*bare, *loaded);
  EXPECT_EQ(loaded->standing_source(), "robot.toml");
  // Where each value came from is said beside it.
  EXPECT_NE(folder.robot_toml.find("# The standing pose: keyframe 'home'."), std::string::npos);
  EXPECT_NE(folder.robot_toml.find("body = \"trunk\"                           # the body with "
                                   "the free joint"),
            std::string::npos)
      << folder.robot_toml;
  EXPECT_NE(folder.robot_toml.find("from the joint names"), std::string::npos);
  EXPECT_NE(folder.robot_toml.find("max_tilt_deg = 60.0\n"), std::string::npos);
  EXPECT_NE(folder.robot_toml.find("# accelerometer: none in the model"), std::string::npos);
}

// A pose found elsewhere (a stand search) is written to the last bit, with its source.
TEST(RobotFolder, AGivenPoseIsWrittenExactly) {
  Scratch s;
  const fs::path model = s.Write("quad.xml", test::MenagerieQuadruped());
  const auto bare = Robot::FromModel(model);
  std::vector<double> pose;
  for (const ActuatedJoint& j : bare->joints()) pose.push_back(j.standing + 0.1 / 3);
  const RobotFolder folder = RobotFolderOf(model, pose, "found by a test");
  const auto loaded = WriteAndLoad(folder, s.dir / "quad");
  ExpectSameRobot(*bare->WithStandingPose(pose, "found by a test"), *loaded);
  EXPECT_NE(folder.robot_toml.find("# The standing pose: found by a test."), std::string::npos);
}

// Torque motors become [servo] from_motors with the gains the bare model got, exactly; a gain
// edited there is the one the folder's servo gets.
TEST(RobotFolder, TorqueMotorsKeepTheirGainsAndTakeEditedOnes) {
  Scratch s;
  const std::string xml = ReplaceAll(test::MenagerieQuadruped(), "<position class=\"quad\"",
                                     "<motor gear=\"12\" ctrlrange=\"-1 1\"");
  const fs::path model = s.Write("motor_quad.xml", xml);
  const RobotFolder folder = RobotFolderOf(model);
  EXPECT_NE(folder.robot_toml.find("[servo]\nfrom_motors = true\n[servo.joints.FR_hip_joint]\nkp "
                                   "= 240.0 "),
            std::string::npos)
      << folder.robot_toml;
  const auto bare = Robot::FromModel(model);
  const auto loaded = WriteAndLoad(folder, s.dir / "a");
  ExpectSameRobot(*bare, *loaded);

  RobotFolder edited = folder;
  edited.robot_toml = ReplaceAll(folder.robot_toml, "kp = 240.0", "kp = 30.0");
  const auto retuned = WriteAndLoad(edited, s.dir / "b");
  const int a = retuned->joints()[0].actuator_id;
  EXPECT_EQ(retuned->model()->actuator_gainprm[a * mjNGAIN], 30.0);
  EXPECT_EQ(retuned->model()->actuator_biasprm[a * mjNBIAS + 1], -30.0);
  // kd stays as written, not re-derived from the new kp.
  EXPECT_EQ(retuned->model()->dof_damping[retuned->joints()[0].dof_adr],
            loaded->model()->dof_damping[loaded->joints()[0].dof_adr]);
}

// A URDF package: numbered joints, unnamed foot geoms on fixed links, a package:// mesh. The
// feet get names in model.xml and the mesh a copy in meshes/.
TEST(RobotFolder, AUrdfPackageGetsNamedFeetAndItsMeshes) {
  Scratch s;
  const fs::path urdf = test::WriteNumberedPackage(s.dir / "src");
  const RobotFolder folder = RobotFolderOf(urdf);
  ASSERT_EQ(folder.files.size(), 1u);
  EXPECT_EQ(folder.files[0].second, fs::path("meshes/base.stl"));
  EXPECT_EQ(folder.notes.size(), 4u);
  EXPECT_EQ(folder.notes[0], "named geom #" + std::to_string(Robot::FromModel(urdf)->feet()[0]) +
                                 " 'fl_foot' in model.xml");
  EXPECT_NE(folder.robot_toml.find("geoms = [\"fl_foot\", \"fr_foot\", \"rl_foot\", \"rr_foot\"]"),
            std::string::npos)
      << folder.robot_toml;
  EXPECT_NE(folder.model_xml.find("meshdir=\"meshes/\""), std::string::npos);
  const auto bare = Robot::FromModel(urdf);
  const auto loaded = WriteAndLoad(folder, s.dir / "numbered");
  EXPECT_EQ(loaded->model()->nmesh, 1);
  EXPECT_EQ(loaded->joints()[0].speed, 8);  // the URDF's <limit velocity>
  ExpectSameRobot(*bare, *loaded);
}

// Meshes below the model's folder come along; one outside it is named.
TEST(RobotFolder, ReferencedFilesComeAlongOrAreNamed) {
  Scratch s;
  fs::create_directories(s.dir / "src" / "assets");
  test::WriteStlCube(s.dir / "src" / "assets" / "box.stl", 0.05f);
  std::string xml = ReplaceAll(test::MenagerieQuadruped(), "<worldbody>",
                               "<asset><mesh name=\"box\" file=\"box.stl\"/></asset><worldbody>");
  xml = ReplaceAll(xml, "autolimits=\"true\"/>", "autolimits=\"true\" meshdir=\"assets\"/>");
  xml = ReplaceAll(xml, "<geom class=\"visual\" type=\"box\" size=\"0.19 0.05 0.05\"/>",
                   "<geom class=\"visual\" type=\"mesh\" mesh=\"box\"/>");
  const fs::path model = s.Write("src/quad.xml", xml);
  const RobotFolder folder = RobotFolderOf(model);
  ASSERT_EQ(folder.files.size(), 1u);
  EXPECT_EQ(folder.files[0].first, fs::absolute(s.dir / "src" / "assets" / "box.stl"));
  EXPECT_EQ(folder.files[0].second, fs::path("assets/box.stl"));
  ExpectSameRobot(*Robot::FromModel(model), *WriteAndLoad(folder, s.dir / "quad"));
  {
    // A recorded robot carries its model's text and loads it again, for replay or resume, from
    // whatever folder the user works in: the model and the folder, each given by a relative
    // path, find their meshes from anywhere else.
    std::shared_ptr<const Robot> from_model, from_folder;
    {
      test::InFolder in(s.dir);
      from_model = Robot::FromModel("src/quad.xml");
      from_folder = Robot::Load("quad/robot.toml");
    }
    test::InFolder elsewhere(s.dir / "elsewhere");
    ExpectSameRobot(*from_model, *Robot::FromModelString(from_model->model_text(), "quad"));
    ExpectSameRobot(*from_folder,
                    *Robot::FromStrings(from_folder->model_text(), from_folder->toml_text()));
  }

  // Unnamed feet are named in a model that finds its meshes beside it.
  std::string unnamed = xml;
  for (const char* leg : {"FR", "FL", "RR", "RL"}) {
    unnamed = ReplaceAll(unnamed, std::string("<geom name=\"") + leg + "\" class", "<geom class");
  }
  const fs::path unnamed_model = s.Write("src/unnamed.xml", unnamed);
  const RobotFolder named = RobotFolderOf(unnamed_model);
  EXPECT_NE(named.robot_toml.find("geoms = [\"FR_calf_foot\", "), std::string::npos);
  ExpectSameRobot(*Robot::FromModel(unnamed_model), *WriteAndLoad(named, s.dir / "unnamed"));

  test::WriteStlCube(s.dir / "box.stl", 0.05f);
  const fs::path outside =
      s.Write("src/outside.xml", ReplaceAll(xml, "meshdir=\"assets\"", "meshdir=\"..\""));
  EXPECT_EQ(test::ErrorOf([&] { RobotFolderOf(outside); }),
            outside.string() +
                ": <mesh file=\"box.stl\"> lies outside the model's folder; robot init copies the "
                "files below it: move it in, or give an absolute path");
}

}  // namespace
}  // namespace evogait
