#include "evogait/report/report.hpp"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include "../test_util.hpp"
#include "evogait/run/outputs.hpp"
#include "evogait/run/recording.hpp"

namespace evogait {
namespace {

using test::ErrorOf;

// A free torso rotated by its qpos, a child on a hinge 0.5 m along the torso's x axis, geoms of
// several kinds (one hidden in group 3, one fully transparent).
constexpr const char* kMjcf = R"(
<mujoco>
  <worldbody>
    <geom name="floor" type="plane" size="0 0 1" rgba="0.2 0.3 0.4 1"/>
    <body name="torso" pos="0 0 1">
      <freejoint/>
      <geom name="box" type="box" size="0.1 0.2 0.3" pos="0.01 0 0" rgba="1 0 0 1"/>
      <geom name="hidden" type="sphere" size="0.05" group="3"/>
      <geom name="clear" type="sphere" size="0.05" rgba="1 1 1 0"/>
      <body name="arm" pos="0.5 0 0">
        <joint name="hinge" type="hinge" axis="0 0 1"/>
        <geom name="rod" type="capsule" size="0.02 0.1" rgba="0 1 0 0.5"/>
      </body>
    </body>
  </worldbody>
</mujoco>)";

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};

std::unique_ptr<mjModel, ModelDeleter> LoadInline(const std::string& text = kMjcf) {
  std::unique_ptr<mjVFS> vfs(new mjVFS);
  mj_defaultVFS(vfs.get());
  mj_makeEmptyFileVFS(vfs.get(), "m.xml", static_cast<int>(text.size()));
  const int f = mj_findFileVFS(vfs.get(), "m.xml");
  std::memcpy(vfs->filedata[f], text.data(), text.size());
  char error[500] = "";
  mjModel* m = mj_loadXML("m.xml", vfs.get(), error, sizeof(error));
  mj_deleteVFS(vfs.get());
  EXPECT_NE(m, nullptr) << error;
  return std::unique_ptr<mjModel, ModelDeleter>(m);
}

TEST(ReportTest, BodyPosesComeFromKinematicsOfEachFrame) {
  auto m = LoadInline();
  ASSERT_TRUE(m);
  ASSERT_EQ(m->nq, 8);  // free joint 7 + hinge 1
  Trajectory t;
  t.dt = 0.1;
  t.time = {0, 0.1};
  // Frame 0: torso at (1, 2, 3), identity. Frame 1: turned 90 degrees about z.
  const double c = std::sqrt(0.5);
  t.qpos = {{1, 2, 3, 1, 0, 0, 0, 0}, {1, 2, 3, c, 0, 0, c, 0}};
  const nlohmann::json j = BodyPosesJson(m.get(), t);
  EXPECT_EQ(j["bodies"], nlohmann::json({"torso", "arm"}));
  ASSERT_EQ(j["poses"].size(), 2u);
  const nlohmann::json& f0 = j["poses"][0];
  const nlohmann::json& f1 = j["poses"][1];
  ASSERT_EQ(f0.size(), 14u);
  EXPECT_DOUBLE_EQ(f0[0].get<double>(), 1);
  EXPECT_DOUBLE_EQ(f0[1].get<double>(), 2);
  EXPECT_DOUBLE_EQ(f0[2].get<double>(), 3);
  EXPECT_DOUBLE_EQ(f0[7].get<double>(), 1.5);  // the arm, 0.5 m along x
  EXPECT_DOUBLE_EQ(f0[8].get<double>(), 2);
  // Turned: the arm is now 0.5 m along y, and carries the torso's orientation.
  EXPECT_NEAR(f1[7].get<double>(), 1, 1e-4);
  EXPECT_NEAR(f1[8].get<double>(), 2.5, 1e-4);
  EXPECT_NEAR(f1[10].get<double>(), c, 1e-4);
  EXPECT_NEAR(f1[13].get<double>(), c, 1e-4);
  t.qpos[1].pop_back();
  EXPECT_EQ(ErrorOf([&] { BodyPosesJson(m.get(), t); }),
            "report: a frame has 7 qpos values, the model 8");
}

