// The Python module `evogait` (pybind11): evogait's evaluator for optimizers written in Python
// (DEAP, Optuna, Nevergrad, ...). The numbers are the command line's: a configuration resolves
// as `evogait learn` resolves it, and genome k of (generation g, first_index i) scores what a
// learn run with the same settings and seed recorded for individual i + k of generation g.
// Evaluations run on the evaluator's threads with the GIL released.
#include <fmt/format.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "evogait/core/version.hpp"
#include "evogait/eval/evaluator.hpp"
#include "evogait/eval/learn.hpp"
#include "evogait/run/config.hpp"
#include "evogait/run/evaluate_server.hpp"
#include "evogait/run/recording.hpp"
#include "evogait/run/resolve.hpp"
#include "evogait/store/store.hpp"

namespace py = pybind11;

namespace evogait::python {
namespace {

// A text argument that may be None (the default: the robot's, the run's).
using Text = std::optional<std::string>;

// JSON as Python objects: dicts, lists, floats, ints, bools, None.
py::object ToPython(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::object: {
      py::dict d;
      for (const auto& item : j.items()) d[py::str(item.key())] = ToPython(item.value());
      return d;
    }
    case nlohmann::json::value_t::array: {
      py::list l;
      for (const nlohmann::json& v : j) l.append(ToPython(v));
      return l;
    }
    case nlohmann::json::value_t::string:
      return py::str(j.get<std::string>());
    case nlohmann::json::value_t::boolean:
      return py::bool_(j.get<bool>());
    case nlohmann::json::value_t::number_integer:
      return py::int_(j.get<int64_t>());
    case nlohmann::json::value_t::number_unsigned:
      return py::int_(j.get<uint64_t>());
    case nlohmann::json::value_t::number_float:
      return py::float_(j.get<double>());
    default:
      return py::none();
  }
}

struct Space {
  std::vector<std::string> names;
  std::vector<double> lower, upper, initial, safe_lower, safe_upper;
  size_t dim() const { return names.size(); }
};

struct PyEvaluation {
  double fitness = 0;
  int episodes = 0;
  py::dict metrics, flags;
};

// A configuration as `evogait learn` takes it, `settings` as its --set.
LearnConfig ConfigOf(const Text& robot, const Text& model, const Text& gait, const Text& fitness,
                     const py::object& settings, int workers, uint64_t seed) {
  LearnConfig c;
  c.model = model.value_or("");
  c.robot = c.model.empty() && robot.value_or("").empty() ? "quadruped" : robot.value_or("");
  c.gait = gait.value_or("");
  c.fitness = fitness.value_or("");
  c.seed = seed;
  CheckWorkers(workers, "workers");
  c.workers = workers;
  // Each setting as --set takes it: the value as JSON text.
  const py::object dumps = py::module_::import("json").attr("dumps");
  if (settings.is_none()) return c;
  for (const auto& item : settings.cast<py::dict>()) {
    c.Set(py::str(item.first).cast<std::string>() + "=" + dumps(item.second).cast<std::string>());
  }
  return c;
}

py::dict GenomeDict(const std::vector<std::string>& names, const std::vector<double>& genome) {
  py::dict d;
  for (size_t i = 0; i < genome.size() && i < names.size(); ++i) d[py::str(names[i])] = genome[i];
  return d;
}

// A recorded learn run, as `evogait learn --json` reports it, with its id and database.
py::dict Learn(const Text& robot, const Text& model, const Text& gait, const Text& optimizer,
               const Text& fitness, int64_t budget, const py::object& settings, int workers,
               uint64_t seed, const py::object& db, const Text& name) {
  LearnConfig c = ConfigOf(robot, model, gait, fitness, settings, workers, seed);
  c.optimizer = optimizer.value_or("");
  CheckBudget(budget, "budget");
  c.budget = budget;
  const ResolvedRun run = Resolve(c);
  Recording rec;
  rec.create_db = db.is_none() ? "" : db.cast<std::string>();
  rec.name = name.value_or("");
  std::unique_ptr<RunStore> store;
  if (!rec.create_db.empty() && std::filesystem::exists(rec.create_db)) {
    store = std::make_unique<RunStore>(rec.create_db, RunStore::Mode::kExisting);
    rec.store = store.get();
  }
  // Ctrl-C: Python sees the signal at each generation's end; the run stops there, recorded to
  // its last complete generation, and KeyboardInterrupt is raised.
  std::atomic<bool> stop{false};
  LearnHooks hooks;
  hooks.interrupted = [&stop] { return stop.load(); };
  hooks.progress = [&stop](const GenerationStats&) {
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) stop = true;
  };
  RunRecord record;
  {
    py::gil_scoped_release release;
    record = LearnRecorded(run, rec, hooks);
  }
  if (stop) throw py::error_already_set();
  py::dict out = ToPython(record.summary.is_null() ? nlohmann::json::object() : record.summary);
  out["run_id"] = record.id != 0 ? py::object(py::int_(record.id)) : py::object(py::none());
  out["db"] = rec.store_path.empty() ? py::object(py::none()) : py::object(py::str(rec.store_path));
  if (record.best) {
    out["best_fitness"] = record.best->fitness;
    out["best_genome"] = GenomeDict(run.ParameterNames(), record.best->genome);
  }
  return out;
}

