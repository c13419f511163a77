#pragma once

// `evogait dashboard`: a read-only web page over the run database. The list of runs with their
// state, and any run's report, both refreshing live (server-sent events) while other processes
// learn into the same database.

#include <atomic>
#include <functional>
#include <memory>
#include <string>

namespace evogait {

struct DashboardSettings {
  std::string db;                  // the run database; must exist, opened read-only
  std::string host = "127.0.0.1";  // the interface to listen on
  int port = 8765;                 // 0: any free port (port() says which)
  double poll_s = 0.5;             // how often the database is looked at for news, s
  int max_streams = 16;            // open event streams at most (each holds a thread)
};

// Everything served is generated from the database: no file of the disk is ever served, so no
// path can lead outside it. Every request opens the database read-only (SQLite's query_only as
// well), so the dashboard cannot change a run even by mistake.
//
//   GET /                      the list of runs (HTML)
//   GET /runs/ID               a run's report, growing with each new generation (HTML)
//   GET /api/runs              the runs, as `evogait runs --json` lists them
//   GET /api/runs/ID           the report's data of one run (ReportData)
//   GET /api/events            text/event-stream: "runs" with the list whenever it changes
//   GET /api/runs/ID/events?after=G
//                              text/event-stream: "generations" {"run": row, "log": LogJson of
//                              the generations after G} for each batch of new generations
// While listening on a loopback address, a request naming another host (DNS rebinding) is
// refused with 403.
class Dashboard {
 public:
  // Checks the settings and the database and binds the port: std::invalid_argument naming the
  // option or file and the bad value (a port that is taken too).
  explicit Dashboard(const DashboardSettings& settings);
  ~Dashboard();
  Dashboard(const Dashboard&) = delete;
  Dashboard& operator=(const Dashboard&) = delete;

  int port() const;  // the port bound
  // "http://HOST:PORT/".
  std::string url() const;
  // Serves until Stop() or until `interrupted` answers true (asked ten times a second).
  void Run(const std::function<bool()>& interrupted = nullptr);
  // Ends Run() and every open event stream; safe from any thread.
  void Stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Whether `host` is a loopback address or name (127.0.0.0/8, ::1, localhost).
bool IsLoopbackHost(const std::string& host);

}  // namespace evogait
