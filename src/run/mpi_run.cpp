#include "evogait/run/mpi_run.hpp"

#include <fmt/format.h>
#include <mujoco/mujoco.h>

#include <cstdint>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <vector>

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

constexpr char kError[] = "error: ";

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
  const nlohmann::json shared = {{"config", run.ConfigJson()},
                                 {"workers", workers},
                                 {"robot", run.robot().name()},
                                 {"model_text", run.robot().model_text()},
                                 {"toml_text", run.robot().toml_text()}};
  world.Share(shared.dump());
  const std::string mine = RunFingerprint(run);
  const std::vector<std::string> all = world.Gather(mine);
  for (size_t r = 1; r < all.size(); ++r) {
    if (all[r].rfind(kError, 0) == 0) {
      throw std::invalid_argument(
          fmt::format("--mpi: rank {} could not load the run: {}", r, all[r].substr(7)));
    }
    if (all[r] != mine) {
      throw std::invalid_argument(fmt::format(
          "--mpi: rank {} rebuilt a different robot or task from rank 0's files ({} against "
          "rank 0's {}): every node must run the same evogait and MuJoCo and see the same mesh "
          "files",
          r, all[r], mine));
    }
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
    const nlohmann::json j = nlohmann::json::parse(shared);
    settings.workers = j.at("workers").get<int>();
    const LearnConfig config = LearnConfig::FromJson(j.at("config"));
    run = std::make_unique<ResolvedRun>(Resolve(
        config,
        RobotFromTexts(j.at("robot").get<std::string>(), j.at("model_text").get<std::string>(),
                       j.at("toml_text").get<std::string>())));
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
