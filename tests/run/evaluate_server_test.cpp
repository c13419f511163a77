#include "evogait/run/evaluate_server.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "../test_util.hpp"

namespace evogait {
namespace {

LearnConfig Tiny() {
  LearnConfig c;
  c.robot = "quadruped";
  c.budget = 24;
  c.workers = 2;
  c.seed = 5;
  c.Set("episode.duration=0.5");
  c.Set("episode.settle=0.2");
  return c;
}

nlohmann::json Ask(EvaluateServer& server, const nlohmann::json& request) {
  return nlohmann::json::parse(server.Handle(request.dump()));
}

// The same numbers as a learn run: genome k of (generation g, first_index i) scores exactly what
// the run recorded for individual i + k of generation g, whatever the batch and the workers.
TEST(EvaluateServerTest, ScoresWhatTheLearnRunRecorded) {
  const ResolvedRun run = Resolve(Tiny());
  struct Recorded {
    int64_t generation;
    std::vector<Genome> genomes;
    std::vector<double> fitness;
  };
  std::vector<Recorded> recorded;
  LearnHooks hooks;
  hooks.record = [&](const GenerationRecord& r) {
    Recorded g{r.stats.generation, r.genomes, {}};
    for (const Evaluation& e : r.evaluations) g.fitness.push_back(e.fitness);
    recorded.push_back(g);
  };
  Learn(run.setup, hooks);
  ASSERT_GE(recorded.size(), 2u);
  const Recorded& second = recorded[1];
  ASSERT_GE(second.genomes.size(), 4u);
  for (const int workers : {1, 2}) {
    EvaluateServer server(run, workers);
    // The middle of the generation: individuals 2 and 3.
    const nlohmann::json a = Ask(server, {{"op", "evaluate"},
                                          {"genomes", {second.genomes[2], second.genomes[3]}},
                                          {"generation", second.generation},
                                          {"first_index", 2},
                                          {"id", "x"}});
    ASSERT_FALSE(a.contains("error")) << a.dump();
    EXPECT_EQ(a["id"], "x");
    EXPECT_EQ(a["protocol"], kProtocolVersion);
    ASSERT_EQ(a["results"].size(), 2u);
    const double f2 = a["results"][0]["fitness"].get<double>();
    EXPECT_EQ(std::memcmp(&f2, &second.fitness[2], sizeof(double)), 0) << workers;
    EXPECT_EQ(a["results"][1]["fitness"].get<double>(), second.fitness[3]) << workers;
    EXPECT_TRUE(a["results"][0]["metrics"].contains("mean_speed"));
    const nlohmann::json r = Ask(server, {{"op", "replay"},
                                          {"genome", second.genomes[3]},
                                          {"generation", second.generation},
                                          {"index", 3}});
    EXPECT_EQ(r["result"]["fitness"].get<double>(), second.fitness[3]);
  }
}

TEST(EvaluateServerTest, TheSpaceIsTheGaitsInItsUnits) {
  const ResolvedRun run = Resolve(Tiny());
  EvaluateServer server(run, 1);
  const nlohmann::json s = Ask(server, {{"op", "space"}});
  EXPECT_EQ(s["op"], "space");
  EXPECT_EQ(s["robot"], "quadruped");
  EXPECT_EQ(s["gait"], run.gait());
  EXPECT_EQ(s["seed"], 5);
  EXPECT_EQ(s["dim"], run.setup.space.dim());
  EXPECT_EQ(s["names"].get<std::vector<std::string>>(), run.ParameterNames());
  EXPECT_EQ(s["lower"].get<Genome>(), run.setup.space.Lower());
  EXPECT_EQ(s["upper"].get<Genome>(), run.setup.space.Upper());
  EXPECT_EQ(s["initial"].get<Genome>(), run.setup.space.Initial());
}

// Values outside the bounds are projected onto them and said; the unit box maps onto the
// bounds; without metrics only the fitness comes back.
TEST(EvaluateServerTest, OutOfBoundsValuesAreProjectedAndSaid) {
  const ResolvedRun run = Resolve(Tiny());
  const SearchSpace& space = run.setup.space;
  EvaluateServer server(run, 1);
  Genome far = space.Initial();
  far[0] = space[0].hi + 5;
  Genome edge = space.Initial();
  edge[0] = space[0].hi;
  const nlohmann::json a = Ask(server, {{"op", "evaluate"}, {"genomes", {far, edge}}});
  ASSERT_EQ(a["warnings"].size(), 1u);
  EXPECT_EQ(a["warnings"][0],
            fmt::format("genomes[0][0] ({}) = {} is outside [{}, {}]: evaluated at {}",
                        space[0].name, far[0], space[0].lo, space[0].hi, space[0].hi));
  EXPECT_EQ(a["results"][0]["fitness"], a["results"][1]["fitness"]);

  // On the unit box: the genome its bounds map it to.
  const Genome unit = space.Normalize(edge);
  const nlohmann::json n = Ask(
      server, {{"op", "evaluate"}, {"genomes", {unit}}, {"normalized", true}, {"metrics", false}});
  const nlohmann::json u =
      Ask(server, {{"op", "evaluate"}, {"genomes", {space.Denormalize(unit)}}});
  EXPECT_EQ(n["results"][0]["fitness"], u["results"][0]["fitness"]);
  EXPECT_FALSE(n["results"][0].contains("metrics"));
  EXPECT_FALSE(n.contains("warnings"));
}

// Every bad request gets one error line, with its id, and the server goes on serving.
TEST(EvaluateServerTest, BadRequestsAreAnsweredWithAnErrorAndServingGoesOn) {
  const ResolvedRun run = Resolve(Tiny());
  EvaluateServer server(run, 1);
  const size_t dim = run.setup.space.dim();
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"{\"op\":\"evaluate\",\"genomes\":[[1,2]],\"id\":7}",
       fmt::format("genomes[0] has 2 values, the search space has {}", dim)},
      {"{\"op\":\"evaluate\",\"genomes\":[[1,null]]}",
       "\"genomes[0]\"[1] must be a number, got null"},
      {"{\"op\":\"evaluate\",\"genomes\":[],\"genration\":2}",
       "evaluate: unknown key 'genration'; valid: first_index, generation, genomes, id, metrics, "
       "normalized, op, protocol; did you mean 'generation'?"},
      {"{\"op\":\"evaluate\",\"genomes\":[],\"generation\":0}",
       "\"generation\" must be an integer >= 1, got 0"},
      {"{\"op\":\"evaluate\"}", "evaluate: \"genomes\" is missing"},
      {"{\"op\":\"space\",\"protocol\":2}",
       "protocol 2 is newer than this evogait's (1): update evogait"},
      {"{\"genomes\":[]}", "\"op\" is missing; valid: evaluate, quit, replay, space"},
      {"[1,2]", "a request is a JSON object, got [1,2]"},
      {"{\"op\":\"evaluate\",\"genomes\":[[1e400]]}", "not JSON: number overflow parsing '1e400'"},
      {"{\"op\":\"evaluate\",",
       "not JSON: parse error at line 1, column 18: syntax error while "
       "parsing object key - unexpected end of input; expected string "
       "literal"},
  };
  for (const auto& [line, message] : cases) {
    const nlohmann::json a = nlohmann::json::parse(server.Handle(line));
    EXPECT_EQ(a["error"], message) << line;
    EXPECT_EQ(a["protocol"], kProtocolVersion);
  }
  EXPECT_EQ(nlohmann::json::parse(server.Handle(cases[0].first))["id"], 7);
  // Serving goes on: a good request after them all, then quit ends it before the rest.
  std::istringstream in(cases[0].first + "\n\n{\"op\":\"space\"}\n{\"op\":\"quit\"}\n" +
                        "{\"op\":\"space\"}\n");
  std::ostringstream out;
  EXPECT_EQ(server.Serve(in, out), 3);
  std::istringstream answers(out.str());
  std::string line;
  std::vector<nlohmann::json> got;
  while (std::getline(answers, line)) got.push_back(nlohmann::json::parse(line));
  ASSERT_EQ(got.size(), 3u);
  EXPECT_TRUE(got[0].contains("error"));
  EXPECT_EQ(got[1]["op"], "space");
  EXPECT_EQ(got[2]["op"], "quit");
}

}  // namespace
}  // namespace evogait
