#include "mpi_bench.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <thread>
#include <vector>

#include "evogait/core/stats.hpp"
#include "evogait/eval/evaluator.hpp"
#include "evogait/optim/registry.hpp"
#include "evogait/run/mpi_run.hpp"
#include "evogait/run/resolve.hpp"

namespace evogait::bench {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// The batch: CMA-ES's populations around the robot's start, as a run's first generations are.
std::vector<Genome> Batch(const ResolvedRun& run, int n) {
  const SearchSpace& space = run.setup.space;
  std::unique_ptr<Optimizer> cmaes =
      MakeOptimizer("cmaes", space.Normalized(), 11, {{"sigma0", 0.1}});
  std::vector<Genome> genomes;
  while (static_cast<int>(genomes.size()) < n) {
    const std::vector<Genome> asked = cmaes->Ask();
    std::vector<double> f;
    for (const Genome& g : asked) {
      if (static_cast<int>(genomes.size()) < n) genomes.push_back(space.Denormalize(g));
      f.push_back(0);
    }
    cmaes->Tell(asked, f);
  }
  return genomes;
}

LearnConfig Config(const MpiBenchOptions& o, int threads) {
  LearnConfig c;
  c.robot = o.robot;
  c.workers = threads;
  c.seed = 1;
  return c;
}

// Runs `command`, returns its standard output; throws naming it when it fails.
std::string Capture(const std::string& command) {
  std::array<char, 4096> buffer;
  std::string out;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) throw std::runtime_error(fmt::format("bench mpi: cannot run {}", command));
  size_t n;
  while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0) out.append(buffer.data(), n);
  const int status = pclose(pipe);
  if (status != 0) {
    throw std::runtime_error(fmt::format("bench mpi: {} failed (status {})", command, status));
  }
  return out;
}

std::string Program(const MpiBenchOptions& o) {
  if (!o.program.empty()) return o.program;
  std::array<char, 4096> path{};
  const ssize_t n = readlink("/proc/self/exe", path.data(), path.size() - 1);
  if (n <= 0) throw std::runtime_error("bench mpi: cannot find this program (/proc/self/exe)");
  return std::string(path.data(), static_cast<size_t>(n));
}

// mpirun as root needs its consent in the environment; more ranks than cores, --oversubscribe.
std::string Mpirun(int ranks) {
  const std::string root =
      geteuid() == 0 ? "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 " : "";
  // Unbound: mpirun binds a rank to one core by default, where its threads would queue.
  return fmt::format("{}mpirun --oversubscribe --bind-to none --quiet -np {} ", root, ranks);
}

// `core` >= 0: one process of one thread pinned to that core (taskset).
nlohmann::json Layout(const MpiBenchOptions& o, int ranks, int threads, bool mpi, bool work_on_root,
                      std::ostream* progress, int core = -1) {
  std::string command;
  if (!mpi) {
    command = fmt::format(
        "{}{} bench mpi-batch --robot {} --batch {} --repeats {} --threads {} 2>/dev/null",
        core >= 0 ? fmt::format("taskset -c {} ", core) : "", Program(o), o.robot, o.batch,
        o.repeats, threads);
  } else {
    command = fmt::format(
        "{}{} bench mpi-batch --robot {} --batch {} --repeats {} --threads {} --mpi{} 2>/dev/null",
        Mpirun(ranks), Program(o), o.robot, o.batch, o.repeats, threads,
        work_on_root ? "" : " --mpi-no-work-on-root");
  }
  nlohmann::json j = nlohmann::json::parse(Capture(command));
  j["mpi"] = mpi;
  j["work_on_root"] = work_on_root;
  if (progress) {
    *progress << fmt::format("{:>7} {} ranks x {} threads{}{}: {:7.2f} evals/s, {:6.0f} B/eval\n",
                             mpi ? "mpi" : "threads", ranks, threads,
                             work_on_root ? "" : " (rank 0 idle)",
                             core >= 0 ? fmt::format(" on core {}", core) : "",
                             j["evals_per_s"].get<double>(), j["bytes_per_eval"].get<double>());
  }
  return j;
}