// The run database, read-only, as Python lists and dicts (pandas.DataFrame takes them).
class PyStore {
 public:
  explicit PyStore(const std::string& path) : store_(path, RunStore::Mode::kExisting) {}
  py::list Runs() const {
    py::list out;
    for (const RunRecord& r : store_.Runs()) {
      py::dict d;
      d["id"] = r.id;
      d["name"] = r.name;
      d["status"] = r.status;
      d["stop_reason"] = r.stop_reason;
      d["created"] = r.created;
      d["robot"] = r.robot;
      d["gait"] = r.gait;
      d["optimizer"] = r.optimizer;
      d["fitness"] = r.fitness;
      d["seed"] = r.seed;
      d["generations"] = r.generations;
      d["evaluations"] = r.evaluations;
      d["best_fitness"] = r.best_fitness;
      d["best_speed_mps"] = r.best_speed_mps;
      d["wall_s"] = r.wall_s;
      out.append(std::move(d));
    }
    return out;
  }
  py::list Generations(int64_t run_id) const {
    py::list out;
    for (const GenerationStats& g : store_.Generations(run_id)) out.append(ToPython(g));
    return out;
  }
  py::list Individuals(int64_t run_id) const {
    const RunRecord run = store_.Load(run_id);
    py::list out;
    for (const IndividualRecord& i : store_.Individuals(run_id)) {
      py::dict d;
      d["id"] = i.id;
      d["generation"] = i.generation;
      d["index"] = i.index;
      d["fitness"] = i.fitness;
      d["episodes"] = i.episodes;
      d["genome"] = GenomeDict(run.parameter_names, i.genome);
      d["flags"] = ToPython(i.flags);
      d["metrics"] = ToPython(i.metrics);
      out.append(std::move(d));
    }
    return out;
  }

 private:
  RunStore store_;
};

class PyEvaluator {
 public:
  PyEvaluator(const Text& robot, const Text& model, const Text& gait, const Text& fitness,
              const py::object& settings, int workers, uint64_t seed,
              const std::vector<std::string>& mesh_paths) {
    LearnConfig c = ConfigOf(robot, model, gait, fitness, settings, workers, seed);
    c.mesh_paths = mesh_paths;
    run_ = std::make_unique<ResolvedRun>(Resolve(c));
    evaluator_ =
        std::make_unique<Evaluator>(run_->setup.task, run_->setup.workers, run_->setup.seed);
    const SearchSpace& s = run_->setup.space;
    space_.names = run_->ParameterNames();
    space_.lower = s.Lower();
    space_.upper = s.Upper();
    space_.initial = s.Initial();
    space_.safe_lower = s.SafeLower();
    space_.safe_upper = s.SafeUpper();
  }

  const Space& space() const { return space_; }
  std::string robot() const { return run_->robot().name(); }
  std::string gait() const { return run_->gait(); }
  std::string fitness() const { return run_->fitness(); }
  uint64_t seed() const { return run_->setup.seed; }
  int workers() const { return evaluator_->workers(); }

