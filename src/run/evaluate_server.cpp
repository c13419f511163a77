// The ask/tell server of `evogait evaluate --stdio` (docs/protocol.md).
//
// Choices:
// - Strict requests: an unknown key is an error, not ignored, so that a misspelt "genration"
//   never silently scores generation 1.
// - Generations count from 1 and indices from 0, as the run database records them: genome k of
//   an evaluate with (generation g, first_index i) scores exactly what `evogait replay` gives
//   individual i of generation g of a run learned with the same settings and seed.
// - Values outside the bounds are projected onto them (seed 002 3.2's reprojection, what the
//   optimizers' genomes get) and each is said in "warnings"; a wrong length or a value that is
//   not finite is an error for the whole request, nothing of it is evaluated.
#include "evogait/run/evaluate_server.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <istream>
#include <ostream>
#include <stdexcept>

#include "evogait/core/suggest.hpp"

namespace evogait {
namespace {

const std::vector<std::string> kOps = {"evaluate", "quit", "replay", "space"};

std::vector<std::string> KeysOf(const std::string& op) {
  if (op == "evaluate") {
    return {"first_index", "generation", "genomes", "id",
            "metrics",     "normalized", "op",      "protocol"};
  }
  if (op == "replay") {
    return {"generation", "genome", "id", "index", "metrics", "normalized", "op", "protocol"};
  }
  return {"id", "op", "protocol"};
}

Genome GenomeOf(const nlohmann::json& v, const std::string& what) {
  if (!v.is_array()) {
    throw std::invalid_argument(
        fmt::format("\"{}\" must be an array of numbers, got {}", what, v.dump()));
  }
  Genome g;
  for (size_t i = 0; i < v.size(); ++i) {
    if (!v[i].is_number()) {
      throw std::invalid_argument(
          fmt::format("\"{}\"[{}] must be a number, got {}", what, i, v[i].dump()));
    }
    g.push_back(v[i].get<double>());
  }
  return g;
}

int64_t IntegerOf(const nlohmann::json& v, const char* key, int64_t min) {
  if (!v.is_number_integer() || v.get<int64_t>() < min) {
    throw std::invalid_argument(
        fmt::format("\"{}\" must be an integer >= {}, got {}", key, min, v.dump()));
  }
  return v.get<int64_t>();
}

bool BoolOf(const nlohmann::json& v, const char* key) {
  if (!v.is_boolean()) {
    throw std::invalid_argument(fmt::format("\"{}\" must be true or false, got {}", key, v.dump()));
  }
  return v.get<bool>();
}

nlohmann::json ResultJson(const Evaluation& e, bool metrics) {
  nlohmann::json r = {{"fitness", e.fitness}, {"flags", e.flags}, {"episodes", e.episodes}};
  if (metrics) r["metrics"] = e.metrics.ToJson();
  return r;
}

}  // namespace

EvaluateRequest ParseEvaluateRequest(std::string_view line) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(line);
  } catch (const nlohmann::json::exception& e) {
    // A syntax error or a number past double's range (1e400); nlohmann's message names the
    // place, its "[json.exception.parse_error.101] " prefix goes.
    std::string what = e.what();
    const size_t cut = what.find("] ");
    throw std::invalid_argument("not JSON: " +
                                (cut == std::string::npos ? what : what.substr(cut + 2)));
  }
  if (!j.is_object()) {
    throw std::invalid_argument(fmt::format("a request is a JSON object, got {}", j.dump()));
  }
  EvaluateRequest r;
  if (j.contains("id")) r.id = j["id"];
  if (j.contains("protocol")) {
    const int64_t v = IntegerOf(j["protocol"], "protocol", 1);
    if (v > kProtocolVersion) {
      throw std::invalid_argument(fmt::format(
          "protocol {} is newer than this evogait's ({}): update evogait", v, kProtocolVersion));
    }
  }
  if (!j.contains("op")) {
    throw std::invalid_argument(fmt::format("\"op\" is missing; valid: {}", fmt::join(kOps, ", ")));
  }
  if (!j["op"].is_string()) {
    throw std::invalid_argument(fmt::format("\"op\" must be a string, got {}", j["op"].dump()));
  }
  r.op = j["op"].get<std::string>();
  if (std::find(kOps.begin(), kOps.end(), r.op) == kOps.end()) {
    throw std::invalid_argument(fmt::format("unknown op '{}'; valid: {}{}", r.op,
                                            fmt::join(kOps, ", "), DidYouMean(r.op, kOps)));
  }
  const std::vector<std::string> keys = KeysOf(r.op);
  for (const auto& item : j.items()) {
    if (std::find(keys.begin(), keys.end(), item.key()) == keys.end()) {
      throw std::invalid_argument(fmt::format("{}: unknown key '{}'; valid: {}{}", r.op, item.key(),
                                              fmt::join(keys, ", "), DidYouMean(item.key(), keys)));
    }
  }
  if (j.contains("generation")) r.generation = IntegerOf(j["generation"], "generation", 1);
  if (j.contains("normalized")) r.normalized = BoolOf(j["normalized"], "normalized");
  if (j.contains("metrics")) r.metrics = BoolOf(j["metrics"], "metrics");
  if (r.op == "evaluate") {
    if (!j.contains("genomes")) throw std::invalid_argument("evaluate: \"genomes\" is missing");
    const nlohmann::json& g = j["genomes"];
    if (!g.is_array()) {
      throw std::invalid_argument(
          fmt::format("\"genomes\" must be an array of genomes, got {}", g.dump()));
    }
    for (size_t k = 0; k < g.size(); ++k) {
      r.genomes.push_back(GenomeOf(g[k], fmt::format("genomes[{}]", k)));
    }
    if (j.contains("first_index")) r.first_index = IntegerOf(j["first_index"], "first_index", 0);
  } else if (r.op == "replay") {
    if (!j.contains("genome")) throw std::invalid_argument("replay: \"genome\" is missing");
    r.genomes.push_back(GenomeOf(j["genome"], "genome"));
    if (j.contains("index")) r.first_index = IntegerOf(j["index"], "index", 0);
  }
  return r;
}

