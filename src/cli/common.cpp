#include "common.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <charconv>
#include <csignal>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>
#include <stdexcept>

#include "evogait/core/files.hpp"
#include "evogait/core/json.hpp"
#include "evogait/core/suggest.hpp"
#include "evogait/eval/live.hpp"
#include "evogait/fitness/fitness.hpp"
#include "evogait/gait/gait.hpp"
#include "evogait/optim/registry.hpp"
#include "evogait/report/report.hpp"
#include "evogait/report/video.hpp"
#include "evogait/run/from_run.hpp"
#include "evogait/run/mpi_run.hpp"
#include "evogait/run/outputs.hpp"
#include "evogait/run/task.hpp"

namespace evogait::cli {
namespace {

std::atomic<bool> g_interrupted{false};

extern "C" void OnSignal(int) { g_interrupted = true; }

std::string Names(const std::vector<std::string>& names) {
  return fmt::format("{}", fmt::join(names, ", "));
}

}  // namespace

SignalGuard::SignalGuard() {
  g_interrupted = false;
  old_int_ = std::signal(SIGINT, OnSignal);
  old_term_ = std::signal(SIGTERM, OnSignal);
}

SignalGuard::~SignalGuard() {
  std::signal(SIGINT, old_int_);
  std::signal(SIGTERM, old_term_);
}

bool SignalGuard::requested() { return g_interrupted.load(); }

std::string StatusText(const RunRecord& r) {
  return r.status == "running" ? "running or killed" : r.status;
}

CLI::Option* AddDbOption(CLI::App& cmd, std::string& db) {
  return cmd.add_option("--db", db, "The run database (SQLite)")
      ->capture_default_str()
      ->check(CLI::Validator(
          [](std::string& v) { return v.empty() ? std::string("must name a file, got ''") : ""; },
          "FILE"));
}

void AddConfigOptions(CLI::App& cmd, ConfigOptions& o, const std::string& budget_help) {
  o.cmd = &cmd;
  LearnConfig& c = o.given;
  CLI::Option* robot =
      cmd.add_option("--robot", c.robot,
                     "Built-in robot (" + Names(Robot::BuiltIn()) + ") or a path to a robot.toml")
          ->capture_default_str();
  cmd.add_option("--task", c.task,
                 "What to learn: walk (a gait), getup-front, getup-back or getup-side (the "
                 "robot's get-up motion from lying that way, gait keyframes, fitness getup)")
      ->capture_default_str();
  cmd.add_option("--model", c.model,
                 "An MJCF or URDF file with no robot.toml: torso, joints and feet are inferred")
      ->excludes(robot);
  cmd.add_option("--mesh-path", c.mesh_paths,
                 "With a --model URDF: a folder to look for its meshes in (a ROS package, or a "
                 "folder of packages, as ROS_PACKAGE_PATH); repeatable");
  cmd.add_flag("--no-stand", o.no_stand,
               "With --model: stand the robot in qpos0 when the model has no keyframe, instead "
               "of searching for a standing pose first (`evogait stand`)");
  cmd.add_option("--gait", c.gait, "Gait (" + Names(GaitNames()) + "; default: the robot's)");
  cmd.add_option("--optimizer", c.optimizer,
                 "Optimizer (" + Names(OptimizerNames()) + "; default: the robot's)");
  cmd.add_option("--fitness", c.fitness,
                 "Fitness (" + Names(FitnessNames()) + "; default: the robot's)");
  cmd.add_option("--budget", c.budget,
                 fmt::format("{} (default {}); a run stops at the first generation boundary at "
                             "or past it",
                             budget_help, LearnConfig::kDefaultBudget));
  cmd.add_option("--time-limit", c.time_limit, "Extra stop after this many seconds");
  cmd.add_option("--workers", c.workers, "Worker threads (default: one per core)");
  cmd.add_option("--seed", c.seed, "Seed")->capture_default_str();
  cmd.add_option("--set", o.sets,
                 "key=value settings: optimizer.KEY, gait.KEY, fitness.KEY, episode.KEY (see "
                 "docs/settings.md)");
  cmd.add_option("--config", o.config_file,
                 "A TOML file of settings ([learn], [optimizer], [gait], [fitness], [episode])");
}

void AddRobotChoice(CLI::App& cmd, RobotChoice& choice, const std::string& robot_option) {
  CLI::Option* robot =
      cmd.add_option(robot_option, choice.robot, "Built-in robot, robot folder or robot.toml");
  CLI::Option* model =
      cmd.add_option("--model", choice.model, "An MJCF or URDF file with no robot.toml");
  robot->excludes(model);
  cmd.add_option("--mesh-path", choice.mesh_paths,
                 "With a --model URDF: a folder to look for its meshes in (a ROS package, or a "
                 "folder of packages, as ROS_PACKAGE_PATH); repeatable");
}

std::shared_ptr<const Robot> LoadChosenRobot(const RobotChoice& choice, const std::string& command,
                                             const std::string& robot_option) {
  if (choice.robot.empty() && choice.model.empty()) {
    throw std::invalid_argument(command + ": give " + robot_option + " or --model");
  }
  return choice.model.empty()
             ? Robot::Load(choice.robot)
             : Robot::FromModel(choice.model, nullptr,
                                {choice.mesh_paths.begin(), choice.mesh_paths.end()});
}

LearnConfig ConfigOptions::Build() const {
  LearnConfig config;
  if (cmd->count("--config") > 0 && !std::filesystem::is_regular_file(config_file)) {
    throw std::invalid_argument(
        std::filesystem::exists(config_file)
            ? fmt::format("--config: '{}' is not a settings file (a TOML file)", config_file)
            : fmt::format("--config: no such file '{}'", config_file));
  }
  if (!config_file.empty()) config.LoadToml(config_file);
  if (Given("--robot")) config.robot = given.robot;
  if (Given("--model")) config.model = given.model;
  if (Given("--mesh-path")) config.mesh_paths = given.mesh_paths;
  if (no_stand) config.stand = false;
  if (Given("--task")) config.task = given.task;
  if (Given("--gait")) config.gait = given.gait;
  if (Given("--optimizer")) config.optimizer = given.optimizer;
  if (Given("--fitness")) config.fitness = given.fitness;
  if (Given("--budget")) {
    CheckBudget(given.budget, "--budget");
    config.budget = given.budget;
  }
  if (Given("--time-limit")) {
    CheckTimeLimit(given.time_limit, "--time-limit");
    config.time_limit = given.time_limit;
  }
  if (Given("--workers")) config.workers = given.workers;
  if (Given("--seed")) config.seed = given.seed;
  for (const std::string& s : sets) config.Set(s);
  CheckWorkers(config.workers, "--workers");
  return config;
}

void AddRecordingOptions(CLI::App& cmd, RecordingOptions& o) {
  cmd.add_option("-o,--out", o.out, "Output folder")->capture_default_str();
  CLI::Option* db = AddDbOption(cmd, o.db);
  cmd.add_flag("--no-db", o.no_db, "Do not record the run")->excludes(db);
  cmd.add_option("--name", o.name, "The run's name in the database (default robot-gait-optimizer)");
  cmd.add_option("--reference-from", o.reference_from,
                 "A recorded run (in --db) whose best optimizer.history (default 7) distinct "
                 "individuals become directed-ga's fixed reference population (seed 003 3.1: "
                 "the seven best of an earlier GA run); directed-ga only, needs the database");
}

void ApplyReferenceFrom(LearnConfig& config, const RecordingOptions& o) {
  if (o.no_db) {
    throw std::invalid_argument(
        "--reference-from reads the run from the run database (--db); it cannot be used with "
        "--no-db");
  }
  const int64_t id = RunStore::ParseRunId(o.reference_from);
  const RunStore source(o.db, RunStore::Mode::kExisting);
  const std::vector<IndividualRecord> taken = ReferenceFromRun(config, source, id);
  std::vector<int64_t> ids;
  for (const IndividualRecord& i : taken) ids.push_back(i.id);
  std::cerr << fmt::format(
      "reference: run {}'s best {} distinct individuals (ids {}; fitness {:.4f} to {:.4f})\n", id,
      taken.size(), fmt::join(ids, ", "), taken.front().fitness, taken.back().fitness);
}

std::unique_ptr<RunStore> OpenExistingStore(const RecordingOptions& o) {
  if (o.no_db || !std::filesystem::exists(o.db)) return nullptr;
  return std::make_unique<RunStore>(o.db, RunStore::Mode::kCreate);
}

void CheckOutFolder(const std::string& dir) {
  namespace fs = std::filesystem;
  const fs::path out(dir);
  if (dir.empty()) throw std::invalid_argument("--out: must name a folder, got ''");
  std::error_code ec;
  if (fs::exists(out, ec) && !fs::is_directory(out, ec)) {
    throw std::invalid_argument(fmt::format("--out: '{}' exists and is not a folder", dir));
  }
  // The folders that do not exist yet, outermost last: made for the probe, removed after it, so
  // that a run refused later leaves nothing behind.
  std::vector<fs::path> made;
  for (fs::path p = out; !p.empty() && !fs::exists(p, ec); p = p.parent_path()) {
    made.push_back(p);
    if (!p.has_parent_path() || p.parent_path() == p) break;
  }
  auto undo = [&] {
    std::error_code ignored;
    for (const fs::path& p : made) fs::remove(p, ignored);
  };
  fs::create_directories(out, ec);
  if (ec) {
    undo();
    throw std::invalid_argument(
        fmt::format("--out: cannot create the folder '{}': {}", dir, ec.message()));
  }
  const int err = ProbeWrite(out);
  undo();
  if (err != 0) {
    throw std::invalid_argument(
        fmt::format("--out: cannot write into '{}': {}", dir, std::strerror(err)));
  }
}

mpi::Settings MpiOptions::Settings(int workers) const {
  mpi::Settings s;
  s.workers = workers;
  s.work_on_root = !no_work_on_root;
  s.timeout_s = timeout_s;
  return s;
}

void AddMpiOptions(CLI::App& cmd, MpiOptions& o) {
  cmd.add_flag("--mpi", o.enabled,
               "Spread the evaluations over MPI ranks (mpirun -np N evogait ... --mpi, or srun): "
               "rank 0 runs the optimizer and writes the database and outputs, every rank "
               "evaluates on --workers threads; the same results as threads, bit for bit");
  cmd.add_flag("--mpi-no-work-on-root", o.no_work_on_root,
               "With --mpi: rank 0 only hands out work and records (its core stays free)");
  cmd.add_option("--mpi-timeout", o.timeout_s,
                 "With --mpi: seconds a rank holding work may stay silent before rank 0 takes it "
                 "as hung and aborts the job (live ranks report every second)")
      ->capture_default_str();
}

std::unique_ptr<mpi::World> StartMpi(const MpiOptions& o) {
  if (!o.enabled) {
    if (o.no_work_on_root) throw std::invalid_argument("--mpi-no-work-on-root needs --mpi");
    return nullptr;
  }
  mpi::CheckSettings(o.Settings(0));  // before MPI starts: every rank refuses alike
  return std::make_unique<mpi::World>("--mpi");
}

bool QuietRank(int argc, char** argv) {
  bool with_mpi = false;
  for (int i = 1; i < argc; ++i) with_mpi = with_mpi || std::string_view(argv[i]) == "--mpi";
  if (!with_mpi) return false;
  for (const char* v : {"OMPI_COMM_WORLD_RANK", "PMIX_RANK", "PMI_RANK"}) {
    if (const char* r = std::getenv(v)) return std::string_view(r) != "0";
  }
  return false;
}

RunRecord LearnWithProgress(const ResolvedRun& run, Recording& recording,
                            const LearnCheckpoint* resume, mpi::World* world,
                            const mpi::Settings* mpi_settings) {
  const bool tty = isatty(fileno(stderr));
  LearnHooks hooks;
  hooks.resume = resume;
  std::unique_ptr<mpi::Evaluator> mpi_evaluator;
  if (world) {
    if (run.setup.live.enabled) {
      throw std::invalid_argument("--mpi: a live run has one robot; it runs without MPI");
    }
    if (run.setup.task.fitness->race().episodes > 0) {
      throw std::invalid_argument(
          "--mpi: fitness.race races a generation's episodes in one process; it runs without "
          "MPI (sweep --mpi races inside each rank's runs)");
    }
    if (run.setup.task.fitness->curriculum().full_at > 0) {
      throw std::invalid_argument(
          "--mpi: fitness.curriculum widens the ranges in one process; it runs without MPI "
          "(sweep --mpi runs it inside each rank's runs)");
    }
    ShareRun(*world, run, mpi_settings->workers);
    mpi_evaluator =
        std::make_unique<mpi::Evaluator>(*world, run.setup.task, run.setup.seed, *mpi_settings);
    mpi_evaluator->set_interrupt([] { return SignalGuard::requested(); });
    hooks.evaluate = [&](const std::vector<Genome>& genomes, int64_t generation) {
      return mpi_evaluator->Evaluate(genomes, generation);
    };
    std::cerr << fmt::format(
        "mpi: {} ranks x {}{}\n", world->size(),
        mpi_settings->workers == 0 ? std::string("one thread per core")
                                   : fmt::format("{} threads", mpi_settings->workers),
        mpi_settings->work_on_root ? "" : "; rank 0 hands out and records only");
  }
  hooks.progress = [&](const GenerationStats& g) {
    const double eta = EstimatedSecondsLeft(g, run.setup);
    const std::string line = fmt::format(
        "gen {:4d}  evals {:6d}  best {:8.4f}  speed {:6.3f} m/s  {:6.1f} evals/s  eta {:5.0f} s",
        g.generation, g.evaluations, g.best_fitness, g.best_speed_mps, g.evaluations_per_s, eta);
    if (tty) {
      std::cerr << "\r" << line << std::flush;
    } else {
      std::cerr << line << "\n";
    }
  };
  if (!recording.begun) {
    recording.begun = [](int64_t id, const std::string& db) {
      std::cerr << fmt::format("run {} in {}\n", id, db);
    };
  }
  SignalGuard guard;
  hooks.interrupted = [] { return SignalGuard::requested(); };
  RunRecord record = LearnRecorded(run, recording, hooks);
  if (tty) std::cerr << "\n";
  return record;
}

int FinishLearning(const RunRecord& record, const ResolvedRun& run, const Recording& recording,
                   const std::string& out, bool json, bool video) {
  const nlohmann::json& s = record.summary;
  const bool interrupted = record.stop_reason == "Interrupted";
  const std::string resume_hint =
      record.id != 0 ? fmt::format("; continue with evogait resume {}", record.id) : "";
  if (record.generations == 0) {
    // Stopped inside its first generation: no individual was complete, nothing to write.
    std::cerr << fmt::format(
        "interrupted before its first generation was complete: nothing "
        "learned, nothing written to {}{}\n",
        out, resume_hint);
    if (json) std::cout << s.dump(2) << "\n";
    return interrupted ? 130 : 1;
  }
  // Where the result is when the output folder fails it at the end after all (a full disk, a
  // folder removed meanwhile): never lost.
  auto kept_at = [&] {
    return record.id != 0 ? fmt::format(
                                "the run is recorded as run {} in {} (evogait export {}, "
                                "evogait report {})",
                                record.id, recording.store_path, record.id, record.id)
                          : std::string(
                                "the run was not recorded (--no-db): its best individual "
                                "is on standard output");
  };
  try {
    WriteOutputs(record, run, out);
  } catch (const std::exception& e) {
    std::cerr << fmt::format("{}; {}\n", e.what(), kept_at());
    if (record.id == 0) {
      std::cout << BestJson(record).dump(2) << "\n";
    } else if (json) {
      std::cout << s.dump(2) << "\n";
    }
    return 1;
  }
  std::cerr << fmt::format(
      "best fitness {:.4f}, {:.3f} m/s, fell: {}, non-foot contact {:.1f} %; {} evaluations in "
      "{:.1f} s ({}); wrote {}/best.json, gait_cycle.csv, generations.csv, run.json\n",
      s["best_fitness"].get<double>(), s["best_speed_mps"].get<double>(),
      s["fell"].get<bool>() ? "yes" : "no", 100 * s["non_foot_contact"].get<double>(),
      s["evaluations"].get<int64_t>(), s["wall_s"].get<double>(),
      s["stop_reason"].get<std::string>(), out);
  if (run.config.task != "walk") {
    std::cerr << fmt::format("{}: {}\n", run.config.task,
                             s["stood_up"].get<bool>()
                                 ? fmt::format("stood up {:.2f} s after the motion began",
                                               s["time_to_stand_s"].get<double>())
                                 : std::string("did not stand up"));
  }
  if (s.contains("live")) {
    for (const std::string& line : LiveReportLines(s["live"])) std::cerr << line << "\n";
  }
  if (record.id != 0) {
    const double wall = s["wall_s"].get<double>();
    std::cerr << fmt::format(
        "recorded as run {} ({:.3f} s of writing, {:.2f} % of the wall time)\n", record.id,
        recording.record_s, wall > 0 ? 100 * recording.record_s / wall : 0.0);
  }
  int status = interrupted ? 130 : 0;
  // The report (and the video) from the finished run: the files above stay when they fail.
  try {
    const std::filesystem::path dir(out);
    const RecordedRun finished{dir.lexically_normal().filename().string(), record, run};
    const std::string report = (dir / "report.html").string();
    WriteReport({finished}, report);
    std::cerr << "report: " << report << "\n";
    if (video) {
      const std::string path = (dir / "best.mp4").string();
      const VideoStats v = RenderVideo(finished, {}, path);
      std::cerr << fmt::format("video: {} ({} frames, {:.1f} rendered frames/s)\n", path, v.frames,
                               v.render_fps());
    }
  } catch (const std::exception& e) {
    std::cerr << fmt::format("{}; best.json and the other files are in {}\n", e.what(), out);
    status = 1;
  }
  if (interrupted) std::cerr << "interrupted" << resume_hint << "\n";
  if (json) std::cout << s.dump(2) << "\n";
  return status;
}

void CheckWords(CLI::App& app, int argc, const char* const* argv) {
  // Every argument becomes JSON (the recorded configuration, --json): UTF-8 text only.
  for (int a = 1; a < argc; ++a) {
    const std::string_view arg = argv[a];
    if (const size_t bad = FirstNonUtf8(arg); bad != std::string_view::npos) {
      throw std::invalid_argument(fmt::format(
          "argument {} ('{}') is not UTF-8 text (byte 0x{:02x} at position {})", a,
          Printable(arg.substr(0, bad)) + "...", static_cast<unsigned char>(arg[bad]), bad + 1));
    }
  }
  CLI::App* at = &app;
  std::string path;  // the commands so far, "bench throughput"
  int i = 1;
  // The commands: words until the first option.
  for (; i < argc && argv[i][0] != '-'; ++i) {
    const std::vector<CLI::App*> subs = at->get_subcommands({});
    if (subs.empty()) break;  // a positional argument of the command
    CLI::App* next = nullptr;
    std::vector<std::string> names;
    for (CLI::App* s : subs) {
      names.push_back(s->get_name());
      if (s->get_name() == argv[i]) next = s;
    }
    if (!next) {
      const std::string word = path.empty() ? argv[i] : path + " " + argv[i];
      const std::string meant = Nearest(argv[i], names);
      throw std::invalid_argument(
          meant.empty() ? fmt::format("unknown command '{}'; the commands: {} (evogait {}--help)",
                                      word, fmt::join(names, ", "), path.empty() ? "" : path + " ")
                        : fmt::format("unknown command '{}'; did you mean '{}'?", word,
                                      path.empty() ? meant : path + " " + meant));
    }
    at = next;
    path += (path.empty() ? "" : " ") + std::string(argv[i]);
  }
  // Its options: every --name (before an '=') must be one of them.
  std::vector<std::string> options;
  for (const CLI::Option* o : at->get_options()) {
    for (const std::string& n : o->get_lnames()) options.push_back("--" + n);
  }
  if (at == &app) options.push_back("--version");
  for (; i < argc; ++i) {
    const std::string word = argv[i];
    if (word == "--") break;
    if (word.rfind("--", 0) != 0 || word.size() == 2) continue;
    const std::string name = word.substr(0, word.find('='));
    if (std::find(options.begin(), options.end(), name) != options.end()) continue;
    throw std::invalid_argument(fmt::format("{}unknown option '{}'{}",
                                            path.empty() ? "" : path + ": ", name,
                                            DidYouMean(name, options)));
  }
}

std::string Printable(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '\\') {
      out += "\\\\";
    } else if (c == '\n') {
      out += "\\n";
    } else if (c == '\t') {
      out += "\\t";
    } else if (c == '\r') {
      out += "\\r";
    } else if (u < 0x20 || u == 0x7f) {
      out += fmt::format("\\x{:02x}", u);
    } else {
      out += c;  // UTF-8 bytes pass as they are
    }
  }
  return out;
}

