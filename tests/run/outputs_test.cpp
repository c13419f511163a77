#include "evogait/run/outputs.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "../test_util.hpp"
#include "evogait/run/recording.hpp"

namespace evogait {
namespace {

using test::ErrorOf;

ResolvedRun Tiny() {
  LearnConfig c;
  c.budget = 24;
  c.workers = 2;
  c.seed = 5;
  c.Set("episode.duration=1");
  c.Set("episode.settle=0.2");
  return Resolve(c);
}

TEST(OutputsTest, OutputsAreWrittenWhole) {
  const ResolvedRun run = Tiny();
  Recording none;  // --no-db
  const RunRecord r = LearnRecorded(run, none);
  const std::string dir = ::testing::TempDir() + "/learn_outputs";
  std::filesystem::remove_all(dir);
  // What a write killed part-way left in the folder: removed by the next write.
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/run.json.tmp") << "{\"half";
  std::ofstream(dir + "/report.html.tmp") << "<html";
  std::ofstream(dir + "/notes.tmp") << "the user's own";
  WriteOutputs(r, run, dir);
  EXPECT_FALSE(std::filesystem::exists(dir + "/report.html.tmp"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/notes.tmp"));
  for (const char* f : {"best.json", "gait_cycle.csv", "generations.csv", "run.json"}) {
    EXPECT_TRUE(std::filesystem::exists(dir + "/" + f)) << f;
    EXPECT_FALSE(std::filesystem::exists(dir + "/" + f + ".tmp")) << f;
  }
  std::ifstream best(dir + "/best.json");
  const nlohmann::json j = nlohmann::json::parse(best);
  EXPECT_EQ(j["fitness"], r.best->fitness);
  EXPECT_EQ(j["genome"].size(), r.parameter_names.size());
  EXPECT_EQ(j["config"]["resolved"]["optimizer"], "cmaes");
  // One gait cycle at the control rate, plus the header.
  std::ifstream cycle(dir + "/gait_cycle.csv");
  int lines = 0;
  for (std::string line; std::getline(cycle, line);) ++lines;
  const double period = j["genome"]["period_s"].get<double>();
  EXPECT_NEAR(lines - 1, std::ceil(period / run.setup.task.episode.control_dt - 1e-9), 1.0);
}

// run.json holds what the report and the video need, and reads back as the record it was.
TEST(OutputsTest, RunJsonRoundTripsTheRecord) {
  const ResolvedRun run = Tiny();
  Recording none;
  const RunRecord r = LearnRecorded(run, none);
  const nlohmann::json j = nlohmann::json::parse(RunJson(r, "out").dump());
  EXPECT_EQ(j["format"], "evogait-run");
  EXPECT_EQ(j["name"], r.name);        // the run's own name; "out" only for a record without one
  EXPECT_TRUE(j["run_id"].is_null());  // not recorded in a database
  const RunRecord back = RunFromJson(j, "run.json");
  EXPECT_EQ(back.name, r.name);
  EXPECT_EQ(back.config, r.config);
  EXPECT_EQ(back.summary, r.summary);
  EXPECT_EQ(back.parameter_names, r.parameter_names);
  ASSERT_TRUE(back.best.has_value());
  EXPECT_EQ(back.best->genome, r.best->genome);
  EXPECT_EQ(back.best->fitness, r.best->fitness);
  EXPECT_EQ(back.best->metrics, r.best->metrics);
  ASSERT_EQ(back.log.size(), r.log.size());
  EXPECT_EQ(nlohmann::json(back.log), nlohmann::json(r.log));
  EXPECT_EQ(back.model_text, run.robot().model_text());
  EXPECT_EQ(back.robot, "quadruped");
  EXPECT_EQ(back.gait, "oscillator");
  // The same run resolves again from it alone.
  EXPECT_EQ(ResolveRecord(back).ConfigJson()["resolved"]["space"], r.config["resolved"]["space"]);

  nlohmann::json bad = j;
  bad.erase("best_genome");
  EXPECT_EQ(ErrorOf([&] { RunFromJson(bad, "x/run.json"); }),
            "x/run.json: missing key 'best_genome'");
  bad = j;
  bad["format"] = "other";
  EXPECT_EQ(ErrorOf([&] { RunFromJson(bad, "x/run.json"); }),
            "x/run.json: not an evogait run (no \"format\": \"evogait-run\")");
}

}  // namespace
}  // namespace evogait