TEST(ReportTest, GeomsJsonHasVisibleGeomsInBodyFrames) {
  auto m = LoadInline();
  ASSERT_TRUE(m);
  const nlohmann::json j = ModelGeomsJson(m.get());
  const nlohmann::json& g = j["geoms"];
  ASSERT_EQ(g.size(), 3u);  // floor, box, rod: the group-3 and transparent spheres are hidden
  EXPECT_EQ(g[0]["type"], "plane");
  EXPECT_EQ(g[0]["body"], 0);
  EXPECT_EQ(g[1]["name"], "box");
  EXPECT_EQ(g[1]["type"], "box");
  EXPECT_EQ(g[1]["body"], 1);
  EXPECT_EQ(g[1]["size"], nlohmann::json({0.1, 0.2, 0.3}));
  EXPECT_EQ(g[1]["pos"], nlohmann::json({0.01, 0, 0}));
  EXPECT_EQ(g[1]["quat"], nlohmann::json({1, 0, 0, 0}));
  EXPECT_EQ(g[1]["rgba"], nlohmann::json({1, 0, 0, 1}));
  EXPECT_EQ(g[2]["type"], "capsule");
  EXPECT_EQ(g[2]["body"], 2);
  EXPECT_EQ(g[2]["size"][0], 0.02);
  EXPECT_EQ(g[2]["size"][1], 0.1);
  EXPECT_EQ(g[2]["rgba"][3], 0.5);
  EXPECT_TRUE(j["meshes"].empty());
}

// A robot as makers publish them, its collision primitives in group 3 and no visual geom that
// would be drawn: the hidden groups are drawn, so that the replay is not empty.
TEST(ReportTest, GeomsJsonDrawsHiddenGroupsWhenNothingElseShowsTheRobot) {
  std::string text = kMjcf;
  for (const std::string geom : {"name=\"box\"", "name=\"rod\""}) {
    text.replace(text.find(geom), geom.size(), geom + " group=\"3\"");
  }
  auto m = LoadInline(text);
  ASSERT_TRUE(m);
  const nlohmann::json j = ModelGeomsJson(m.get());
  const nlohmann::json& g = j["geoms"];
  std::vector<std::string> names;
  for (const nlohmann::json& geom : g) names.push_back(geom.value("name", ""));
  EXPECT_EQ(names, (std::vector<std::string>{"floor", "box", "hidden", "rod"}));
}

LearnConfig Tiny() {
  LearnConfig c;
  c.robot = "quadruped";
  c.budget = 12;
  c.workers = 1;
  c.seed = 3;
  c.Set("episode.duration=0.6");
  c.Set("episode.settle=0.2");
  return c;
}

// What `learn` leaves: the record of a finished run, not recorded in a database.
RunRecord Learned(const ResolvedRun& run) {
  Recording none;
  return LearnRecorded(run, none);
}