  std::vector<Evaluation> Run(const std::vector<Genome>& genomes, int64_t generation,
                              int64_t first_index, bool normalized,
                              const std::optional<uint64_t>& seed) {
    if (generation < 1) {
      throw std::invalid_argument(
          fmt::format("generation must be >= 1 (the run database's count), got {}", generation));
    }
    std::vector<std::string> warnings;
    const std::vector<Genome> ready =
        PrepareGenomes(run_->setup.space, genomes, normalized, "genomes", false, &warnings);
    if (!warnings.empty()) {
      const py::object warn = py::module_::import("warnings").attr("warn");
      for (const std::string& w : warnings) warn(w, py::handle(PyExc_UserWarning), 2);
    }
    // Another seed: an evaluator of its own (one mjData per worker), kept for the next call.
    Evaluator* evaluator = evaluator_.get();
    if (seed && *seed != run_->setup.seed) {
      std::unique_ptr<Evaluator>& other = by_seed_[*seed];
      if (!other)
        other = std::make_unique<Evaluator>(run_->setup.task, evaluator_->workers(), *seed);
      evaluator = other.get();
    }
    py::gil_scoped_release release;
    // The evaluator counts generations from 0, the run database from 1.
    return evaluator->Evaluate(ready, generation - 1, first_index);
  }

  std::vector<PyEvaluation> Evaluate(const std::vector<Genome>& genomes, int64_t generation,
                                     int64_t first_index, bool normalized,
                                     const std::optional<uint64_t>& seed) {
    std::vector<PyEvaluation> out;
    for (const Evaluation& e : Run(genomes, generation, first_index, normalized, seed)) {
      PyEvaluation p;
      p.fitness = e.fitness;
      p.episodes = e.episodes;
      p.metrics = ToPython(e.metrics.ToJson());
      p.flags = ToPython(nlohmann::json(e.flags));
      out.push_back(std::move(p));
    }
    return out;
  }

  py::array_t<double> Fitnesses(const std::vector<Genome>& genomes, int64_t generation,
                                int64_t first_index, bool normalized,
                                const std::optional<uint64_t>& seed) {
    const std::vector<Evaluation> e = Run(genomes, generation, first_index, normalized, seed);
    py::array_t<double> out(static_cast<py::ssize_t>(e.size()));
    auto view = out.mutable_unchecked<1>();
    for (size_t i = 0; i < e.size(); ++i) view(static_cast<py::ssize_t>(i)) = e[i].fitness;
    return out;
  }

 private:
  std::unique_ptr<ResolvedRun> run_;
  std::unique_ptr<Evaluator> evaluator_;
  std::map<uint64_t, std::unique_ptr<Evaluator>> by_seed_;
  Space space_;
};

}  // namespace
}  // namespace evogait::python

