// A bare model as a robot folder: what inference found, written as robot.toml with its reasons,
// and the model beside it.
//
// Exactness: every number is written as the shortest decimal that reads back as the same double,
// and the standing pose in radians (pose_rad): a pose in degrees would come back through
// x * pi / 180, which does not reach every double. So the folder loads to the same model and
// the same parts as the bare model, and its runs equal the bare model's bit for bit.

#include "evogait/sim/robot_folder.hpp"

#include <fmt/format.h>
#include <mujoco/mujoco.h>
#include <tinyxml2.h>

#include <cmath>
#include <cstring>
#include <map>
#include <numbers>
#include <set>
#include <stdexcept>
#include <string_view>

#include "inference.hpp"
#include "model_files.hpp"
#include "motors.hpp"
#include "robot_parts.hpp"
#include "text.hpp"

namespace evogait {

namespace {

namespace fs = std::filesystem;
using tinyxml2::XMLDocument;
using tinyxml2::XMLElement;

constexpr double kDeg = std::numbers::pi / 180.0;

// The shortest decimal that reads back as v, always a TOML float ("60.0", not "60").
std::string Exact(double v) {
  std::string s = fmt::format("{}", v);
  if (s.find_first_of(".en") == std::string::npos) s += ".0";
  return s;
}

// An angle of `rad` radians in degrees, as the shortest decimal d that robot.toml's reader turns
// back into the same radians (d * pi / 180); the closest decimal when none does.
std::string ExactDeg(double rad) {
  for (int p = 1; p <= 17; ++p) {
    const std::string s = fmt::format("{:.{}g}", rad / kDeg, p);
    if (std::strtod(s.c_str(), nullptr) * kDeg == rad)
      return Exact(std::strtod(s.c_str(), nullptr));
  }
  return Exact(rad / kDeg);
}

std::string Quoted(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

// A TOML key: bare when it can be, else quoted.
std::string Key(const std::string& s) {
  const bool bare = !s.empty() && std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
  });
  return bare ? s : Quoted(s);
}

// `value` padded so that comments line up.
std::string Line(const std::string& value, const std::string& comment) {
  if (comment.empty()) return value + "\n";
  return fmt::format("{:<40} # {}\n", value, comment);
}

void Parse(XMLDocument* doc, const std::string& text, const std::string& file) {
  if (doc->Parse(text.data(), text.size()) != tinyxml2::XML_SUCCESS) {
    throw std::invalid_argument(file + ": not well-formed XML: " + doc->ErrorStr());
  }
}

// The name WithNames marks an unnamed element with while it asks MuJoCo for its id.
constexpr std::string_view kMark = "evogait_mark_";

// An unnamed part that robot.toml must name, and the name it gets.
struct Naming {
  int type;  // mjOBJ_BODY, mjOBJ_GEOM or mjOBJ_SENSOR
  int id;
  std::string name;
};

bool IsSensor(const XMLElement* e) {
  const XMLElement* p = e->Parent() ? e->Parent()->ToElement() : nullptr;
  return p && std::strcmp(p->Name(), "sensor") == 0;
}

// A body or geom of the model (not a <default>'s geom).
bool InWorldbody(const XMLElement* e) {
  for (const tinyxml2::XMLNode* p = e->Parent(); p; p = p->Parent()) {
    const XMLElement* pe = p->ToElement();
    if (pe && std::strcmp(pe->Name(), "worldbody") == 0) return true;
  }
  return false;
}

// The text with each part of `namings` named. Which element compiles to which id is found by
// MuJoCo itself: every unnamed body, geom and sensor element is marked with a numbered name, the
// marked text compiled, and the marks read back by id; only the wanted elements keep a name.
std::string WithNames(const std::string& text, const std::vector<Naming>& namings,
                      const fs::path& model) {
  if (namings.empty()) return text;
  XMLDocument doc;
  Parse(&doc, text, model.string());
  std::vector<XMLElement*> all, marked;
  sim::Elements(doc.RootElement(), &all);
  for (XMLElement* e : all) {
    const std::string tag = e->Name();
    if (e->Attribute("name")) continue;
    if (!((tag == "body" || tag == "geom") && InWorldbody(e)) && !IsSensor(e)) continue;
    e->SetAttribute("name", fmt::format("{}{}", kMark, marked.size()).c_str());
    marked.push_back(e);
  }
  tinyxml2::XMLPrinter marked_text;
  doc.Print(&marked_text);
  // Under its own path, so that meshes and includes resolve as they do for the model.
  const sim::ModelPtr m =
      sim::LoadFromText(marked_text.CStr(), fs::absolute(model).string(), model.string());
  std::set<XMLElement*> keep;
  for (const Naming& n : namings) {
    const char* mark = mj_id2name(m.get(), n.type, n.id);
    if (!mark || std::string_view(mark).substr(0, kMark.size()) != kMark) {
      throw std::invalid_argument(fmt::format(
          "{}: {} #{} has no name and is not in this file (an <include>?): name it in the model "
          "so that robot.toml can",
          model.string(),
          n.type == mjOBJ_BODY   ? "body"
          : n.type == mjOBJ_GEOM ? "geom"
                                 : "sensor",
          n.id));
    }
    XMLElement* e = marked[std::stoul(mark + kMark.size())];
    e->SetAttribute("name", n.name.c_str());
    keep.insert(e);
  }
  for (XMLElement* e : marked) {
    if (!keep.count(e)) e->DeleteAttribute("name");
  }
  tinyxml2::XMLPrinter out;
  doc.Print(&out);
  return out.CStr();
}

// A name not yet taken by an object of `type`.
std::string FreeName(const mjModel* m, int type, const std::string& want,
                     std::set<std::string>* taken) {
  std::string name = want;
  for (int k = 2; mj_name2id(m, type, name.c_str()) >= 0 || taken->count(name); ++k) {
    name = fmt::format("{}_{}", want, k);
  }
  taken->insert(name);
  return name;
}

// The files an MJCF model refers to (meshes, skins, textures, height fields, includes), as
// paths relative to its folder, read from the model and the files it includes.
void ReferencedFiles(const fs::path& file, const fs::path& base, const std::string& shown,
                     std::vector<fs::path>* out) {
  XMLDocument doc;
  Parse(&doc, sim::ReadFile(file, "the model"), file.string());
  std::vector<XMLElement*> all;
  sim::Elements(doc.RootElement(), &all);
  std::string meshdir, texturedir;
  for (const XMLElement* e : all) {
    if (std::strcmp(e->Name(), "compiler") != 0) continue;
    if (const char* a = e->Attribute("assetdir")) meshdir = texturedir = a;
    if (const char* a = e->Attribute("meshdir")) meshdir = a;
    if (const char* a = e->Attribute("texturedir")) texturedir = a;
  }
  for (const XMLElement* e : all) {
    const std::string tag = e->Name();
    const bool mesh = tag == "mesh" || tag == "skin";
    if (!mesh && tag != "texture" && tag != "hfield" && tag != "include") continue;
    for (const tinyxml2::XMLAttribute* a = e->FirstAttribute(); a; a = a->Next()) {
      if (std::strncmp(a->Name(), "file", 4) != 0 || !*a->Value()) continue;
      const fs::path dir = tag == "include" ? "" : mesh ? meshdir : texturedir;
      const fs::path path = (dir / a->Value()).lexically_normal();
      if (path.is_absolute()) continue;  // found where it is, wherever the folder goes
      if (path.empty() || *path.begin() == "..") {
        throw std::invalid_argument(fmt::format(
            "{}: <{} {}=\"{}\"> lies outside the model's folder; robot init copies the files "
            "below it: move it in, or give an absolute path",
            shown, tag, a->Name(), a->Value()));
      }
      out->push_back(path);
      if (tag == "include") ReferencedFiles(base / path, base, shown, out);
    }
  }
}

// robot.toml's text for the robot `r` inferred from `model`.
class TomlWriter {
 public:
  TomlWriter(const Robot& r, const fs::path& model, const std::vector<std::string>& inferred,
             const std::vector<sim::MotorServo>& motors,
             const std::map<std::pair<int, int>, std::string>& names)
      : r_(r), m_(r.model()), model_(model), inferred_(inferred), motors_(motors), names_(names) {}

