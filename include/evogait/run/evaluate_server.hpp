#pragma once

// `evogait evaluate --stdio`: evogait's evaluator (robot, gait, episode, fitness) for an
// optimizer in any language, over JSON lines (docs/protocol.md): one request object per line
// in, one answer object per line out, in order; a bad request is answered with an error line
// and the server goes on.

#include <cstdint>
#include <iosfwd>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "evogait/eval/evaluator.hpp"
#include "evogait/run/resolve.hpp"

namespace evogait {

// The protocol's version: every answer carries it as "protocol"; a request may name the version
// it speaks, and one newer than this is refused.
inline constexpr int kProtocolVersion = 1;

struct EvaluateRequest {
  std::string op;               // "space", "evaluate", "replay" or "quit"
  nlohmann::json id;            // echoed in the answer (null when absent)
  std::vector<Genome> genomes;  // evaluate: the batch; replay: the one genome
  int64_t generation = 1;       // as the run database counts them, from 1
  int64_t first_index = 0;      // evaluate: genomes[k] is index first_index + k; replay: "index"
  bool normalized = false;      // genomes on the unit box instead of the gait's units
  bool metrics = true;          // answer every episode metric with each fitness
};

// One request line. Throws std::invalid_argument naming the key and the value: not a JSON
// object, an unknown or missing op or key, a value of the wrong type or range, a protocol
// newer than kProtocolVersion. The genomes' lengths and values are the server's to check.
EvaluateRequest ParseEvaluateRequest(std::string_view line);

// `genomes` in the gait's units, ready for an Evaluator: each checked for its length and finite
// values (std::invalid_argument naming "NAME[k]", or NAME alone for a single genome), mapped
// from the unit box when `normalized`, and every value outside the bounds projected onto them
// and said in `warnings` ("NAME[k][i] (PARAMETER) = V is outside [LO, HI]: evaluated at X").
std::vector<Genome> PrepareGenomes(const SearchSpace& space, const std::vector<Genome>& genomes,
                                   bool normalized, const std::string& name, bool single,
                                   std::vector<std::string>* warnings);

class EvaluateServer {
 public:
  // Serves `run`'s task (kept by reference: it must outlive the server) on `workers` threads
  // (0: one per core) with the run's seed.
  EvaluateServer(const ResolvedRun& run, int workers);

  // The answer line (no newline) to one request line: the op's answer, or {"error": "..."}
  // for a request that cannot be served. Sets *quit for a quit request.
  std::string Handle(std::string_view line, bool* quit = nullptr);

  // Answers every line of `in` (blank lines skipped) until its end or a quit, flushing each
  // answer. Returns the number of requests answered.
  int64_t Serve(std::istream& in, std::ostream& out);

 private:
  nlohmann::json Space() const;
  nlohmann::json Evaluate(const EvaluateRequest& request);

  const ResolvedRun& run_;
  Evaluator evaluator_;
};

}  // namespace evogait