PYBIND11_MODULE(evogait, m) {
  using namespace evogait::python;
  m.doc() =
      "evogait's evaluator for optimizers in Python: a robot walking a gait in MuJoCo, scored by "
      "a fitness. Bad arguments raise ValueError with the command line's message.";
  m.attr("__version__") = evogait::kVersion;
  m.attr("PROTOCOL_VERSION") = evogait::kProtocolVersion;

  py::class_<Space>(m, "Space", "The search space, in the gait's own units")
      .def_property_readonly("dim", &Space::dim)
      .def_readonly("names", &Space::names)
      .def_readonly("lower", &Space::lower)
      .def_readonly("upper", &Space::upper)
      .def_readonly("initial", &Space::initial, "The robot's designed gait: where learn starts")
      .def_readonly("safe_lower", &Space::safe_lower, "Seed 003's safe regions")
      .def_readonly("safe_upper", &Space::safe_upper)
      .def("__repr__", [](const Space& s) { return fmt::format("Space(dim={})", s.dim()); });

  py::class_<PyEvaluation>(m, "Evaluation", "One genome's score")
      .def_readonly("fitness", &PyEvaluation::fitness)
      .def_readonly("episodes", &PyEvaluation::episodes)
      .def_readonly("metrics", &PyEvaluation::metrics,
                    "Every metric of the episode the fitness came from (best.json's keys)")
      .def_readonly("flags", &PyEvaluation::flags)
      .def("__repr__", [](const PyEvaluation& e) {
        return fmt::format(
            "Evaluation(fitness={}, mean_speed={})", e.fitness,
            e.metrics.contains("mean_speed") ? e.metrics["mean_speed"].cast<double>() : 0.0);
      });

  m.def("learn", &Learn, py::kw_only(), py::arg("robot") = py::none(),
        py::arg("model") = py::none(), py::arg("gait") = py::none(),
        py::arg("optimizer") = py::none(), py::arg("fitness") = py::none(),
        py::arg("budget") = 1800, py::arg("settings") = py::none(), py::arg("workers") = 0,
        py::arg("seed") = 1, py::arg("db") = py::str(evogait::kDefaultDbFile),
        py::arg("name") = py::none(),
        "A whole learn run, recorded in `db` (None: not recorded) as `evogait learn` records "
        "it: returns learn --json's summary with run_id, db, best_fitness and best_genome. "
        "Ctrl-C stops it at the end of the generation under way, raising KeyboardInterrupt.");

  py::class_<PyStore>(m, "Store", "A run database, read-only: runs, generations, individuals")
      .def(py::init<const std::string&>(), py::arg("path") = evogait::kDefaultDbFile)
      .def("runs", &PyStore::Runs, "Every run: one dict each")
      .def("generations", &PyStore::Generations, py::arg("run_id"),
           "A run's generations: one dict each (best and mean fitness, evaluations, ...)")
      .def("individuals", &PyStore::Individuals, py::arg("run_id"),
           "A run's individuals by generation and index: genome (a dict by parameter name), "
           "fitness, flags, every metric")
      .def(
          "frame",
          [](const PyStore& store, int64_t run_id) {
            py::module_ pandas;
            try {
              pandas = py::module_::import("pandas");
            } catch (const py::error_already_set&) {
              throw py::import_error(
                  "Store.frame needs pandas (Debian: python3-pandas); Store.individuals() gives "
                  "the same rows as dicts");
            }
            return pandas.attr("json_normalize")(store.Individuals(run_id));
          },
          py::arg("run_id"),
          "A run's individuals as a pandas DataFrame, one column per genome parameter "
          "(genome.NAME) and metric (metrics.NAME)");

  py::class_<PyEvaluator>(m, "Evaluator",
                          "A configuration resolved as `evogait learn` resolves it, ready to "
                          "score genomes on `workers` threads (0: one per core)")
      .def(py::init<const Text&, const Text&, const Text&, const Text&, const py::object&, int,
                    uint64_t, const std::vector<std::string>&>(),
           py::kw_only(), py::arg("robot") = py::none(), py::arg("model") = py::none(),
           py::arg("gait") = py::none(), py::arg("fitness") = py::none(),
           py::arg("settings") = py::none(), py::arg("workers") = 0, py::arg("seed") = 1,
           py::arg("mesh_paths") = std::vector<std::string>{})
      .def_property_readonly("space", &PyEvaluator::space,
                             py::return_value_policy::reference_internal)
      .def_property_readonly("robot", &PyEvaluator::robot)
      .def_property_readonly("gait", &PyEvaluator::gait)
      .def_property_readonly("fitness", &PyEvaluator::fitness)
      .def_property_readonly("seed", &PyEvaluator::seed)
      .def_property_readonly("workers", &PyEvaluator::workers)
      .def("evaluate", &PyEvaluator::Evaluate, py::arg("genomes"), py::kw_only(),
           py::arg("generation") = 1, py::arg("first_index") = 0, py::arg("normalized") = false,
           py::arg("seed") = py::none(),
           "Scores a batch in parallel: a list of Evaluation, one per genome. Genomes are in the "
           "gait's units (on the unit box with normalized=True); values outside the bounds are "
           "projected onto them with a warning. seed: another seed than the evaluator's for the "
           "randomness of these evaluations (randomized physics).")
      .def("fitnesses", &PyEvaluator::Fitnesses, py::arg("genomes"), py::kw_only(),
           py::arg("generation") = 1, py::arg("first_index") = 0, py::arg("normalized") = false,
           py::arg("seed") = py::none(),
           "The fitnesses of a batch as a NumPy array (evaluate without the metrics)");
}