double LearnWall(const MpiBenchOptions& o, std::string launch, const std::string& more,
                 int core = -1, int workers = 1) {
  if (core >= 0) launch = fmt::format("taskset -c {} {}", core, launch);
  const std::string command = fmt::format(
      "{}{} learn --robot {} --budget {} --workers {} --no-db --out /tmp/evogait-bench-mpi-{} "
      "--json{} 2>/dev/null",
      launch, Program(o), o.robot, o.learn_budget, workers, getpid(), more);
  const nlohmann::json j = nlohmann::json::parse(Capture(command));
  return j.at("wall_s").get<double>();
}

}  // namespace

void CheckOptions(const MpiBenchOptions& o) {
  if (o.batch < 1)
    throw std::invalid_argument(fmt::format("--batch must be >= 1, got {}", o.batch));
  if (o.repeats < 1) {
    throw std::invalid_argument(fmt::format("--repeats must be >= 1, got {}", o.repeats));
  }
  if (o.max_ranks < 2) {
    throw std::invalid_argument(fmt::format("--max-ranks must be >= 2, got {}", o.max_ranks));
  }
  if (o.learn_budget < 0) {
    throw std::invalid_argument(fmt::format("--learn-budget must be >= 0, got {}", o.learn_budget));
  }
}

nlohmann::json RunMpiBatch(mpi::World* world, const MpiBenchOptions& o, int threads,
                           bool work_on_root) {
  if (world && !world->root()) {
    ServeRun(*world);
    return nullptr;
  }
  const ResolvedRun run = Resolve(Config(o, threads));
  const std::vector<Genome> genomes = Batch(run, o.batch);
  std::unique_ptr<evogait::Evaluator> local;
  std::unique_ptr<mpi::Evaluator> remote;
  mpi::Settings settings;
  settings.workers = threads;
  settings.work_on_root = work_on_root;
  if (world) {
    ShareRun(*world, run, threads);
    remote = std::make_unique<mpi::Evaluator>(*world, run.setup.task, run.setup.seed, settings);
  } else {
    local = std::make_unique<evogait::Evaluator>(run.setup.task, threads, run.setup.seed);
  }
  auto evaluate = [&](int64_t generation) {
    return remote ? remote->Evaluate(genomes, generation) : local->Evaluate(genomes, generation);
  };
  evaluate(0);  // warm: every rank has its threads and its first genomes
  const double message0 = world ? world->message_s() : 0;
  const int64_t sent0 = world ? world->bytes_sent() : 0;
  const int64_t received0 = world ? world->bytes_received() : 0;
  std::vector<double> rates, per_eval;
  int64_t evaluations = 0;
  for (int k = 1; k <= o.repeats; ++k) {
    const Clock::time_point t0 = Clock::now();
    evaluations += static_cast<int64_t>(evaluate(k).size());
    const double s = Seconds(t0);
    rates.push_back(o.batch / s);
    per_eval.push_back(s / o.batch);
  }
  const double bytes =
      world ? static_cast<double>(world->bytes_sent() - sent0 + world->bytes_received() - received0)
            : 0.0;
  nlohmann::json j = {
      {"ranks", world ? world->size() : 1},
      {"threads", threads},
      {"evals_per_s", Quantile(rates, 0.5)},
      {"s_per_eval", Quantile(per_eval, 0.5)},
      {"bytes_per_eval", bytes / static_cast<double>(evaluations)},
      {"message_s_per_eval",
       world ? (world->message_s() - message0) / static_cast<double>(evaluations) : 0.0}};
  if (world) world->Finish(0);
  return j;
}

