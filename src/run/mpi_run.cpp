#include "evogait/run/mpi_run.hpp"

#include <fmt/format.h>
#include <mujoco/mujoco.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string_view>
#include <thread>
#include <vector>

#include "evogait/run/recording.hpp"

namespace evogait {
namespace {

// FNV-1a, 64 bits: a digest to compare, not a defence against anyone.
uint64_t Fnv1a(const void* data, size_t n, uint64_t h = 1469598103934665603ull) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (size_t i = 0; i < n; ++i) {
    h ^= p[i];
    h *= 1099511628211ull;
  }
  return h;
}

constexpr std::string_view kError = "error: ";

// The run as the store records it, and the threads per rank: what the other ranks rebuild it
// from.
nlohmann::json RunTexts(const ResolvedRun& run, int workers) {
  return {{"config", run.ConfigJson()},
          {"workers", workers},
          {"robot", run.robot().name()},
          {"model_text", run.robot().model_text()},
          {"toml_text", run.robot().toml_text()}};
}

ResolvedRun ResolveTexts(const nlohmann::json& j) {
  LearnConfig config = LearnConfig::FromJson(j.at("config"));
  config.workers = j.at("workers").get<int>();
  return Resolve(config, RobotFromTexts(j.at("robot").get<std::string>(),
                                        j.at("model_text").get<std::string>(),
                                        j.at("toml_text").get<std::string>()));
}

// A rank's answer to a run: its fingerprint, or "error: WHY". Throws std::invalid_argument
// unless it is rank 0's own; `what` names the run ("the run", "run 3").
void CheckAnswer(int rank, const std::string& answer, const std::string& mine,
                 const std::string& what) {
  if (answer.rfind(kError, 0) == 0) {
    throw std::invalid_argument(fmt::format("--mpi: rank {} could not load {}: {}", rank, what,
                                            answer.substr(kError.size())));
  }
  if (answer != mine) {
    throw std::invalid_argument(fmt::format(
        "--mpi: rank {} rebuilt a different robot or task from rank 0's files ({} against "
        "rank 0's {}): every node must run the same evogait and MuJoCo and see the same mesh "
        "files",
        rank, answer, mine));
  }
}

}  // namespace

std::string RunFingerprint(const ResolvedRun& run) {
  const mjModel* m = run.robot().model();
  std::vector<unsigned char> buffer(static_cast<size_t>(mj_sizeModel(m)));
  mj_saveModel(m, nullptr, buffer.data(), static_cast<int>(buffer.size()));
  // What inference said is rank 0's to report: the other ranks load the robot it resolved.
  nlohmann::json resolved = run.ConfigJson();
  if (resolved.contains("resolved")) resolved["resolved"].erase("inferred");
  const std::string config = resolved.dump();
  return fmt::format("model {:016x} task {:016x}", Fnv1a(buffer.data(), buffer.size()),
                     Fnv1a(config.data(), config.size()));
}

void ShareRun(mpi::World& world, const ResolvedRun& run, int workers) {
  world.Share(RunTexts(run, workers).dump());
  const std::string mine = RunFingerprint(run);
  const std::vector<std::string> all = world.Gather(mine);
  for (size_t r = 1; r < all.size(); ++r) {
    CheckAnswer(static_cast<int>(r), all[r], mine, "the run");
  }
}

int ServeRun(mpi::World& world) {
  std::string shared;
  try {
    shared = world.Share("");
  } catch (const mpi::Stopped& s) {
    return s.status();
  }
  std::unique_ptr<ResolvedRun> run;
  std::string answer;
  mpi::Settings settings;
  try {
    run = std::make_unique<ResolvedRun>(ResolveTexts(nlohmann::json::parse(shared)));
    settings.workers = run->config.workers;
    answer = RunFingerprint(*run);
  } catch (const std::exception& e) {
    answer = std::string(kError) + e.what();
    run.reset();
  }
  world.Gather(answer);
  if (!run) return world.Finish();
  return mpi::Serve(world, run->setup.task, run->setup.seed, settings);
}

}  // namespace evogait

