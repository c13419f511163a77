// `evogait dashboard [--db FILE] [--host H] [--port P]`: the run database as a live web page,
// read-only.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>
#include <string>

#include "commands.hpp"
#include "common.hpp"
#include "evogait/report/dashboard.hpp"
#include "evogait/store/store.hpp"

namespace evogait::cli {

void AddDashboard(CLI::App& app, int& status) {
  auto o = std::make_shared<DashboardSettings>();
  o->db = kDefaultDbFile;
  CLI::App* cmd = app.add_subcommand(
      "dashboard",
      "Serve the run database as a web page: the list of runs with their state, and any run's "
      "report (learning curves, the optimizer's own state, the best individual's replay), both "
      "refreshing live while learn, sweep or live record into the database from other "
      "processes. Read-only: the database is never written, no file but it is read. Listens on "
      "127.0.0.1 (this machine only) unless --host says otherwise; Ctrl-C stops it.");
  AddDbOption(*cmd, o->db);
  cmd->add_option("--host", o->host,
                  "The address to listen on; anything but a loopback address serves every "
                  "machine that can reach this one (no password)")
      ->capture_default_str();
  cmd->add_option("--port", o->port, "The port (0: any free port, printed)")->capture_default_str();
  cmd->footer(
      "Examples:\n"
      "  # the runs of evogait.db at http://127.0.0.1:8765/\n"
      "  evogait dashboard\n"
      "  # watch a sweep learn, from another terminal\n"
      "  evogait sweep --grid optimizer.lambda=8,16 --repeats 3 & evogait dashboard --port 9000");
  cmd->callback([o, &status] {
    if (!IsLoopbackHost(o->host)) {
      std::cerr << fmt::format(
          "warning: --host {} serves the dashboard to every machine that can reach this one, "
          "without a password\n",
          o->host);
    }
    Dashboard dashboard(*o);
    // The address on standard output, alone on its line, so a script can read it.
    std::cout << dashboard.url() << std::endl;
    std::cerr << fmt::format("evogait dashboard of {} (read-only) at {}; Ctrl-C stops it\n", o->db,
                             dashboard.url());
    SignalGuard guard;
    dashboard.Run([] { return SignalGuard::requested(); });
    status = 0;
  });
}

}  // namespace evogait::cli