TEST(ReportTest, RunJsonRoundTripsAndTheReplayIsTheScoredEpisode) {
  const ResolvedRun resolved = Resolve(Tiny());
  const RunRecord result = Learned(resolved);
  const std::string dir = ::testing::TempDir() + "/report_test_run";
  std::filesystem::remove_all(dir);
  WriteOutputs(result, resolved, dir);
  const RecordedRun run = LoadRecordedRun(dir);
  // A --no-db run: its name and its folder, as given.
  ASSERT_FALSE(result.name.empty());
  EXPECT_EQ(run.label,
            result.name + " (" + std::filesystem::path(dir).lexically_normal().string() + ")");
  EXPECT_EQ(run.record.best->genome, result.best->genome);
  EXPECT_EQ(run.record.parameter_names, result.parameter_names);
  ASSERT_EQ(run.record.log.size(), result.log.size());
  EXPECT_EQ(run.record.log.back().evaluations, result.log.back().evaluations);
  EXPECT_EQ(run.record.log.back().wall_s, result.log.back().wall_s);
  EXPECT_EQ(run.record.summary, result.summary);
  EXPECT_FALSE(run.record.toml_text.empty());

  // Default fitness, nominal physics: walking the best genome again gives its very metrics.
  const Replay replay = ReplayBest(run);
  EXPECT_EQ(replay.metrics.torso_forward, result.best->metrics["torso_forward"]);
  EXPECT_EQ(replay.metrics.theta, result.best->metrics["theta"]);
  ASSERT_GE(replay.trajectory.qpos.size(), 15u);  // 0.6 s at 0.04 s a frame
  const nlohmann::json series = ReplaySeriesJson(*replay.robot, replay.trajectory);
  const size_t frames = replay.trajectory.qpos.size();
  for (const char* k : {"time", "forward", "speed", "height", "roll", "pitch", "yaw", "fallen"}) {
    EXPECT_EQ(series[k].size(), frames) << k;
  }
  // Fell or not, the per-frame state says the same by the episode's end.
  EXPECT_EQ(series["fallen"].back().get<int>() == 1, replay.metrics.fell);
  EXPECT_EQ(series["forward"][0], 0);
  EXPECT_EQ(series["joints"].size(), replay.robot->joints().size());
  EXPECT_NEAR(series["forward"].back().get<double>(),
              result.best->metrics["torso_forward"].get<double>(), 0.01);

  std::filesystem::remove(dir + "/run.json");
  EXPECT_EQ(ErrorOf([&] { LoadRecordedRun(dir); }),
            "'" + dir + "' has no run.json: not an output folder of evogait learn");
  EXPECT_EQ(ErrorOf([&] { LoadRecordedRun(dir + "/nope"); }),
            "'" + dir + "/nope' is not a folder (give learn's --out folder)");
  std::filesystem::remove_all(dir);
}

// Two runs of one name (the same folder name, or the same run twice) get two names; the
// optimizer's counters travel with the log, one array each.
TEST(ReportTest, RunsHaveDistinctNamesAndTheOptimizersCounters) {
  LearnConfig config = Tiny();
  config.budget = 24;
  const ResolvedRun resolved = Resolve(config);
  const RunRecord result = Learned(resolved);
  const std::string root =
      (std::filesystem::path(::testing::TempDir()) / "report_names").lexically_normal();
  const std::string a = root + "/a/evogait-out";
  const std::string b = root + "/b/evogait-out";
  WriteOutputs(result, resolved, a);
  WriteOutputs(result, resolved, b);
  const RecordedRun run_a = LoadRecordedRun(a);
  const nlohmann::json data = ReportData({run_a, LoadRecordedRun(b), run_a});
  const std::string name = result.name;
  EXPECT_EQ(data["runs"][0]["name"], name + " (" + a + ")");
  EXPECT_EQ(data["runs"][1]["name"], name + " (" + b + ")");
  EXPECT_EQ(data["runs"][2]["name"], name + " (" + a + ") (2)");

  const nlohmann::json& log = data["runs"][0]["log"];
  const size_t generations = result.log.size();
  ASSERT_GT(generations, 1u);
  EXPECT_EQ(log["best"].size(), generations);
  for (const char* k : {"sigma", "axis_ratio", "condition", "axis_length_01"}) {
    ASSERT_TRUE(log["stats"].contains(k)) << k;
    EXPECT_EQ(log["stats"][k].size(), generations) << k;
  }
  // Six significant digits, whatever the scale.
  const double sigma = result.log.back().stats.at("sigma");
  EXPECT_NEAR(log["stats"]["sigma"].back().get<double>(), sigma, 1e-5 * sigma);
  std::filesystem::remove_all(root);
}

