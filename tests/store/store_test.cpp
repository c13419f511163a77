#include "evogait/store/store.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include "../test_util.hpp"

namespace evogait {
namespace {

using test::ErrorOf;
namespace fs = std::filesystem;

std::string FreshPath(const std::string& name) {
  const std::string path = ::testing::TempDir() + "/store_test_" + name + ".db";
  for (const char* suffix : {"", "-wal", "-shm", "-journal"}) fs::remove(path + suffix);
  return path;
}

std::string Bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Runs SQL on the file directly, as another program would.
void Sql(const std::string& path, const std::string& sql) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  char* err = nullptr;
  const int rc = sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &err);
  EXPECT_EQ(rc, SQLITE_OK) << (err ? err : "");
  sqlite3_free(err);
  sqlite3_close(db);
}

int64_t Count(const std::string& path, const std::string& sql) {
  sqlite3* db = nullptr;
  sqlite3_open(path.c_str(), &db);
  sqlite3_stmt* st = nullptr;
  sqlite3_prepare_v2(db, sql.c_str(), -1, &st, nullptr);
  int64_t n = -1;
  if (sqlite3_step(st) == SQLITE_ROW) n = sqlite3_column_int64(st, 0);
  sqlite3_finalize(st);
  sqlite3_close(db);
  return n;
}

RunRecord Start() {
  RunRecord s;
  s.name = "test-run";
  s.config = {{"seed", 9}};
  s.seed = 9;
  s.robot = "tiny";
  s.gait = "oscillator";
  s.optimizer = "cmaes";
  s.fitness = "distance-stability";
  s.parameter_names = {"a", "b"};
  s.model_text = "<mujoco/>";
  s.toml_text = "name = \"tiny\"\n";
  return s;
}

// One synthetic generation of two individuals.
struct FakeGeneration {
  GenerationStats stats;
  std::vector<IndividualRecord> individuals{2};
  CheckpointRecord checkpoint;
  int64_t episodes = 0;
  std::vector<std::string> stop;

  explicit FakeGeneration(int64_t g) {
    stats.generation = g;
    stats.evaluations = 2 * g;
    stats.best_fitness = 0.3 + 0.4;  // not exactly 0.7: stored as is
    stats.best_speed_mps = 0.2;
    stats.generation_best = 0.7;
    stats.generation_mean = 0.5;
    stats.generation_sd = 0.1;
    stats.wall_s = 1.5;
    stats.stats = {{"sigma", 0.09}, {"generation", static_cast<double>(g)}};
    IndividualRecord& a = individuals[0];
    a.genome = {0.1 + 0.2, 1.0 / 3};
    a.normalized = {0.25, 0.5};
    a.fitness = 0.3 + 0.4;
    a.flags = {{"fell", false},    {"crawling", true},   {"shuffling", false},
               {"sliding", false}, {"straining", false}, {"unstable", false}};
    a.metrics = {{"mean_speed", 0.2}, {"foot_contact_share", {0.5, 0.25}}};
    a.episodes = 1;
    IndividualRecord& b = individuals[1];
    b.genome = {-2.5e-17, 7.0};
    b.normalized = {0.125, 0.0625};
    b.fitness = -1e3;
    b.flags = {{"unstable", true}};
    b.metrics = {{"unstable_reason", "bad qacc"}};
    b.episodes = 1;
    checkpoint.generation = g;
    checkpoint.optimizer_state = {{"mean", {0.1, 0.2}}, {"rng", "123 456"}};
    checkpoint.loop = {{"evaluations", 2 * g}, {"episodes", 2 * g}};
    episodes = 2 * g;
  }
  void Record(RunStore& store, int64_t run_id) const {
    store.RecordGeneration(run_id, stats, individuals, checkpoint, episodes, stop);
  }
};