EvaluateServer::EvaluateServer(const ResolvedRun& run, int workers)
    : run_(run), evaluator_(run.setup.task, workers, run.setup.seed) {}

nlohmann::json EvaluateServer::Space() const {
  const SearchSpace& space = run_.setup.space;
  return {{"robot", run_.robot().name()},    {"gait", run_.gait()},
          {"fitness", run_.fitness()},       {"seed", run_.setup.seed},
          {"workers", evaluator_.workers()}, {"dim", space.dim()},
          {"names", run_.ParameterNames()},  {"lower", space.Lower()},
          {"upper", space.Upper()},          {"initial", space.Initial()},
          {"safe_lower", space.SafeLower()}, {"safe_upper", space.SafeUpper()}};
}

std::vector<Genome> PrepareGenomes(const SearchSpace& space, const std::vector<Genome>& genomes,
                                   bool normalized, const std::string& name, bool single,
                                   std::vector<std::string>* warnings) {
  std::vector<Genome> out;
  for (size_t k = 0; k < genomes.size(); ++k) {
    const std::string what = single ? name : fmt::format("{}[{}]", name, k);
    Genome g = genomes[k];
    space.CheckGenome(g, what);
    for (size_t i = 0; i < g.size(); ++i) {
      const double lo = normalized ? 0.0 : space[i].lo;
      const double hi = normalized ? 1.0 : space[i].hi;
      if (g[i] < lo || g[i] > hi) {
        const double in = std::clamp(g[i], lo, hi);
        if (warnings) {
          warnings->push_back(fmt::format("{}[{}] ({}) = {} is outside [{}, {}]: evaluated at {}",
                                          what, i, space[i].name, g[i], lo, hi, in));
        }
        g[i] = in;
      }
    }
    out.push_back(normalized ? space.Denormalize(g) : g);
  }
  return out;
}

nlohmann::json EvaluateServer::Evaluate(const EvaluateRequest& request) {
  std::vector<std::string> warnings;
  const bool replay = request.op == "replay";
  const std::vector<Genome> genomes =
      PrepareGenomes(run_.setup.space, request.genomes, request.normalized,
                     replay ? "genome" : "genomes", replay, &warnings);
  // The evaluator counts generations from 0, the run database from 1.
  const int64_t generation = request.generation - 1;
  nlohmann::json answer;
  if (request.op == "replay") {
    const Evaluation e = evaluator_.EvaluateOne(genomes[0], generation, request.first_index);
    answer["result"] = ResultJson(e, request.metrics);
  } else {
    nlohmann::json results = nlohmann::json::array();
    for (const Evaluation& e : evaluator_.Evaluate(genomes, generation, request.first_index)) {
      results.push_back(ResultJson(e, request.metrics));
    }
    answer["results"] = std::move(results);
  }
  if (!warnings.empty()) answer["warnings"] = warnings;
  return answer;
}

std::string EvaluateServer::Handle(std::string_view line, bool* quit) {
  if (quit) *quit = false;
  nlohmann::json answer;
  nlohmann::json id;
  try {
    const EvaluateRequest request = ParseEvaluateRequest(line);
    id = request.id;
    if (request.op == "space") {
      answer = Space();
    } else if (request.op == "quit") {
      if (quit) *quit = true;
      answer = nlohmann::json::object();
    } else {
      answer = Evaluate(request);
    }
    answer["op"] = request.op;
  } catch (const std::exception& e) {
    const bool bad_input = dynamic_cast<const std::invalid_argument*>(&e) != nullptr;
    answer = {
        {"error", bad_input ? std::string(e.what()) : fmt::format("internal error: {}", e.what())}};
    // The request's id when it has one, so that a client matches the error to its request.
    try {
      const nlohmann::json j = nlohmann::json::parse(line);
      if (j.is_object() && j.contains("id")) id = j["id"];
    } catch (const nlohmann::json::exception&) {
    }
  }
  if (!id.is_null()) answer["id"] = id;
  answer["protocol"] = kProtocolVersion;
  // One line: nlohmann writes non-finite numbers as null; text that is not UTF-8 (from an id or
  // a key) is replaced rather than thrown.
  return answer.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

int64_t EvaluateServer::Serve(std::istream& in, std::ostream& out) {
  int64_t answered = 0;
  std::string line;
  while (std::getline(in, line)) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    bool quit = false;
    out << Handle(line, &quit) << '\n' << std::flush;
    ++answered;
    if (quit) break;
  }
  return answered;
}

}  // namespace evogait