// A run recorded in a database is "name #id", from the database or from its output folder.
TEST(ReportTest, RecordedRunIsNamedWithItsId) {
  const ResolvedRun resolved = Resolve(Tiny());
  RunRecord result = Learned(resolved);
  result.id = 42;
  const std::string dir = ::testing::TempDir() + "/report_id";
  WriteOutputs(result, resolved, dir);
  const RecordedRun run = LoadRecordedRun(dir);
  EXPECT_EQ(run.label, result.name + " #42");
  EXPECT_EQ(run.record.id, 42);
  std::filesystem::remove_all(dir);
}

// A get-up run is replayed as it was learned: its own motion (here the back one), lying that
// way, so the replay is the scored episode (the default front motion from standing was played
// before, and threw where the two motions differ in size).
TEST(ReportTest, GetupRunReplaysItsMotionFromLying) {
  LearnConfig config;
  config.robot = "brat";
  config.task = "getup-back";
  config.budget = 6;
  config.workers = 1;
  config.seed = 1;
  const ResolvedRun resolved = Resolve(config);
  const RunRecord result = Learned(resolved);
  const std::string dir = ::testing::TempDir() + "/report_test_getup";
  std::filesystem::remove_all(dir);
  WriteOutputs(result, resolved, dir);
  const Replay replay = ReplayBest(LoadRecordedRun(dir));
  EXPECT_EQ(replay.metrics.stood_up, result.best->metrics["stood_up"]);
  EXPECT_EQ(replay.metrics.time_to_stand, result.best->metrics["time_to_stand"]);
  ASSERT_FALSE(replay.trajectory.qpos.empty());
  // Torso origin height (free joint qpos[2]) in the first frame: lying, not standing.
  EXPECT_LT(replay.trajectory.qpos.front()[2], 0.5 * replay.robot->standing_height());
  std::filesystem::remove_all(dir);
}

TEST(ReportTest, HtmlIsSelfContained) {
  const ResolvedRun resolved = Resolve(Tiny());
  const RunRecord result = Learned(resolved);
  const RecordedRun run{"run </script> <b>", result, resolved};
  const std::string html = ReportHtml({run, run});
  // Nothing to fetch: no src= or href= attribute naming a scheme other than data: and blob:
  // (made in the page: the charts' PNG export), no <link>, no module imports.
  EXPECT_FALSE(std::regex_search(
      html, std::regex(R"((src|href)\s*=\s*["']?\s*(?!data:|blob:)[a-z]+:)", std::regex::icase)));
  EXPECT_FALSE(std::regex_search(html, std::regex(R"(<script[^>]*\ssrc\s*=)")));
  EXPECT_EQ(html.find("<link"), std::string::npos);
  // The viewer is inlined whole, and the data ends only where it should ("</" escaped).
  EXPECT_NE(html.find(std::string(ViewerBundle())), std::string::npos);
  EXPECT_GT(ViewerBundle().size(), 100000u);  // three.js is in it
  const std::string open = "<script type=\"application/json\" id=\"evogait-data\">";
  const size_t a = html.find(open) + open.size();
  const size_t b = html.find("</script>", a);
  const nlohmann::json data = nlohmann::json::parse(html.substr(a, b - a));
  ASSERT_EQ(data["runs"].size(), 2u);
  EXPECT_EQ(data["runs"][0]["name"], "run </script> <b>");
  EXPECT_EQ(data["runs"][0]["log"]["best"].size(), result.log.size());
  EXPECT_EQ(data["runs"][0]["replay"]["poses"].size(),
            data["runs"][0]["replay"]["series"]["time"].size());
  EXPECT_NE(html.find("<title>evogait report: run &lt;/script> &lt;b>, run"), std::string::npos);
  EXPECT_EQ(ErrorOf([] { ReportHtml({}); }), "report: no run given");
}

}  // namespace
}  // namespace evogait
