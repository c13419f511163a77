#pragma once

// Model files (private to src/sim): reading them, finding a model's mesh folder, and loading
// MJCF with mj_loadXML from a file or through MuJoCo's virtual file system.

#include <mujoco/mujoco.h>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace tinyxml2 {
class XMLElement;
}

namespace evogait::sim {

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;

// MuJoCo's multi-line message as one line: "first line (second, third)".
std::string OneLine(const std::string& message);

// The whole file. Throws std::invalid_argument "PATH: cannot read WHAT".
std::string ReadFile(const std::filesystem::path& path, const std::string& what);

// Loads MJCF (or URDF) text under the VFS file name `vfs_name`, so that MuJoCo's messages name
// it; errors are std::invalid_argument "SHOWN_NAME: MuJoCo: MESSAGE". With `saved`, also
// receives the model as MuJoCo writes it back as MJCF (mj_saveLastXML), under the same lock:
// MuJoCo saves only the model it loaded last.
ModelPtr LoadFromText(const std::string& text, const std::string& vfs_name,
                      const std::string& shown_name, std::string* saved = nullptr);
// Loads an MJCF file (its meshes and includes resolve against its folder).
ModelPtr LoadFromFile(const std::filesystem::path& path);

// Every element below `e` (not `e` itself), in document order.
void Elements(tinyxml2::XMLElement* e, std::vector<tinyxml2::XMLElement*>* out);

// MJCF `text` read from `model` made to load from anywhere, as a recorded model does (under a
// bare name, from whatever the working folder is): relative compiler meshdir and texturedir and
// relative <include> files made absolute against the model's folder, where MuJoCo resolves them.
// The text as it is when it names no file.
std::string LocatedText(const std::string& text, const std::filesystem::path& model);

// Where the mesh a model names `mesh_file` is, as a canonical path: relative to the model's
// folder (or one of `mesh_paths`), absolute, file://PATH, or package://PKG/REST, looked for as
// ROS finds packages: DIR/PKG/REST and DIR/REST for each of `mesh_paths` and of the folders in
// ROS_PACKAGE_PATH, then REST in the model's folder and each folder above it (the URDF's own
// package). Empty when not found, `looked` then receiving every place tried.
std::filesystem::path FindMesh(const std::string& mesh_file, const std::filesystem::path& model,
                               const std::vector<std::filesystem::path>& mesh_paths,
                               std::vector<std::string>* looked);

// The one folder holding the meshes found (FindMesh), "" for none: MuJoCo 2.2.2's URDF import
// keeps only the file name of each mesh and looks for it in the compiler's meshdir. Throws
// std::invalid_argument naming the model and the folders when there are several.
std::string MeshFolder(const std::vector<std::filesystem::path>& found,
                       const std::filesystem::path& model);

}  // namespace evogait::sim