  std::string Write() {
    Header();
    Torso();
    Feet();
    Legs();
    Mirror();
    Standing();
    Fall();
    Servo();
    return out_;
  }

 private:
  std::string Name(int type, int id) const {
    if (const auto it = names_.find({type, id}); it != names_.end()) return it->second;
    return sim::ObjectName(m_, type, id);
  }
  std::string Joint(int i) const { return r_.joints()[i].name; }
  bool Said(const std::string& prefix) const {
    return std::any_of(inferred_.begin(), inferred_.end(),
                       [&](const std::string& s) { return s.rfind(prefix, 0) == 0; });
  }

  void Header() {
    out_ += fmt::format(
        "# Written by `evogait robot init` from {}.\n"
        "# Every value below is what evogait inferred from that model, with where it came from:\n"
        "# `evogait learn --robot` on this folder runs as `evogait learn --model` on the model\n"
        "# did. Edit freely; the keys are in docs/robot-toml.md.\n\n",
        model_.filename().string());
    out_ += Line("name = " + Quoted(r_.name()), "the model file's name");
    out_ += Line("model = \"model.xml\"", "the model, with any names added below");
  }

  void Torso() {
    out_ += "\n[torso]\n";
    const int torso = r_.torso_body();
    const bool free =
        m_->body_jntnum[torso] > 0 && m_->jnt_type[m_->body_jntadr[torso]] == mjJNT_FREE;
    out_ += Line("body = " + Quoted(Name(mjOBJ_BODY, r_.torso_body())),
                 free ? "the body with the free joint" : "the first body (no free joint)");
    Sensor("accelerometer", mjSENS_ACCELEROMETER, r_.accelerometer_adr());
    Sensor("gyro", mjSENS_GYRO, r_.gyro_adr());
  }

