// Model files: reading, the mesh folder, loading with mj_loadXML.
//
// mj_loadXML keeps a global "last model" in MuJoCo 2.2.2 (what mj_saveLastXML writes) and is
// not thread-safe: every load, and every save of the last model, goes through one mutex.

#include "model_files.hpp"

#include <fmt/format.h>
#include <tinyxml2.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <mutex>
#include <sstream>
#include <stdexcept>

namespace evogait::sim {

namespace {

std::mutex& LoadMutex() {
  static std::mutex m;
  return m;
}

// mj_saveLastXML writes only to a file: a temporary one, read back and removed. Call with the
// load mutex held.
std::string SaveLastXml(const mjModel* m, const std::string& shown_name) {
  const auto tmp = std::filesystem::temp_directory_path() /
                   ("evogait_urdf_" + std::to_string(::getpid()) + "_" +
                    std::to_string(reinterpret_cast<uintptr_t>(m)) + ".xml");
  char err[1024] = "";
  if (!mj_saveLastXML(tmp.c_str(), m, err, sizeof err)) {
    throw std::invalid_argument(shown_name + ": MuJoCo: cannot save as MJCF: " + err);
  }
  std::string xml = ReadFile(tmp, "MuJoCo's saved MJCF");
  std::filesystem::remove(tmp);
  return xml;
}

}  // namespace

std::string OneLine(const std::string& message) {
  std::vector<std::string> lines;
  std::istringstream in(message);
  for (std::string line; std::getline(in, line);) {
    while (!line.empty() && std::isspace(static_cast<unsigned char>(line.back()))) line.pop_back();
    if (!line.empty() && line.back() == ':' && lines.empty()) line.pop_back();
    if (!line.empty()) lines.push_back(line);
  }
  if (lines.empty()) return "";
  std::string out = lines[0];
  for (size_t i = 1; i < lines.size(); ++i) out += (i == 1 ? " (" : ", ") + lines[i];
  return lines.size() > 1 ? out + ")" : out;
}

std::string ReadFile(const std::filesystem::path& path, const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument(path.string() + ": cannot read " + what);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

ModelPtr LoadFromText(const std::string& text, const std::string& vfs_name,
                      const std::string& shown_name, std::string* saved) {
  struct VfsDeleter {
    void operator()(mjVFS* v) const {
      mj_deleteVFS(v);
      delete v;
    }
  };
  // MuJoCo ends the process on an empty file (mju_error in mj_makeEmptyFileVFS).
  if (text.empty()) throw std::invalid_argument(shown_name + ": an empty file, not a model");
  std::unique_ptr<mjVFS, VfsDeleter> vfs(new mjVFS);
  mj_defaultVFS(vfs.get());
  if (mj_makeEmptyFileVFS(vfs.get(), vfs_name.c_str(), static_cast<int>(text.size())) != 0) {
    throw std::runtime_error("MuJoCo VFS: cannot make file " + vfs_name);
  }
  const int i = mj_findFileVFS(vfs.get(), vfs_name.c_str());
  std::memcpy(vfs->filedata[i], text.data(), text.size());
  char err[1024] = "";
  ModelPtr m;
  {
    std::lock_guard lock(LoadMutex());
    m.reset(mj_loadXML(vfs_name.c_str(), vfs.get(), err, sizeof err));
    if (m && saved) *saved = SaveLastXml(m.get(), shown_name);
  }
  if (!m) throw std::invalid_argument(shown_name + ": MuJoCo: " + OneLine(err));
  return m;
}

ModelPtr LoadFromFile(const std::filesystem::path& path) {
  char err[1024] = "";
  mjModel* m = nullptr;
  {
    std::lock_guard lock(LoadMutex());
    m = mj_loadXML(path.c_str(), nullptr, err, sizeof err);
  }
  if (!m) throw std::invalid_argument(path.string() + ": MuJoCo: " + OneLine(err));
  return ModelPtr(m);
}

void Elements(tinyxml2::XMLElement* e, std::vector<tinyxml2::XMLElement*>* out) {
  for (tinyxml2::XMLElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) {
    out->push_back(c);
    Elements(c, out);
  }
}

namespace {

// An asset folder as MuJoCo 2.2.2 reads it: the model's folder, then the attribute, then the
// file name, concatenated; hence the trailing separator.
std::string AbsoluteFolder(const std::filesystem::path& base, const char* dir) {
  std::string out = (base / (dir ? dir : "")).lexically_normal().string();
  if (out.empty() || out.back() != '/') out += '/';
  return out;
}

}  // namespace

std::string LocatedText(const std::string& text, const std::filesystem::path& model) {
  namespace fs = std::filesystem;
  tinyxml2::XMLDocument doc;
  if (doc.Parse(text.data(), text.size()) != tinyxml2::XML_SUCCESS || !doc.RootElement()) {
    return text;  // MuJoCo says what is wrong with it
  }
  const fs::path base = fs::absolute(model).parent_path();
  std::vector<tinyxml2::XMLElement*> all;
  Elements(doc.RootElement(), &all);
  bool names_files = false;
  std::vector<tinyxml2::XMLElement*> compilers;
  for (tinyxml2::XMLElement* e : all) {
    if (std::strcmp(e->Name(), "compiler") == 0) compilers.push_back(e);
    const char* file = e->Attribute("file");
    if (!file) continue;
    names_files = true;
    if (std::strcmp(e->Name(), "include") == 0 && !fs::path(file).is_absolute()) {
      e->SetAttribute("file", (base / file).lexically_normal().c_str());
    }
  }
  if (!names_files) return text;
  if (compilers.empty()) {
    compilers.push_back(doc.NewElement("compiler"));
    doc.RootElement()->InsertFirstChild(compilers[0]);
  }
  for (const char* key : {"meshdir", "texturedir"}) {
    // Each compiler that sets it (a later one overrides), or the first when none does.
    bool set = false;
    for (tinyxml2::XMLElement* c : compilers) {
      const char* dir = c->Attribute(key);
      if (!dir) continue;
      set = true;
      if (!fs::path(dir).is_absolute()) c->SetAttribute(key, AbsoluteFolder(base, dir).c_str());
    }
    if (!set) compilers[0]->SetAttribute(key, AbsoluteFolder(base, nullptr).c_str());
  }
  tinyxml2::XMLPrinter printer;
  doc.Print(&printer);
  return printer.CStr();
}

std::filesystem::path FindMesh(const std::string& mesh_file, const std::filesystem::path& model,
                               const std::vector<std::filesystem::path>& mesh_paths,
                               std::vector<std::string>* looked) {
  namespace fs = std::filesystem;
  const fs::path base = fs::absolute(model).parent_path();
  std::string file = mesh_file;
  std::vector<fs::path> candidates;
  if (file.rfind("package://", 0) == 0) {
    const size_t start = std::strlen("package://");
    const size_t slash = file.find('/', start);
    const std::string package = file.substr(start, slash - start);
    const std::string rest = slash == std::string::npos ? "" : file.substr(slash + 1);
    // As ROS finds packages: in the folders given (each a package or a folder of packages),
    // in ROS_PACKAGE_PATH, then the URDF's own package (a folder above it).
    std::vector<fs::path> roots = mesh_paths;
    if (const char* ros = std::getenv("ROS_PACKAGE_PATH")) {
      std::istringstream in(ros);
      for (std::string dir; std::getline(in, dir, ':');) {
        if (!dir.empty()) roots.push_back(dir);
      }
    }
    for (const fs::path& r : roots) {
      candidates.push_back(r / package / rest);
      candidates.push_back(r / rest);
    }
    for (fs::path d = base; !d.empty(); d = d.parent_path()) {
      candidates.push_back(d / rest);
      if (d == d.root_path()) break;
    }
  } else {
    if (file.rfind("file://", 0) == 0) file = file.substr(std::strlen("file://"));
    if (fs::path(file).is_absolute()) {
      candidates.push_back(file);
    } else {
      candidates.push_back(base / file);
      for (const fs::path& r : mesh_paths) candidates.push_back(r / file);
    }
  }
  for (const fs::path& c : candidates) {
    if (fs::is_regular_file(c)) return fs::weakly_canonical(c);
  }
  if (looked) {
    looked->clear();
    for (const fs::path& c : candidates) looked->push_back(c.string());
  }
  return {};
}

std::string MeshFolder(const std::vector<std::filesystem::path>& found,
                       const std::filesystem::path& model) {
  std::vector<std::string> dirs;
  for (const std::filesystem::path& f : found) {
    const std::string dir = f.parent_path().string() + "/";
    if (std::find(dirs.begin(), dirs.end(), dir) == dirs.end()) dirs.push_back(dir);
  }
  if (dirs.size() > 1) {
    throw std::invalid_argument(fmt::format(
        "{}: meshes in several folders ({}); MuJoCo 2.2.2's URDF import keeps only file names: "
        "put the meshes in one folder",
        model.string(), fmt::join(dirs, ", ")));
  }
  return dirs.empty() ? "" : dirs.front();
}

}  // namespace evogait::sim