namespace evogait {
namespace {

using Clock = std::chrono::steady_clock;

// The sweep's messages (World::kUserTag and up).
enum SweepTag : int {
  kAsk = mpi::World::kUserTag,  // rank -> 0: ready for a run
  kJob,                         // 0 -> rank: a run to learn
  kNone,                        // 0 -> rank: no run left
  kStarted,                     // rank -> 0: its fingerprint of the run (or "error: ...")
  kGeneration,                  // rank -> 0: one generation to record
  kRecorded,                    // 0 -> rank: "" recorded, or why it was not
  kDone,                        // rank -> 0: the run's summary
  kFailed,                      // rank -> 0: the run failed (why)
  kAlive,                       // rank -> 0: still learning
};

std::string Pack(const nlohmann::json& j) {
  const std::vector<uint8_t> b = nlohmann::json::to_msgpack(j);
  return std::string(b.begin(), b.end());
}
nlohmann::json Unpack(const std::string& bytes) { return nlohmann::json::from_msgpack(bytes); }

double SecondsSince(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// A generation as the store records it.
nlohmann::json GenerationJson(const GenerationRecord& g) {
  nlohmann::json individuals = nlohmann::json::array();
  for (size_t i = 0; i < g.evaluations.size(); ++i) {
    const IndividualRecord r = ToIndividualRecord(g.evaluations[i], g.genomes[i], g.normalized[i]);
    individuals.push_back({{"genome", r.genome},
                           {"normalized", r.normalized},
                           {"fitness", r.fitness},
                           {"episodes", r.episodes},
                           {"flags", r.flags},
                           {"metrics", r.metrics}});
  }
  return {{"stats", g.stats},
          {"individuals", std::move(individuals)},
          {"optimizer_state", g.optimizer_state},
          {"loop", g.loop},
          {"stop_reasons", g.stop_reasons}};
}

void RecordGenerationJson(RunStore& store, int64_t run_id, const nlohmann::json& j) {
  const auto stats = j.at("stats").get<GenerationStats>();
  std::vector<IndividualRecord> individuals;
  for (const nlohmann::json& x : j.at("individuals")) {
    IndividualRecord r;
    r.genome = x.at("genome").get<std::vector<double>>();
    r.normalized = x.at("normalized").get<std::vector<double>>();
    r.fitness = x.at("fitness").get<double>();
    r.episodes = x.at("episodes").get<int>();
    r.flags = x.at("flags");
    r.metrics = x.at("metrics");
    individuals.push_back(std::move(r));
  }
  const CheckpointRecord checkpoint{stats.generation, j.at("optimizer_state"), j.at("loop")};
  store.RecordGeneration(run_id, stats, individuals, checkpoint,
                         j.at("loop").at("episodes").get<int64_t>(),
                         j.at("stop_reasons").get<std::vector<std::string>>());
}

struct Active {
  size_t index = 0;
  int64_t run_id = 0;
  std::string fingerprint;
  Clock::time_point heard;
};

}  // namespace

SweepOutcome RunSweepMpi(mpi::World& world, RunStore& store, int64_t sweep_id,
                         const std::vector<GridPoint>& points, const std::string& name,
                         double timeout_s, const std::function<void(const std::string&)>& say) {
  if (!world.root()) throw std::invalid_argument("RunSweepMpi runs on rank 0");
  if (world.size() < 2) {
    throw std::invalid_argument(
        "--mpi: a sweep needs at least 2 ranks (rank 0 hands the runs out and records them)");
  }
  SweepOutcome out;
  out.run_ids = BegunRuns(store, sweep_id, points);
  size_t next = 0;
  int closed = 0;
  std::map<int, Active> active;
  while (closed < world.size() - 1) {
    const std::optional<mpi::World::Message> m = world.Next(-1, 0.5);
    for (const auto& [rank, a] : active) {
      if (SecondsSince(a.heard) > timeout_s) {
        world.Abort(fmt::format(
            "mpi: rank {} sent nothing for {:g} s while learning run {} (--mpi-timeout): "
            "aborting the job; evogait sweep --resume {} continues the sweep",
            rank, timeout_s, a.run_id, sweep_id));
      }
    }
    if (!m) continue;
    const int r = m->source;
    if (active.count(r)) active[r].heard = Clock::now();
    switch (m->tag) {
      case kAsk: {
        std::optional<SweepRun> job;
        while (!job && next < points.size()) {
          const size_t i = next++;
          job = PrepareSweepRun(store, sweep_id, points, i, out.run_ids[i], name, say);
        }
        if (!job) {
          world.Post(r, kNone, "");
          ++closed;
          break;
        }
        Recording& rec = job->recording;
        if (rec.run_id == 0) {
          RunRecord record = NewRunRecord(job->run, rec.name);
          record.sweep_id = rec.sweep_id;
          rec.run_id = store.BeginRun(record);
        } else {
          store.MarkResumed(rec.run_id);
        }
        out.run_ids[job->index] = rec.run_id;
        nlohmann::json checkpoint = nullptr;
        if (job->resuming && job->checkpoint.generation > 0) {
          checkpoint = {{"generation", job->checkpoint.generation},
                        {"optimizer_state", job->checkpoint.optimizer_state},
                        {"loop", job->checkpoint.loop}};
        }
        const ResolvedRun& run = job->run;
        nlohmann::json texts = RunTexts(run, run.config.workers);
        texts["checkpoint"] = std::move(checkpoint);
        world.Post(r, kJob, Pack(texts));
        active[r] = {job->index, rec.run_id, RunFingerprint(run), Clock::now()};
        say(fmt::format("sweep {}: run {} learns on rank {}", sweep_id, rec.run_id, r));
        break;
      }
      case kStarted: {
        const Active& a = active.at(r);
        CheckAnswer(r, m->bytes, a.fingerprint, fmt::format("run {}", a.run_id));
        break;
      }
      case kGeneration: {
        const Active& a = active.at(r);
        try {
          RecordGenerationJson(store, a.run_id, Unpack(m->bytes));
        } catch (const std::exception& e) {
          world.Post(r, kRecorded, e.what());
          throw;
        }
        world.Post(r, kRecorded, "");
        break;
      }
      case kDone: {
        const Active a = active.at(r);
        active.erase(r);
        nlohmann::json done = Unpack(m->bytes);
        nlohmann::json summary = done.at("summary");
        summary["run_id"] = a.run_id;
        store.FinishRun(a.run_id, summary, summary.at("stop_reason").get<std::string>());
        say(fmt::format("sweep {}: run {} best fitness {:.4f} after {} evaluations", sweep_id,
                        a.run_id, summary.at("best_fitness").get<double>(),
                        summary.at("evaluations").get<int64_t>()));
        break;
      }
      case kFailed:
        throw std::runtime_error(
            fmt::format("rank {}: run {}: {}", r, active.at(r).run_id, m->bytes));
      default:
        break;  // kAlive: heard
    }
  }
  return out;
}

int ServeSweep(mpi::World& world) {
  try {
    for (;;) {
      world.Post(0, kAsk, "");
      std::optional<mpi::World::Message> m;
      while (!m || (m->tag != kJob && m->tag != kNone)) m = world.Next(0, 3600);
      if (m->tag == kNone) return world.Finish();
      const nlohmann::json job = Unpack(m->bytes);
      std::unique_ptr<ResolvedRun> run;
      try {
        run = std::make_unique<ResolvedRun>(ResolveTexts(job));
        world.Post(0, kStarted, RunFingerprint(*run));
      } catch (const std::exception& e) {
        // Rank 0 refuses the sweep and finishes the world: Next throws Stopped.
        world.Post(0, kStarted, std::string(kError) + e.what());
        for (;;) world.Next(0, 3600);
      }
      LearnCheckpoint checkpoint;
      const nlohmann::json& cp = job.at("checkpoint");
      if (!cp.is_null()) {
        checkpoint.generation = cp.at("generation").get<int64_t>();
        checkpoint.optimizer_state = cp.at("optimizer_state");
        checkpoint.loop = cp.at("loop").get<LearnLoopState>();
      }
      // The run learns on its own thread so that this one, the only one that talks MPI, can
      // carry its generations to rank 0 and say every second that the rank is alive.
      std::mutex mutex;
      std::condition_variable cv;
      std::optional<std::string> generation, recorded;
      bool finished = false;
      std::atomic<bool> stop{false};
      std::string error;
      LearnResult result;
      std::thread learner([&] {
        LearnHooks hooks;
        hooks.resume = checkpoint.generation > 0 ? &checkpoint : nullptr;
        hooks.interrupted = [&stop] { return stop.load(); };
        hooks.record = [&](const GenerationRecord& g) {
          std::unique_lock<std::mutex> lock(mutex);
          generation = Pack(GenerationJson(g));
          cv.notify_all();
          cv.wait(lock, [&] { return recorded.has_value(); });
          const std::string why = *recorded;
          recorded.reset();
          if (!why.empty()) throw std::invalid_argument(why);
        };
        try {
          result = Learn(run->setup, hooks);
        } catch (const std::exception& e) {
          std::lock_guard<std::mutex> lock(mutex);
          error = e.what();
        }
        std::lock_guard<std::mutex> lock(mutex);
        finished = true;
        cv.notify_all();
      });
      // Whatever ends this rank's work (rank 0 stopping it included), the learner is joined.
      struct Join {
        std::thread& t;
        std::atomic<bool>& stop;
        std::mutex& mutex;
        std::condition_variable& cv;
        std::optional<std::string>& recorded;
        ~Join() {
          stop = true;
          {
            std::lock_guard<std::mutex> lock(mutex);
            if (!recorded) recorded = "stopped by rank 0";
          }
          cv.notify_all();
          t.join();
        }
      } join{learner, stop, mutex, cv, recorded};
      for (;;) {
        std::optional<std::string> out;
        {
          std::unique_lock<std::mutex> lock(mutex);
          cv.wait_for(lock, std::chrono::seconds(1), [&] { return generation || finished; });
          if (generation) {
            out = std::move(generation);
            generation.reset();
          } else if (finished) {
            break;
          }
        }
        if (!out) {
          world.Post(0, kAlive, "");
          continue;
        }
        world.Post(0, kGeneration, *out);
        std::optional<mpi::World::Message> answer;
        while (!answer || answer->tag != kRecorded) answer = world.Next(0, 3600);
        std::lock_guard<std::mutex> lock(mutex);
        recorded = answer->bytes;
        cv.notify_all();
      }
      if (!error.empty()) {
        world.Post(0, kFailed, error);
        for (;;) world.Next(0, 3600);  // rank 0 stops the world
      }
      world.Post(0, kDone, Pack({{"summary", RunSummary(*run, result)}}));
    }
  } catch (const mpi::Stopped& s) {
    return s.status();
  }
}

}  // namespace evogait