  void Sensor(const char* key, int type, int adr) {
    if (adr < 0) {
      out_ += fmt::format(
          "# {}: none in the model; evogait's own at the torso frame's origin (name a sensor\n"
          "# of the model here to use it)\n",
          key);
      return;
    }
    for (int s = 0; s < m_->nsensor; ++s) {
      if (m_->sensor_type[s] == type && m_->sensor_adr[s] == adr) {
        out_ += Line(fmt::format("{} = {}", key, Quoted(Name(mjOBJ_SENSOR, s))),
                     fmt::format("the model's first <{}>", key));
      }
    }
  }

  void Feet() {
    out_ += "\n# The lowest collision geom of each leaf body of the robot in the standing pose.\n";
    out_ += "[feet]\ngeoms = [";
    for (size_t f = 0; f < r_.feet().size(); ++f) {
      out_ += (f ? ", " : "") + Quoted(Name(mjOBJ_GEOM, r_.feet()[f]));
    }
    out_ += "]\n";
  }

  void Legs() {
    out_ +=
        "\n# One leg per foot, from the kinematic tree: the actuated joints from the torso down\n"
        "# to the foot's body.\n";
    for (const Leg& leg : r_.legs()) {
      out_ += "[[legs]]\nname = " + Quoted(leg.name) + "\njoints = [";
      for (size_t k = 0; k < leg.joints.size(); ++k) {
        out_ += (k ? ", " : "") + Quoted(Joint(leg.joints[k]));
      }
      out_ += "]\n";
      if (leg.foot >= 0) out_ += "foot = " + Quoted(Name(mjOBJ_GEOM, r_.feet()[leg.foot])) + "\n";
    }
  }

