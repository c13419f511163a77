// `evogait evaluate --stdio`: the evaluator of a configuration served over JSON lines to an
// optimizer in any language (docs/protocol.md).
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>

#include "commands.hpp"
#include "common.hpp"
#include "evogait/run/evaluate_server.hpp"

namespace evogait::cli {

void AddEvaluate(CLI::App& app, int& status) {
  struct Options {
    ConfigOptions config;
    bool stdio = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "evaluate",
      "Serve evogait's evaluator (robot, gait, episodes, fitness) to an optimizer in any "
      "language: with --stdio, one JSON request per line on standard input ({\"op\":\"space\"}, "
      "{\"op\":\"evaluate\",\"genomes\":[[...],...],\"generation\":1}, {\"op\":\"replay\",...}, "
      "{\"op\":\"quit\"}), one JSON answer per line on standard output, in order; a bad request "
      "is answered with {\"error\": \"...\"} and the server goes on. Batches are evaluated on "
      "--workers threads. The options are learn's: with the same ones and --seed, genome k of "
      "(generation g, first_index i) scores what evogait replay gives individual i + k of "
      "generation g of that learn run. Protocol: docs/protocol.md.");
  AddConfigOptions(*cmd, o->config, "Unused (an optimizer's budget is its own)");
  cmd->add_flag("--stdio", o->stdio, "Serve the JSON-lines protocol on stdin/stdout");
  cmd->footer(
      "Examples:\n"
      "  # JSON lines in, scores out (docs/protocol.md)\n"
      "  evogait evaluate --stdio --robot darwin\n"
      "  # the search space\n"
      "  echo '{\"op\": \"space\"}' | evogait evaluate --stdio");
  cmd->callback([o, &status] {
    if (!o->stdio) {
      throw std::invalid_argument(
          "evaluate: give --stdio (JSON lines on standard input and output, docs/protocol.md)");
    }
    const ResolvedRun run = Resolve(o->config.Build());
    EvaluateServer server(run, run.setup.workers);
    std::cerr << fmt::format(
        "evogait evaluate: serving protocol {} for {} ({}, {}, seed {}) on {} worker(s); one "
        "JSON request per line\n",
        kProtocolVersion, run.robot().name(), run.gait(), run.fitness(), run.setup.seed,
        run.setup.workers);
    std::ios::sync_with_stdio(false);
    server.Serve(std::cin, std::cout);
    status = 0;
  });
}

}  // namespace evogait::cli