TEST(StoreTest, ANewFileGetsEveryTableTheSchemaVersionAndWal) {
  const std::string path = FreshPath("schema");
  { RunStore store(path); }
  for (const char* table :
       {"meta", "runs", "generations", "individuals", "optimizer_stats", "checkpoints", "sweeps"}) {
    EXPECT_EQ(
        Count(path, std::string("SELECT count(*) FROM sqlite_master WHERE name = '") + table + "'"),
        1)
        << table;
  }
  EXPECT_EQ(Count(path, "SELECT value FROM meta WHERE key = 'schema_version'"),
            kStoreSchemaVersion);
  sqlite3* db = nullptr;
  sqlite3_open(path.c_str(), &db);
  sqlite3_stmt* st = nullptr;
  sqlite3_prepare_v2(db, "PRAGMA journal_mode", -1, &st, nullptr);
  ASSERT_EQ(sqlite3_step(st), SQLITE_ROW);
  EXPECT_STREQ(reinterpret_cast<const char*>(sqlite3_column_text(st, 0)), "wal");
  sqlite3_finalize(st);
  sqlite3_close(db);
  // Opening it again keeps what is there.
  RunStore again(path);
  EXPECT_TRUE(again.Runs().empty());
}

TEST(StoreTest, AGenerationRoundTripsBitForBit) {
  const std::string path = FreshPath("roundtrip");
  RunStore store(path);
  const int64_t id = store.BeginRun(Start());
  EXPECT_EQ(id, 1);
  const FakeGeneration g1(1), g2(2);
  g1.Record(store, id);
  g2.Record(store, id);

  const RunRecord run = store.Load(id);
  EXPECT_EQ(run.status, "running");
  EXPECT_EQ(run.name, "test-run");
  EXPECT_EQ(run.model_text, "<mujoco/>");
  EXPECT_EQ(run.toml_text, "name = \"tiny\"\n");
  EXPECT_EQ(run.parameter_names, (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(run.config, Start().config);
  EXPECT_EQ(run.generations, 2);
  EXPECT_EQ(run.evaluations, 4);
  EXPECT_EQ(run.episodes, 4);
  EXPECT_EQ(run.best_fitness, 0.3 + 0.4);
  EXPECT_EQ(run.best_speed_mps, 0.2);

  const std::vector<IndividualRecord> ind = store.Individuals(id);
  ASSERT_EQ(ind.size(), 4u);
  EXPECT_EQ(ind[0].genome, g1.individuals[0].genome);  // 0.1 + 0.2 and 1/3 exactly
  EXPECT_EQ(ind[1].genome, g1.individuals[1].genome);
  EXPECT_EQ(ind[0].normalized, g1.individuals[0].normalized);
  EXPECT_EQ(ind[0].fitness, 0.3 + 0.4);
  EXPECT_EQ(ind[0].flags["crawling"], true);
  EXPECT_EQ(ind[0].flags["unstable"], false);
  EXPECT_EQ(ind[1].flags["unstable"], true);
  EXPECT_EQ(ind[1].flags["crawling"], false);  // a flag not given is false
  EXPECT_EQ(ind[1].metrics["unstable_reason"], "bad qacc");
  EXPECT_EQ(ind[0].metrics, g1.individuals[0].metrics);
  EXPECT_EQ(ind[2].generation, 2);
  EXPECT_EQ(ind[3].index, 1);

  const std::vector<GenerationStats> gens = store.Generations(id);
  ASSERT_EQ(gens.size(), 2u);
  EXPECT_EQ(gens[1].generation, 2);
  EXPECT_EQ(gens[1].stats, g2.stats.stats);
  EXPECT_EQ(gens[0].generation_sd, 0.1);
  EXPECT_EQ(gens[0].best_speed_mps, 0.2);

  const CheckpointRecord cp = store.Checkpoint(id);
  EXPECT_EQ(cp.generation, 2);
  EXPECT_EQ(cp.optimizer_state, g2.checkpoint.optimizer_state);
  EXPECT_EQ(cp.loop, g2.checkpoint.loop);
  EXPECT_EQ(store.Checkpoint(id, 1).loop["evaluations"], 2);

  EXPECT_EQ(store.IndividualByRank(id, 1).fitness, 0.3 + 0.4);
  EXPECT_EQ(store.IndividualByRank(id, 1).id, 1);  // ties go to the first recorded
  EXPECT_EQ(store.IndividualByRank(id, 4).fitness, -1e3);
  EXPECT_EQ(ErrorOf([&] { store.IndividualByRank(id, 5); }),
            "--rank must be in [1, 4] (run 1 has 4 individuals), got 5");
  EXPECT_EQ(store.IndividualById(id, 3).generation, 2);
  EXPECT_EQ(ErrorOf([&] { store.IndividualById(id, 99); }),
            "--individual: run 1 has no individual 99");

  store.FinishRun(id, {{"best_fitness", 0.7}}, "Budget");
  EXPECT_EQ(store.Load(id).status, "finished");
  EXPECT_EQ(store.Load(id).stop_reason, "Budget");
  EXPECT_EQ(store.Load(id).summary["best_fitness"], 0.7);
  store.MarkResumed(id);
  EXPECT_EQ(store.Load(id).status, "running");
  store.FinishRun(id, {}, "Interrupted");
  EXPECT_EQ(store.Runs().at(0).status, "interrupted");
}

TEST(StoreTest, RemovingARunTakesEverythingOfItAndNothingElse) {
  const std::string path = FreshPath("remove");
  RunStore store(path);
  const int64_t a = store.BeginRun(Start());
  const int64_t b = store.BeginRun(Start());
  FakeGeneration(1).Record(store, a);
  FakeGeneration(2).Record(store, a);
  FakeGeneration(1).Record(store, b);
  EXPECT_EQ(store.RemoveRun(a), 4);
  EXPECT_EQ(ErrorOf([&] { store.Load(a); }), fmt::format("run 1 is not in {}", path));
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  for (const char* table : {"individuals", "generations", "optimizer_stats", "checkpoints"}) {
    sqlite3_stmt* st = nullptr;
    const std::string sql = fmt::format("SELECT count(*) FROM {} WHERE run_id = 1", table);
    ASSERT_EQ(sqlite3_prepare_v2(db, sql.c_str(), -1, &st, nullptr), SQLITE_OK);
    ASSERT_EQ(sqlite3_step(st), SQLITE_ROW);
    EXPECT_EQ(sqlite3_column_int64(st, 0), 0) << table;
    sqlite3_finalize(st);
  }
  sqlite3_close(db);
  ASSERT_EQ(store.Runs().size(), 1u);
  EXPECT_EQ(store.Individuals(b).size(), 2u);
  EXPECT_EQ(store.Checkpoint(b).generation, 1);
  EXPECT_EQ(ErrorOf([&] { store.RemoveRun(a); }), fmt::format("run 1 is not in {}", path));
}

// The dashboard's connection: it reads everything, the generations after one it has, and
// cannot write even a file it could.
TEST(StoreTest, AReadOnlyConnectionReadsAndNeverWrites) {
  const std::string path = FreshPath("read_only");
  int64_t a = 0;
  {
    RunStore store(path);
    a = store.BeginRun(Start());
    for (int g = 1; g <= 3; ++g) FakeGeneration(g).Record(store, a);
  }
  std::ifstream in(path, std::ios::binary);
  const std::string before((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  RunStore reader(path, RunStore::Mode::kReadOnly);
  EXPECT_EQ(reader.Runs().size(), 1u);
  const std::vector<GenerationStats> later = reader.Generations(a, 1);
  ASSERT_EQ(later.size(), 2u);
  EXPECT_EQ(later[0].generation, 2);
  EXPECT_EQ(later[1].stats, reader.Generations(a).back().stats);
  EXPECT_THROW(reader.TagRun(a, "x"), std::exception);
  EXPECT_THROW(reader.BeginRun(Start()), std::exception);
  EXPECT_THROW(reader.RemoveRun(a), std::exception);
  EXPECT_EQ(reader.Individuals(a).size(), 6u);
  std::ifstream again(path, std::ios::binary);
  const std::string after((std::istreambuf_iterator<char>(again)),
                          std::istreambuf_iterator<char>());
  EXPECT_EQ(after, before);
  EXPECT_EQ(ErrorOf([&] { RunStore(path + ".none", RunStore::Mode::kReadOnly); }),
            path + ".none: no such run database (evogait learn records runs into it)");
}

TEST(StoreTest, TagsAreKeptInTheOrderGivenAndGoWithTheirRun) {
  const std::string path = FreshPath("tags");
  RunStore store(path);
  const int64_t a = store.BeginRun(Start());
  const int64_t b = store.BeginRun(Start());
  EXPECT_TRUE(store.Runs().at(0).tags.empty());  // no tags table yet
  EXPECT_TRUE(store.TagRun(a, "baseline"));
  EXPECT_TRUE(store.TagRun(a, "paper-fig3"));
  EXPECT_FALSE(store.TagRun(a, "baseline"));
  EXPECT_TRUE(store.TagRun(b, "baseline"));
  EXPECT_EQ(store.Load(a).tags, (std::vector<std::string>{"baseline", "paper-fig3"}));
  EXPECT_EQ(store.Runs().at(1).tags, (std::vector<std::string>{"baseline"}));
  EXPECT_TRUE(store.TagRun(a, "baseline", /*remove=*/true));
  EXPECT_FALSE(store.TagRun(a, "baseline", /*remove=*/true));
  EXPECT_EQ(store.Load(a).tags, (std::vector<std::string>{"paper-fig3"}));
  EXPECT_EQ(ErrorOf([&] { store.TagRun(a, "two words"); }),
            "TAG must be 1 to 64 characters without spaces or control characters, got \"two "
            "words\"");
  EXPECT_EQ(ErrorOf([&] { store.TagRun(9, "x"); }), fmt::format("run 9 is not in {}", path));
  store.RemoveRun(b);
  EXPECT_EQ(store.Load(a).tags, (std::vector<std::string>{"paper-fig3"}));
}

TEST(StoreTest, TheLastGenerationMarksTheRunFinishedInItsOwnTransaction) {
  const std::string path = FreshPath("stop");
  RunStore store(path);
  const int64_t id = store.BeginRun(Start());
  FakeGeneration g(1);
  g.stop = {"Budget"};
  g.Record(store, id);
  EXPECT_EQ(store.Load(id).status, "finished");
  EXPECT_EQ(store.Load(id).stop_reason, "Budget");
}

TEST(StoreTest, AGenerationIsRecordedOnceOnly) {
  const std::string path = FreshPath("once");
  RunStore store(path);
  const int64_t id = store.BeginRun(Start());
  FakeGeneration(1).Record(store, id);
  FakeGeneration(2).Record(store, id);
  EXPECT_EQ(ErrorOf([&] { FakeGeneration(2).Record(store, id); }),
            "run 1 already has 2 generations recorded, this process is at generation 2: is "
            "another process writing it?");
  EXPECT_EQ(store.Individuals(id).size(), 4u);
}

TEST(StoreTest, UnknownRunsAndBadIdsAreNamed) {
  const std::string path = FreshPath("unknown");
  RunStore store(path);
  EXPECT_EQ(ErrorOf([&] { store.Load(7); }), "run 7 is not in " + path);
  EXPECT_EQ(ErrorOf([&] { store.Individuals(7); }), "run 7 is not in " + path);
  EXPECT_EQ(ErrorOf([&] { store.MarkResumed(7); }), "run 7 is not in " + path);
  EXPECT_EQ(ErrorOf([] { RunStore::ParseRunId("x7"); }),
            "run id must be a positive integer, got 'x7'");
  EXPECT_EQ(ErrorOf([] { RunStore::ParseRunId("0"); }),
            "run id must be a positive integer, got '0'");
  EXPECT_EQ(RunStore::ParseRunId("12"), 12);
  const std::string missing = FreshPath("missing");
  EXPECT_EQ(ErrorOf([&] { RunStore(missing, RunStore::Mode::kExisting); }),
            missing + ": no such run database (evogait learn records runs into it)");
  EXPECT_FALSE(fs::exists(missing));
}

TEST(StoreTest, AFileThatIsNotAnEvogaitDatabaseIsRefusedAndLeftAsItWas) {
  const std::string text = FreshPath("text");
  std::ofstream(text) << "hello, this is not SQLite at all, but it is long enough to look like "
                         "a file with a header of one hundred bytes or more..................\n";
  const std::string before = Bytes(text);
  EXPECT_EQ(ErrorOf([&] { RunStore s(text); }), text + ": not an evogait database");
  EXPECT_EQ(Bytes(text), before);
  EXPECT_FALSE(fs::exists(text + "-wal"));

  const std::string other = FreshPath("other");
  Sql(other, "CREATE TABLE photos (id INTEGER PRIMARY KEY, path TEXT)");
  const std::string other_before = Bytes(other);
  EXPECT_EQ(ErrorOf([&] { RunStore s(other); }), other + ": not an evogait database");
  EXPECT_EQ(ErrorOf([&] { RunStore s(other, RunStore::Mode::kExisting); }),
            other + ": not an evogait database");
  EXPECT_EQ(Bytes(other), other_before);
}

TEST(StoreTest, ANewerSchemaIsRefusedAndLeftAsItWas) {
  const std::string path = FreshPath("newer");
  {
    RunStore store(path);
    store.BeginRun(Start());
  }
  Sql(path,
      "PRAGMA journal_mode = DELETE; UPDATE meta SET value = '2' WHERE key = "
      "'schema_version'");
  const std::string before = Bytes(path);
  EXPECT_EQ(ErrorOf([&] { RunStore s(path); }),
            path + ": schema version 2 is newer than this evogait's (1); use a newer evogait");
  EXPECT_EQ(Bytes(path), before);
}

// A damaged file is bad input naming the file (and the run), with the check to run; a missing
// table is found at opening, before anything is written.
TEST(StoreTest, ADamagedDatabaseIsNamedAndLeftAsItWas) {
  const std::string path = FreshPath("damaged");
  {
    RunStore store(path);
    const int64_t id = store.BeginRun(Start());
    FakeGeneration(1).Record(store, id);
  }
  Sql(path, "PRAGMA journal_mode = DELETE");
  const std::string check = "; check it with sqlite3 " + path + " 'PRAGMA integrity_check'";

  Sql(path, "UPDATE runs SET summary = '{'");
  {
    const RunStore store(path, RunStore::Mode::kExisting);
    EXPECT_EQ(ErrorOf([&] { store.Load(1); })
                  .rfind(path + ": run 1's stored record does not "
                                "read back ([json.exception.",
                         0),
              0u);
  }
  Sql(path,
      "UPDATE runs SET summary = '{}'; UPDATE individuals SET genome = '\"x\"' WHERE idx = 1");
  {
    const RunStore store(path, RunStore::Mode::kExisting);
    const std::string e = ErrorOf([&] { store.Individuals(1); });
    EXPECT_EQ(e.rfind(path + ": run 1's stored individual 2 does not read back (", 0), 0u) << e;
    EXPECT_EQ(e.substr(e.size() - check.size() + 2), check.substr(2)) << e;
  }
  Sql(path, "DROP TABLE checkpoints");
  const std::string before = Bytes(path);
  EXPECT_EQ(ErrorOf([&] { RunStore s(path); }),
            path + ": the run database lacks its table 'checkpoints' (damaged)" + check);
  EXPECT_EQ(Bytes(path), before);

  // Cut in half: the pages are gone.
  const std::string cut = FreshPath("cut");
  {
    RunStore store(cut);
    for (int r = 0; r < 20; ++r) {
      const int64_t id = store.BeginRun(Start());
      for (int g = 1; g <= 3; ++g) FakeGeneration(g).Record(store, id);
    }
  }
  Sql(cut, "PRAGMA journal_mode = DELETE");
  fs::resize_file(cut, fs::file_size(cut) / 2);
  const std::string cut_check = "; check it with sqlite3 " + cut + " 'PRAGMA integrity_check'";
  EXPECT_EQ(ErrorOf([&] {
              const RunStore store(cut, RunStore::Mode::kExisting);
              for (const RunRecord& r : store.Runs()) store.Individuals(r.id);
            }),
            cut + ": the run database is damaged (database disk image is malformed)" + cut_check);
}

TEST(StoreTest, AFailedGenerationRollsBackAndLeavesTheDatabaseUnchanged) {
  const std::string path = FreshPath("rollback");
  RunStore store(path);
  const int64_t id = store.BeginRun(Start());
  FakeGeneration(1).Record(store, id);
  // Another writer left a stats row of generation 2 behind: recording generation 2 fails on
  // its third table, after the generation and its individuals were written.
  Sql(path, "INSERT INTO optimizer_stats VALUES (1, 2, 'sigma', 1.0)");
  EXPECT_THROW(FakeGeneration(2).Record(store, id), std::runtime_error);
  EXPECT_EQ(Count(path, "SELECT count(*) FROM generations"), 1);
  EXPECT_EQ(Count(path, "SELECT count(*) FROM individuals"), 2);
  EXPECT_EQ(Count(path, "SELECT count(*) FROM checkpoints"), 1);
  EXPECT_EQ(store.Load(id).generations, 1);
  EXPECT_EQ(store.Checkpoint(id).generation, 1);
  // The connection is usable again.
  Sql(path, "DELETE FROM optimizer_stats WHERE generation = 2");
  FakeGeneration(2).Record(store, id);
  EXPECT_EQ(store.Load(id).generations, 2);
}

TEST(StoreTest, SweepsListTheirGridAndRuns) {
  const std::string path = FreshPath("sweep");
  RunStore store(path);
  const nlohmann::json grid = {{"sigma0", {0.05, 0.1}}, {"lambda", {25, 50}}};
  const int64_t sweep = store.BeginSweep(grid, "seed002");
  RunRecord s = Start();
  s.sweep_id = sweep;
  const int64_t a = store.BeginRun(s);
  store.BeginRun(Start());
  const int64_t b = store.BeginRun(s);
  const nlohmann::json j = store.Sweep(sweep);
  EXPECT_EQ(j["grid"], grid);
  EXPECT_EQ(j["name"], "seed002");
  EXPECT_EQ(j["runs"], nlohmann::json({a, b}));
  EXPECT_EQ(store.Load(a).sweep_id, sweep);
  EXPECT_FALSE(store.Load(2).sweep_id.has_value());
  EXPECT_EQ(ErrorOf([&] { store.Sweep(5); }), "sweep 5 is not in " + path);
}

TEST(StoreTest, TwoConnectionsWriteOneFileInTurn) {
  const std::string path = FreshPath("two");
  RunStore a(path), b(path);
  const int64_t ra = a.BeginRun(Start());
  const int64_t rb = b.BeginRun(Start());
  for (int64_t g = 1; g <= 3; ++g) {
    FakeGeneration(g).Record(a, ra);
    FakeGeneration(g).Record(b, rb);
  }
  EXPECT_EQ(a.Individuals(rb).size(), 6u);
  EXPECT_EQ(b.Load(ra).generations, 3);
}

}  // namespace
}  // namespace evogait
