// URDF -> MJCF: MuJoCo's import completed with a floor, a free joint and position servos, the
// URDF read as XML (comments, quoting, attribute order and unknown elements do not matter).

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "../test_util.hpp"
#include "evogait/sim/robot.hpp"
#include "numbered_urdf.hpp"

namespace evogait {
namespace {

namespace fs = std::filesystem;
using test::Numbered;
using test::ReplaceAll;
using test::WriteStlCube;

// A folder of URDF files, removed at the end.
struct UrdfFolder {
  fs::path dir;
  UrdfFolder() {
    dir = fs::temp_directory_path() /
          ("evogait_urdf_test_" + std::to_string(reinterpret_cast<uintptr_t>(this)));
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  ~UrdfFolder() { fs::remove_all(dir); }
  fs::path Write(const std::string& name, const std::string& text) const {
    std::ofstream(dir / name) << text;
    return dir / name;
  }
};

constexpr const char* kStick = R"(<robot name="stick">
  <link name="base"><inertial><mass value="0.5"/><inertia ixx="0.001" iyy="0.001" izz="0.001" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><geometry><box size="0.2 0.1 0.04"/></geometry></collision></link>
  <link name="leg"><inertial><origin xyz="0 0 -0.05"/><mass value="0.1"/><inertia ixx="0.0001" iyy="0.0001" izz="0.0001" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 -0.05"/><geometry><sphere radius="0.02"/></geometry></collision></link>
  <joint name="hip" type="revolute"><parent link="base"/><child link="leg"/><origin xyz="0 0 -0.02"/>
    <axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1.5" velocity="6"/></joint>
</robot>
)";

TEST(Urdf, IsCompletedWithFreeJointAndServos) {
  UrdfFolder folder;
  std::vector<std::string> inferred;
  const auto robot = Robot::FromModel(folder.Write("stick.urdf", kStick), &inferred);
  const mjModel* m = robot->model();
  ASSERT_EQ(robot->joints().size(), 1u);
  EXPECT_EQ(robot->joints()[0].name, "hip");
  EXPECT_DOUBLE_EQ(robot->joints()[0].torque, 1.5);
  EXPECT_DOUBLE_EQ(robot->joints()[0].lo, -1);
  EXPECT_EQ(m->jnt_type[0], mjJNT_FREE);
  EXPECT_EQ(robot->torso_body(), mj_name2id(m, mjOBJ_BODY, "base"));
  EXPECT_NEAR(robot->total_mass(), 0.6, 1e-9);
}

// The MJCF is MuJoCo's own, as it saves it, with the floor, the free joint and the servos in
// its layout: what the run store keeps and a --model run reloads.
TEST(Urdf, MjcfIsMujocosWithTheAdditions) {
  UrdfFolder folder;
  std::vector<std::string> notes;
  const auto robot = Robot::FromModel(folder.Write("stick.urdf", kStick), &notes);
  const std::string expected = R"(<mujoco model="stick">
  <compiler angle="radian" meshdir="DIR/" autolimits="true"/>
  <size njmax="500" nconmax="100"/>
  <default/>
  <worldbody>
    <geom name="floor" type="plane" size="10 10 0.1"/>
    <body name="base" pos="0 0 0">
      <freejoint name="root"/>
      <inertial pos="0 0 0" mass="0.5" diaginertia="0.001 0.001 0.001"/>
      <geom size="0.1 0.05 0.02" type="box"/>
      <body name="leg" pos="0 0 -0.02">
        <inertial pos="0 0 -0.05" mass="0.1" diaginertia="0.0001 0.0001 0.0001"/>
        <joint name="hip" pos="0 0 0" axis="0 1 0" range="-1 1"/>
        <geom size="0.02" pos="0 0 -0.05"/>
      </body>
    </body>
  </worldbody>
  <actuator>
    <position name="hip" joint="hip" kp="15" forcelimited="true" forcerange="-1.5 1.5" ctrllimited="true" ctrlrange="-1 1"/>
  </actuator>
</mujoco>
)";
  EXPECT_EQ(robot->model_text(),
            ReplaceAll(expected, "DIR", fs::weakly_canonical(folder.dir).string()));
  EXPECT_EQ(notes[0], "added a floor plane (the URDF has none)");
  EXPECT_EQ(notes[1], "added a free joint to the root body");
  EXPECT_EQ(notes[2], "added 1 position servos (kp = 10 x URDF effort, force range = effort)");
  // It loads again from that text alone, as a recorded --model run does.
  const auto again = Robot::FromModelString(robot->model_text(), "stick");
  EXPECT_EQ(again->model()->nq, robot->model()->nq);
  EXPECT_EQ(again->joints()[0].torque, 1.5);
}

TEST(Urdf, JointsNamedByNumbersAndFixedFeet) {
  UrdfFolder folder;
  const auto robot = Robot::FromModel(folder.Write("numbered.urdf", Numbered()));
  ASSERT_EQ(robot->joints().size(), 12u);  // the fixed joints get no servo
  for (int i = 0; i < 12; ++i) {
    EXPECT_EQ(robot->joints()[i].name, std::to_string(i));
    EXPECT_DOUBLE_EQ(robot->joints()[i].torque, 1 + i % 3) << i;
  }
  ASSERT_EQ(robot->feet().size(), 4u);
  EXPECT_EQ(robot->model()->geom_bodyid[robot->feet()[0]],
            mj_name2id(robot->model(), mjOBJ_BODY, "fl_foot"));
  ASSERT_EQ(robot->legs().size(), 4u);
  EXPECT_EQ(robot->legs()[3].joints, (std::vector<int>{9, 10, 11}));
}

// What only the text of a URDF changes, not its XML, changes nothing: comments (holding tags),
// single quotes, attribute order, spaces around '=', Bullet's <contact> and Gazebo's elements,
// a <transmission> naming a joint.
TEST(Urdf, CommentsQuotesAttributeOrderAndUnknownElementsChangeNothing) {
  UrdfFolder folder;
  const std::string plain = Numbered();
  std::string noisy = ReplaceAll(plain, "<robot name=\"numbered\">",
                                 "<!-- <robot name=\"fake\"><mujoco/> -->\n"
                                 "<robot name='numbered'>"
                                 "<!-- <joint name=\"0\"><limit effort=\"99\"/></joint> -->");
  noisy = ReplaceAll(noisy, "<limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"8\"/>",
                     "<limit velocity='8' effort = '1' upper=\"1\" lower='-1' />");
  noisy = ReplaceAll(noisy, "<link name=\"fl_hip\">",
                     "<link name=\"fl_hip\"><contact><lateral_friction value=\"1.0\"/></contact>");
  noisy = ReplaceAll(noisy, "</robot>",
                     "<transmission name=\"t0\"><joint name=\"0\"><hardwareInterface>Effort"
                     "</hardwareInterface></joint></transmission>\n"
                     "<gazebo reference=\"base\"><mu1>0.9</mu1></gazebo>\n</robot>");
  // The same folder: the compiler's meshdir is the URDF's.
  const auto a = Robot::FromModel(folder.Write("numbered.urdf", plain));
  const std::string text = a->model_text();
  fs::remove(folder.dir / "numbered.urdf");
  const auto b = Robot::FromModel(folder.Write("numbered.urdf", noisy));
  EXPECT_EQ(b->model_text(), text);
  EXPECT_DOUBLE_EQ(b->joints()[0].torque, 1);
}

// MuJoCo reads the URDF with every element on its own line, so its messages name the user's.
TEST(Urdf, MujocosMessagesNameTheUrdfsLines) {
  UrdfFolder folder;
  const std::string urdf = ReplaceAll(kStick, "<child link=\"leg\"/>", "<child link=\"arm\"/>");
  const fs::path path = folder.Write("stick.urdf", urdf);
  const std::string error = test::ErrorOf([&] { Robot::FromModel(path); });
  EXPECT_EQ(error.rfind(path.string() + ": MuJoCo: ", 0), 0u) << error;
  EXPECT_NE(error.find("line 6"), std::string::npos) << error;
}

TEST(Urdf, MalformedXmlIsOneLineNamingFileAndLine) {
  UrdfFolder folder;
  const fs::path path =
      folder.Write("bad.urdf", "<robot name=\"b\">\n  <link name=\"x\">\n  </lnk>\n</robot>\n");
  const std::string error = test::ErrorOf([&] { Robot::FromModel(path); });
  EXPECT_EQ(error,
            path.string() + ":2: not well-formed XML: mismatched element (XMLElement name=link)");
  const fs::path unclosed = folder.Write("unclosed.urdf", "<robot name=\"b\">\n  <link name=\"x");
  const std::string again = test::ErrorOf([&] { Robot::FromModel(unclosed); });
  EXPECT_EQ(again.rfind(unclosed.string() + ":", 0), 0u) << again;
  EXPECT_EQ(again.find('\n'), std::string::npos) << again;
}

TEST(Urdf, NotARobotOrABadEffortIsNamed) {
  UrdfFolder folder;
  const fs::path mjcf = folder.Write("m.urdf", "<mujoco/>\n");
  EXPECT_EQ(test::ErrorOf([&] { Robot::FromModel(mjcf); }),
            mjcf.string() + ": not a URDF (no <robot> element)");
  const fs::path bad =
      folder.Write("e.urdf", ReplaceAll(kStick, "effort=\"1.5\"", "effort=\"lots\""));
  EXPECT_EQ(test::ErrorOf([&] { Robot::FromModel(bad); }),
            bad.string() + ":7: joint 'hip': <limit effort=\"lots\"> must be a finite number");
}

// A URDF that says how MuJoCo should read it (its own <mujoco> element) is read so: its
// compiler settings are MuJoCo's, not evogait's.
TEST(Urdf, ItsOwnMujocoElementIsKept) {
  UrdfFolder folder;
  const std::string urdf =
      ReplaceAll(kStick, "<robot name=\"stick\">",
                 "<robot name=\"stick\">\n<mujoco><compiler fusestatic=\"false\" "
                 "meshdir=\"assets/\"/></mujoco>");
  const auto robot = Robot::FromModel(folder.Write("stick.urdf", urdf));
  EXPECT_NE(robot->model_text().find("<compiler angle=\"radian\" meshdir=\"assets/\""),
            std::string::npos)
      << robot->model_text();
  EXPECT_EQ(robot->torso_body(), mj_name2id(robot->model(), mjOBJ_BODY, "base"));
}

// A ROS-style package: urdf/ and meshes/ side by side, meshes named package://PKG/meshes/...
// (MuJoCo 2.2.2 keeps only mesh file names, so evogait must point it at the right folder).
TEST(Urdf, MeshesInASubfolderOrAPackageAreFound) {
  const fs::path pkg = fs::temp_directory_path() / "evogait_urdf_mesh_test";
  fs::remove_all(pkg);
  fs::create_directories(pkg / "urdf");
  fs::create_directories(pkg / "meshes");
  WriteStlCube(pkg / "meshes" / "base.stl", 0.05f);
  WriteStlCube(pkg / "meshes" / "leg.stl", 0.01f);
  const std::string urdf = R"(<robot name="meshbot">
  <link name="base"><inertial><mass value="0.5"/><inertia ixx="0.001" iyy="0.001" izz="0.001" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><geometry><mesh filename="package://meshbot/meshes/base.stl"/></geometry></collision></link>
  <link name="leg"><inertial><mass value="0.05"/><inertia ixx="1e-5" iyy="1e-5" izz="1e-5" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 -0.04"/><geometry><mesh filename="../meshes/leg.stl"/></geometry></collision></link>
  <joint name="hip" type="revolute"><parent link="base"/><child link="leg"/><origin xyz="0 0 -0.05"/>
    <axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="0.5" velocity="6"/></joint>
</robot>
)";
  std::ofstream(pkg / "urdf" / "meshbot.urdf") << urdf;
  const auto robot = Robot::FromModel(pkg / "urdf" / "meshbot.urdf");
  EXPECT_EQ(robot->model()->nmesh, 2);
  EXPECT_EQ(robot->joints().size(), 1u);

  // A mesh that is not there is named with where it was looked for.
  std::string missing = urdf;
  missing.replace(missing.find("leg.stl"), 7, "arm.stl");
  std::ofstream(pkg / "urdf" / "missing.urdf") << missing;
  const std::string error = test::ErrorOf([&] { Robot::FromModel(pkg / "urdf" / "missing.urdf"); });
  EXPECT_EQ(error, (pkg / "urdf" / "missing.urdf").string() +
                       ": mesh '../meshes/arm.stl' not found " + "(looked for " +
                       (pkg / "urdf" / "../meshes/arm.stl").string() + ")");
  fs::remove_all(pkg);
}

}  // namespace
}  // namespace evogait
