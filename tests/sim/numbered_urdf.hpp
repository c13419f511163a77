#pragma once

// Test robots in the style of URDF packages (ROS, pybullet): joints named by numbers, feet on
// fixed joints, primitives or STL meshes found through package:// names.

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

namespace evogait::test {

inline std::string ReplaceAll(std::string s, const std::string& from, const std::string& to) {
  for (size_t p = 0; (p = s.find(from, p)) != std::string::npos; p += to.size()) {
    s.replace(p, from.size(), to);
  }
  return s;
}

// Twelve joints named by numbers, as many quadruped URDFs name them; feet on fixed joints.
inline constexpr const char* kNumbered = R"(<?xml version="1.0"?>
<robot name="numbered">
  <link name="base">
    <inertial><mass value="1.2"/><inertia ixx="0.002" ixy="0" ixz="0" iyy="0.004" iyz="0" izz="0.005"/></inertial>
    <collision><geometry><box size="0.26 0.14 0.05"/></geometry></collision>
  </link>
  LEGS
</robot>
)";

// One leg: hip roll, thigh and knee pitch (joints FIRST, FIRST+1, FIRST+2), a fixed foot.
inline std::string NumberedLeg(const std::string& leg, double x, double y, int first) {
  std::string s;
  const char* parts[] = {"hip", "thigh", "shin"};
  for (int k = 0; k < 3; ++k) {
    const std::string link = leg + "_" + parts[k];
    const std::string parent = k == 0 ? "base" : leg + "_" + parts[k - 1];
    const std::string origin = k == 0   ? std::to_string(x) + " " + std::to_string(y) + " 0"
                               : k == 1 ? "0 0 0"
                                        : "0 0 -0.08";
    s += "<link name=\"" + link +
         "\"><inertial><mass value=\"0.08\"/><inertia ixx=\"2e-5\" iyy=\"2e-5\" izz=\"1e-5\" "
         "ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial>"
         "<collision><origin xyz=\"0 0 -0.04\"/><geometry><cylinder length=\"0.08\" "
         "radius=\"0.01\"/></geometry></collision></link>\n"
         "<joint name=\"" +
         std::to_string(first + k) + "\" type=\"revolute\"><parent link=\"" + parent +
         "\"/><child link=\"" + link + "\"/><origin xyz=\"" + origin + "\"/><axis xyz=\"" +
         (k == 0 ? "1 0 0" : "0 1 0") + "\"/><limit lower=\"-1\" upper=\"1\" effort=\"" +
         std::to_string(1 + k) + "\" velocity=\"8\"/></joint>\n";
  }
  s += "<link name=\"" + leg +
       "_foot\"><inertial><mass value=\"0.02\"/><inertia ixx=\"1e-6\" iyy=\"1e-6\" izz=\"1e-6\" "
       "ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial><collision><geometry><sphere "
       "radius=\"0.015\"/></geometry></collision></link>\n"
       "<joint name=\"" +
       leg + "_fixed\" type=\"fixed\"><parent link=\"" + leg + "_shin\"/><child link=\"" + leg +
       "_foot\"/><origin xyz=\"0 0 -0.08\"/></joint>\n";
  return s;
}

inline std::string Numbered() {
  return ReplaceAll(kNumbered, "LEGS",
                    NumberedLeg("fl", 0.1, 0.06, 0) + NumberedLeg("fr", 0.1, -0.06, 3) +
                        NumberedLeg("rl", -0.1, 0.06, 6) + NumberedLeg("rr", -0.1, -0.06, 9));
}

// The same robot as a ROS package in `root`/numbered/: urdf/numbered.urdf, whose base collides
// as an STL box in meshes/base.stl named package://numbered/meshes/base.stl. Returns the URDF.
inline std::filesystem::path WriteNumberedPackage(const std::filesystem::path& root);

// A binary STL cube of half-size h (12 triangles).
inline void WriteStlCube(const std::filesystem::path& path, float h) {
  const float v[8][3] = {{-h, -h, -h}, {-h, -h, h}, {-h, h, -h}, {-h, h, h},
                         {h, -h, -h},  {h, -h, h},  {h, h, -h},  {h, h, h}};
  const int f[12][3] = {{0, 1, 3}, {0, 3, 2}, {4, 6, 7}, {4, 7, 5}, {0, 4, 5}, {0, 5, 1},
                        {2, 3, 7}, {2, 7, 6}, {0, 2, 6}, {0, 6, 4}, {1, 5, 7}, {1, 7, 3}};
  std::ofstream out(path, std::ios::binary);
  const std::string header(80, '\0');
  out.write(header.data(), header.size());
  const uint32_t n = 12;
  out.write(reinterpret_cast<const char*>(&n), sizeof n);
  const float normal[3] = {0, 0, 0};
  const uint16_t attr = 0;
  for (const auto& t : f) {
    out.write(reinterpret_cast<const char*>(normal), sizeof normal);
    for (int k : t) out.write(reinterpret_cast<const char*>(v[k]), sizeof v[k]);
    out.write(reinterpret_cast<const char*>(&attr), sizeof attr);
  }
}

inline std::filesystem::path WriteNumberedPackage(const std::filesystem::path& root) {
  const std::filesystem::path pkg = root / "numbered";
  std::filesystem::create_directories(pkg / "urdf");
  std::filesystem::create_directories(pkg / "meshes");
  WriteStlCube(pkg / "meshes" / "base.stl", 1.0f);
  const std::string urdf = ReplaceAll(
      Numbered(), "<box size=\"0.26 0.14 0.05\"/>",
      "<mesh filename=\"package://numbered/meshes/base.stl\" scale=\"0.13 0.07 0.025\"/>");
  std::ofstream(pkg / "urdf" / "numbered.urdf") << urdf;
  return pkg / "urdf" / "numbered.urdf";
}

}  // namespace evogait::test