bool IsRunFolder(const std::string& arg) {
  if (std::filesystem::is_directory(arg)) return true;
  const bool id_like = !arg.empty() && std::all_of(arg.begin(), arg.end(), [](char c) {
    return (c >= '0' && c <= '9') || c == '-';
  });
  if (!id_like) {
    throw std::invalid_argument(fmt::format(
        "'{}' is neither a run id (7, 3-8) nor an output folder of evogait learn", arg));
  }
  return false;
}

RecordedRun LoadRunWithBest(const std::string& arg, const std::string& db, int64_t rank) {
  if (rank < 1) throw std::invalid_argument(fmt::format("--rank must be >= 1, got {}", rank));
  RecordedRun run;
  if (IsRunFolder(arg)) {
    if (rank != 1) {
      throw std::invalid_argument(fmt::format(
          "--rank {}: '{}' is an output folder, which keeps only the best individual (give a "
          "run id)",
          rank, arg));
    }
    run = LoadRecordedRun(arg);
  } else {
    const RunStore store(db, RunStore::Mode::kExisting);
    run = LoadRecordedRun(store, RunStore::ParseRunId(arg), rank);
  }
  if (!run.record.best) {
    throw std::invalid_argument(fmt::format(
        "run {} has no individuals yet (it stopped before its first generation was complete)",
        run.record.id));
  }
  return run;
}