nlohmann::json RunMpiBench(const MpiBenchOptions& o, std::ostream* progress) {
  CheckOptions(o);
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (progress) {
    *progress << fmt::format(
        "bench mpi: {} genomes of {}, {} rounds of every layout (interleaved), {} cores\n", o.batch,
        o.robot, o.repeats, cores);
  }
  // The cores of a shared host need not be equally fast, so one thread is measured on each of
  // the first two cores in turn: 2 ranks or 2 threads can at best reach the sum of their rates.
  struct Shape {
    int ranks, threads;
    bool mpi, work_on_root;
    int core;
  };
  const int pinned = std::min(cores, 2);
  std::vector<Shape> shapes;
  for (int c = 0; c < pinned; ++c) shapes.push_back({1, 1, false, true, c});
  const size_t kThreads2 = shapes.size();
  shapes.push_back({1, 2, false, true, -1});
  const size_t kMpi2 = shapes.size();
  shapes.push_back({2, 1, true, true, -1});
  shapes.push_back({1, 1, true, true, -1});
  for (int r = 3; r <= o.max_ranks; ++r) shapes.push_back({r, 1, true, true, -1});
  shapes.push_back({2, 1, true, false, -1});
  shapes.push_back({2, 2, true, true, -1});
  // The machine's speed drifts: every round runs each layout once, ratios are taken within a
  // round, and the medians over the rounds are reported.
  MpiBenchOptions one = o;
  one.repeats = 1;
  std::vector<std::vector<nlohmann::json>> rounds(shapes.size());
  std::vector<double> efficiency, speedup, against_threads, overhead, single;
  for (int k = 0; k < o.repeats; ++k) {
    std::vector<nlohmann::json> round;
    for (const Shape& sh : shapes) {
      round.push_back(
          Layout(one, sh.ranks, sh.threads, sh.mpi, sh.work_on_root, progress, sh.core));
    }
    auto rate = [&](size_t i) { return round[i]["evals_per_s"].get<double>(); };
    double sum = 0;
    for (int c = 0; c < pinned; ++c) sum += rate(static_cast<size_t>(c));
    const double mean = sum / pinned;
    single.push_back(mean);
    efficiency.push_back(rate(kMpi2) / (2 * mean));
    speedup.push_back(rate(kThreads2) / mean);
    against_threads.push_back(rate(kMpi2) / rate(kThreads2));
    overhead.push_back(round[kMpi2]["message_s_per_eval"].get<double>() * mean);
    for (size_t i = 0; i < shapes.size(); ++i) rounds[i].push_back(round[i]);
  }
  nlohmann::json layouts = nlohmann::json::array();
  for (size_t i = 0; i < shapes.size(); ++i) {
    std::vector<double> rates, bytes;
    for (const nlohmann::json& l : rounds[i]) {
      rates.push_back(l["evals_per_s"].get<double>());
      bytes.push_back(l["bytes_per_eval"].get<double>());
    }
    nlohmann::json l = {{"ranks", shapes[i].ranks},
                        {"threads", shapes[i].threads},
                        {"mpi", shapes[i].mpi},
                        {"work_on_root", shapes[i].work_on_root},
                        {"evals_per_s", Quantile(rates, 0.5)},
                        {"bytes_per_eval", Quantile(bytes, 0.5)}};
    if (shapes[i].core >= 0) l["core"] = shapes[i].core;
    layouts.push_back(std::move(l));
  }
  nlohmann::json result = {{"robot", o.robot},
                           {"batch", o.batch},
                           {"rounds", o.repeats},
                           {"cores", cores},
                           {"layouts", layouts},
                           {"efficiency_2_ranks", Quantile(efficiency, 0.5)},
                           {"speedup_2_threads", Quantile(speedup, 0.5)},
                           {"mpi_against_threads", Quantile(against_threads, 0.5)},
                           {"s_per_eval_1_thread", 1 / Quantile(single, 0.5)},
                           {"message_overhead_share", Quantile(overhead, 0.5)}};
  if (o.learn_budget > 0) {
    std::vector<double> one_s, two_s, threads_s, learn_efficiency, threads_efficiency;
    for (int k = 0; k < o.repeats; ++k) {
      double rates = 0;  // the pinned cores' rates in runs per second, at best 2 ranks' rate
      for (int c = 0; c < pinned; ++c) {
        one_s.push_back(LearnWall(o, "", "", c));
        rates += 1 / one_s.back();
      }
      rates *= 2.0 / pinned;
      two_s.push_back(LearnWall(o, Mpirun(2), " --mpi"));
      learn_efficiency.push_back(1 / (two_s.back() * rates));
      threads_s.push_back(LearnWall(o, "", "", -1, 2));
      threads_efficiency.push_back(1 / (threads_s.back() * rates));
      if (progress) {
        *progress << fmt::format(
            "learn, {} evaluations: {:.1f} s on 1 thread (median over the cores so far), "
            "{:.1f} s on 2 ranks, {:.1f} s on 2 threads: efficiency {:.3f} and {:.3f}\n",
            o.learn_budget, Quantile(one_s, 0.5), two_s.back(), threads_s.back(),
            learn_efficiency.back(), threads_efficiency.back());
      }
    }
    result["learn"] = {{"budget", o.learn_budget},
                       {"wall_s_1_thread", Quantile(one_s, 0.5)},
                       {"wall_s_2_ranks", Quantile(two_s, 0.5)},
                       {"wall_s_2_threads", Quantile(threads_s, 0.5)},
                       {"efficiency_2_ranks", Quantile(learn_efficiency, 0.5)},
                       {"efficiency_2_threads", Quantile(threads_efficiency, 0.5)}};
  }
  return result;
}