  void Mirror() {
    if (r_.mirror().empty()) {
      out_ +=
          "\n# No left/right mirror pairs were found (neither in the names nor in the geometry).\n";
      return;
    }
    out_ +=
        Said("mirror pairs (from the names")
            ? "\n# Left/right mirror pairs from the joint names; the sign from the joint axes\n"
              "# in the standing pose (-1: the mirrored motion is the negated angle).\n"
            : "\n# Left/right mirror pairs from the geometry (a left foot's mirror image on the\n"
              "# right); the sign from the joint axes in the standing pose.\n";
    for (const MirrorPair& p : r_.mirror()) {
      out_ += fmt::format("[[mirror]]\nleft = {}\nright = {}\nsign = {}\n", Quoted(Joint(p.left)),
                          Quoted(Joint(p.right)), p.sign > 0 ? 1 : -1);
    }
  }

  void Standing() {
    out_ += "\n[standing]\n";
    out_ += Line("torso_height_m = " + Exact(r_.standing_height()),
                 "the torso origin's height with the lowest geom on the floor");
    out_ += fmt::format(
        "# The standing pose: {}.\n"
        "# In radians, to the last digit; the comments give degrees (a\n"
        "# [standing.pose_deg] table may replace this one).\n",
        r_.standing_source());
    out_ += "[standing.pose_rad]\n";
    for (const ActuatedJoint& j : r_.joints()) {
      const bool hinge = m_->jnt_type[j.joint_id] == mjJNT_HINGE;
      out_ += Line(Key(j.name) + " = " + Exact(j.standing),
                   hinge ? fmt::format("{:.1f}°", j.standing / kDeg)
                         : fmt::format("{:.4f} m (a slide)", j.standing));
    }
  }

  void Fall() {
    const FallLimits& f = r_.fall();
    out_ +=
        "\n# evogait's defaults: a fall is the torso origin under 40 % of the standing height, or\n"
        "# its up axis tilted more than 60°, for 0.2 s.\n[fall]\n";
    out_ += "min_torso_height_m = " + Exact(f.min_torso_height) + "\n";
    out_ += "max_tilt_deg = " + ExactDeg(f.max_tilt) + "\n";
    out_ += "min_duration_s = " + Exact(f.min_duration) + "\n";
  }

  void Servo() {
    if (motors_.empty()) return;
    out_ +=
        "\n# The model's torque motors, driven as position servos: torque = kp (target - q), "
        "within\n"
        "# the motor's limit, and kd as joint damping. kp gives the full torque at 0.05 rad\n"
        "# of error (at most I / h^2, for a stable step), kd damps the inertia below the joint\n"
        "# critically (docs/robot-toml.md).\n[servo]\nfrom_motors = true\n";
    for (const sim::MotorServo& s : motors_) {
      out_ += fmt::format("[servo.joints.{}]\n", Key(s.joint));
      out_ +=
          Line("kp = " + Exact(s.gains.kp),
               s.kp_given ? "given" : fmt::format("{:.4g} N·m over {:.3g} rad", s.limit, s.error));
      out_ += Line("kd = " + Exact(s.gains.kd),
                   s.kd_given ? "given" : fmt::format("critical for {:.3g} kg·m²", s.inertia));
    }
  }

  const Robot& r_;
  const mjModel* m_;
  fs::path model_;
  const std::vector<std::string>& inferred_;
  const std::vector<sim::MotorServo>& motors_;
  const std::map<std::pair<int, int>, std::string>& names_;
  std::string out_;
};

}  // namespace

