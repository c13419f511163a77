#include "bare_mjcf.hpp"

#include <fmt/format.h>
#include <mujoco/mujoco.h>
#include <tinyxml2.h>

#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "robot_parts.hpp"

namespace evogait::sim {

namespace {

using tinyxml2::XMLDocument;
using tinyxml2::XMLElement;

bool HasGround(const mjModel* m) {
  for (int g = 0; g < m->ngeom; ++g) {
    if (m->geom_bodyid[g] == 0 &&
        (m->geom_type[g] == mjGEOM_PLANE || m->geom_type[g] == mjGEOM_HFIELD)) {
      return true;
    }
  }
  return false;
}

void Note(std::vector<std::string>* notes, const std::string& line) {
  if (notes) notes->push_back(line);
}

}  // namespace

ModelPtr LoadBareMjcf(const std::filesystem::path& path, std::string* text,
                      std::vector<std::string>* notes) {
  *text = ReadFile(path, "the model");
  ModelPtr m = LoadFromFile(path);
  bool has_free = false;
  for (int j = 0; j < m->njnt; ++j) has_free |= m->jnt_type[j] == mjJNT_FREE;
  const bool add_floor = !HasGround(m.get());
  const bool add_free = !has_free && m->nbody > 1 && m->body_jntnum[1] == 0;
  if (!has_free && m->nbody > 1 && m->body_jntnum[1] > 0) {
    std::vector<std::string> names;
    for (int j = m->body_jntadr[1]; j < m->body_jntadr[1] + m->body_jntnum[1]; ++j) {
      names.push_back(ObjectName(m.get(), mjOBJ_JOINT, j));
    }
    const std::string joints = fmt::format("'{}'", fmt::join(names, "', '"));
    throw std::invalid_argument(fmt::format(
        "{}: body '{}' is held to the world by {} {}, not a free joint: evogait walks "
        "free-floating robots, and one held by joints (a planar model, a mechanism) cannot be "
        "made one",
        path.string(), ObjectName(m.get(), mjOBJ_BODY, 1), names.size() > 1 ? "joints" : "joint",
        joints));
  }
  if (!add_floor && !add_free) return m;

  XMLDocument doc;
  if (doc.Parse(text->data(), text->size()) != tinyxml2::XML_SUCCESS || !doc.RootElement()) {
    throw std::invalid_argument(path.string() + ": not well-formed XML");  // MuJoCo read it
  }
  XMLElement* world = doc.RootElement()->FirstChildElement("worldbody");
  XMLElement* body = world ? world->FirstChildElement("body") : nullptr;
  if (add_free) {
    const char* name = body ? body->Attribute("name") : nullptr;
    const char* want = mj_id2name(m.get(), mjOBJ_BODY, 1);
    if (!body || (want && (!name || std::strcmp(name, want) != 0))) {
      throw std::invalid_argument(fmt::format(
          "{}: body '{}' is welded to the world and not in this file (an <include>?): give it a "
          "<freejoint/> so that it can walk",
          path.string(), ObjectName(m.get(), mjOBJ_BODY, 1)));
    }
    body->InsertFirstChild(doc.NewElement("freejoint"))->ToElement()->SetAttribute("name", "root");
    // The free joint's coordinates come first: keyframes get the body's own pose and no
    // velocity in front of theirs.
    const char* pos = body->Attribute("pos");
    const std::string placed = std::string(pos ? pos : "0 0 0") + " 1 0 0 0 ";
    for (XMLElement* keyframe = doc.RootElement()->FirstChildElement("keyframe"); keyframe;
         keyframe = keyframe->NextSiblingElement("keyframe")) {
      for (XMLElement* key = keyframe->FirstChildElement("key"); key;
           key = key->NextSiblingElement("key")) {
        if (const char* q = key->Attribute("qpos")) key->SetAttribute("qpos", (placed + q).c_str());
        if (const char* v = key->Attribute("qvel")) {
          key->SetAttribute("qvel", (std::string("0 0 0 0 0 0 ") + v).c_str());
        }
      }
    }
    Note(notes, fmt::format("added a free joint to body '{}' (it was welded to the world)",
                            ObjectName(m.get(), mjOBJ_BODY, 1)));
  }
  if (add_floor) {
    if (!world) world = doc.RootElement()->InsertNewChildElement("worldbody");
    XMLElement* floor = doc.NewElement("geom");
    floor->SetAttribute("name", "floor");
    floor->SetAttribute("type", "plane");
    floor->SetAttribute("size", "10 10 0.1");
    world->InsertFirstChild(floor);
    Note(notes, "added a floor plane (the model has none)");
  }
  tinyxml2::XMLPrinter printer;
  doc.Print(&printer);
  *text = printer.CStr();
  // Under its own path, so that its meshes and includes resolve as they did.
  return LoadFromText(*text, std::filesystem::absolute(path).string(), path.string());
}

}  // namespace evogait::sim