void CheckIntegerOptions(CLI::App& app) {
  // Options that hold integers: their text must be one, in the range of what holds it; CLI11
  // alone wraps "-1" into 2^64 - 1 and saturates what overflows.
  static const char* const kSigned[] = {
      "--budget", "--workers",         "--repeats", "--runs", "--rank",   "--dim", "--individual",
      "--trials", "--max-generations", "--threads", "--fps",  "--cycles", "--baud"};
  static const char* const kUnsigned[] = {"--seed", "--seeds"};
  auto integer = [](bool is_unsigned) {
    return CLI::Validator(
        [is_unsigned](std::string& text) -> std::string {
          const char* begin = text.data();
          const char* end = text.data() + text.size();
          std::from_chars_result r{};
          if (is_unsigned) {
            uint64_t v = 0;
            r = text.empty() || text[0] == '-'
                    ? std::from_chars_result{begin, std::errc::invalid_argument}
                    : std::from_chars(begin, end, v);
          } else {
            int64_t v = 0;
            r = std::from_chars(begin, end, v);
          }
          if (r.ec == std::errc::result_out_of_range) {
            return fmt::format("must be an integer from {} to {}, got '{}'",
                               is_unsigned ? std::string("0")
                                           : std::to_string(std::numeric_limits<int64_t>::min()),
                               is_unsigned ? std::to_string(std::numeric_limits<uint64_t>::max())
                                           : std::to_string(std::numeric_limits<int64_t>::max()),
                               text);
          }
          if (r.ec != std::errc() || r.ptr != end) {
            return fmt::format("must be {}integer, got '{}'",
                               is_unsigned ? "a non-negative " : "an ", text);
          }
          return "";
        },
        is_unsigned ? "UINT" : "INT");
  };
  std::vector<CLI::App*> todo = {&app};
  while (!todo.empty()) {
    CLI::App* cmd = todo.back();
    todo.pop_back();
    for (CLI::App* sub : cmd->get_subcommands({})) todo.push_back(sub);
    for (CLI::Option* opt : cmd->get_options()) {
      for (const char* name : kSigned) {
        if (opt->check_name(name)) opt->check(integer(false));
      }
      for (const char* name : kUnsigned) {
        if (opt->check_name(name)) opt->check(integer(true));
      }
    }
  }
}

}  // namespace evogait::cli