RobotFolder RobotFolderOf(const fs::path& model, const std::vector<double>& pose,
                          const std::string& pose_source, const std::vector<fs::path>& mesh_paths) {
  std::string text;
  std::vector<std::string> inferred;
  sim::ModelPtr m = sim::LoadModelFile(model, &text, &inferred, mesh_paths, /*bare=*/true);
  const std::vector<sim::MotorServo> motors =
      sim::ServosFromMotors(m.get(), model.string(), &inferred);
  sim::RobotParts parts =
      sim::InferRobot(m.get(), model.stem().string(), model.string(), &inferred);
  std::shared_ptr<const Robot> robot =
      RobotLoader::Make(std::move(m), std::move(parts), model.string(), text);
  if (!pose.empty()) robot = robot->WithStandingPose(pose, pose_source);
  const mjModel* mm = robot->model();

  RobotFolder folder;
  // Names for the unnamed parts robot.toml names.
  std::vector<Naming> namings;
  std::set<std::string> taken;
  auto name = [&](int type, int id, const std::string& want) {
    if (id < 0 || mj_id2name(mm, type, id)) return;
    for (const Naming& n : namings) {
      if (n.type == type && n.id == id) return;
    }
    namings.push_back({type, id, FreeName(mm, type, want, &taken)});
    folder.notes.push_back(fmt::format("named {} #{} '{}' in model.xml",
                                       type == mjOBJ_BODY   ? "body"
                                       : type == mjOBJ_GEOM ? "geom"
                                                            : "sensor",
                                       id, namings.back().name));
  };
  name(mjOBJ_BODY, robot->torso_body(), "torso");
  for (const int g : robot->feet()) {
    // A geom named as its body (the names of geoms and bodies are apart) when that names a
    // foot already ("fl_foot", "toe3"), else BODY_foot.
    const char* body = mj_id2name(mm, mjOBJ_BODY, mm->geom_bodyid[g]);
    const std::string lower = body ? sim::Lower(body) : "";
    const bool says_foot =
        lower.find("foot") != std::string::npos || lower.find("toe") != std::string::npos;
    name(mjOBJ_GEOM, g,
         !body       ? "foot"
         : says_foot ? std::string(body)
                     : std::string(body) + "_foot");
  }
  for (int s = 0; s < mm->nsensor; ++s) {
    if (mm->sensor_adr[s] == robot->accelerometer_adr() &&
        mm->sensor_type[s] == mjSENS_ACCELEROMETER) {
      name(mjOBJ_SENSOR, s, "accelerometer");
    }
    if (mm->sensor_adr[s] == robot->gyro_adr() && mm->sensor_type[s] == mjSENS_GYRO) {
      name(mjOBJ_SENSOR, s, "gyro");
    }
  }
  std::map<std::pair<int, int>, std::string> names;
  for (const Naming& n : namings) names[{n.type, n.id}] = n.name;

  const bool urdf = sim::Lower(model.extension().string()) == ".urdf";
  // A URDF's MJCF loads from anywhere: its meshdir is absolute.
  std::string xml =
      WithNames(text, namings, model.parent_path() / (urdf ? "model.xml" : model.filename()));
  if (urdf && mm->nmesh > 0) {
    // The folder gets copies of the meshes in meshes/.
    XMLDocument doc;
    Parse(&doc, xml, model.string());
    XMLElement* compiler = doc.RootElement()->FirstChildElement("compiler");
    const char* meshdir = compiler ? compiler->Attribute("meshdir") : nullptr;
    if (meshdir) {
      std::vector<XMLElement*> all;
      sim::Elements(doc.RootElement(), &all);
      for (XMLElement* e : all) {
        const char* file = e->Attribute("file");
        if (std::strcmp(e->Name(), "mesh") == 0 && file) {
          folder.files.emplace_back(fs::path(meshdir) / file, fs::path("meshes") / file);
        }
      }
      compiler->SetAttribute("meshdir", "meshes/");
      tinyxml2::XMLPrinter out;
      doc.Print(&out);
      xml = out.CStr();
    }
  } else if (!urdf) {
    std::vector<fs::path> files;
    const fs::path base = fs::absolute(model).parent_path();
    ReferencedFiles(model, base, model.string(), &files);
    for (const fs::path& f : files) folder.files.emplace_back(base / f, f);
  }
  folder.model_xml = std::move(xml);
  folder.robot_toml = TomlWriter(*robot, model, inferred, motors, names).Write();
  return folder;
}

}  // namespace evogait