void PrintMpiBench(const nlohmann::json& r, std::ostream& out) {
  out << fmt::format("{}: {} genomes a batch, {} rounds, {} cores\n", r["robot"].get<std::string>(),
                     r["batch"].get<int>(), r["rounds"].get<int>(), r["cores"].get<int>());
  out << "| layout | ranks | threads | evals/s | bytes/eval |\n|---|---|---|---|---|\n";
  for (const nlohmann::json& l : r["layouts"]) {
    out << fmt::format("| {}{}{} | {} | {} | {:.2f} | {:.0f} |\n",
                       l["mpi"].get<bool>() ? "mpi" : "threads",
                       l["work_on_root"].get<bool>() ? "" : " (rank 0 idle)",
                       l.contains("core") ? fmt::format(" on core {}", l["core"].get<int>()) : "",
                       l["ranks"].get<int>(), l["threads"].get<int>(),
                       l["evals_per_s"].get<double>(), l["bytes_per_eval"].get<double>());
  }
  out << fmt::format(
      "parallel efficiency, 2 ranks x 1 thread: {:.3f} (against 2 threads: {:.3f})\n"
      "speed-up, 2 threads: {:.3f}\nmessages per evaluation: {:.3f} % of its {:.1f} ms\n",
      r["efficiency_2_ranks"].get<double>(), r["mpi_against_threads"].get<double>(),
      r["speedup_2_threads"].get<double>(), 100 * r["message_overhead_share"].get<double>(),
      1000 * r["s_per_eval_1_thread"].get<double>());
  if (r.contains("learn")) {
    const nlohmann::json& l = r["learn"];
    out << fmt::format(
        "learn ({} evaluations): {:.1f} s on 1 thread, {:.1f} s on 2 ranks (efficiency {:.3f}), "
        "{:.1f} s on 2 threads ({:.3f})\n",
        l["budget"].get<int>(), l["wall_s_1_thread"].get<double>(),
        l["wall_s_2_ranks"].get<double>(), l["efficiency_2_ranks"].get<double>(),
        l["wall_s_2_threads"].get<double>(), l["efficiency_2_threads"].get<double>());
  }
}

}  // namespace evogait::bench
