// `evogait dashboard`: the run database served read-only over HTTP (cpp-httplib), with
// server-sent events for what other processes record meanwhile.
#include "evogait/report/dashboard.hpp"

#include <arpa/inet.h>
#include <fmt/format.h>
#include <httplib.h>

#include <chrono>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "evogait/core/version.hpp"
#include "evogait/report/report.hpp"
#include "evogait/run/recorded.hpp"
#include "evogait/store/store.hpp"

namespace evogait {
namespace {

constexpr const char* kJson = "application/json";
constexpr const char* kHtml = "text/html; charset=utf-8";
// A comment line this often keeps proxies and browsers from closing a quiet stream.
constexpr double kKeepAliveS = 15;

std::string Event(const std::string& name, const nlohmann::json& data) {
  return fmt::format("event: {}\ndata: {}\n\n", name, data.dump());
}

nlohmann::json RunsJson(const RunStore& store) {
  nlohmann::json rows = nlohmann::json::array();
  for (const RunRecord& r : store.Runs()) rows.push_back(RunRowJson(r));
  return rows;
}

// The host part of a Host header: "[::1]:8765" -> "::1", "localhost:80" -> "localhost".
std::string HostOf(const std::string& header) {
  if (!header.empty() && header.front() == '[') {
    const size_t end = header.find(']');
    return end == std::string::npos ? header : header.substr(1, end - 1);
  }
  return header.substr(0,
                       header.rfind(':') == std::string::npos ? header.size() : header.rfind(':'));
}

}  // namespace

bool IsLoopbackHost(const std::string& host) {
  if (host == "localhost" || host == "::1") return true;
  in_addr a{};
  return inet_pton(AF_INET, host.c_str(), &a) == 1 && (ntohl(a.s_addr) >> 24) == 127;
}

struct Dashboard::Impl {
  DashboardSettings settings;
  httplib::Server server;
  int port = 0;
  std::atomic<bool> stopping{false};
  std::atomic<int> streams{0};

  RunStore Open() const { return RunStore(settings.db, RunStore::Mode::kReadOnly); }

  // Sleeps up to `seconds` in short steps; false once the dashboard stops.
  bool Wait(double seconds) const {
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (std::chrono::steady_clock::now() < until) {
      if (stopping) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    return !stopping;
  }

  // An event stream: `poll` is asked every poll_s for what to send ("" for nothing new).
  void Stream(httplib::Response& res, std::function<std::string()> poll) {
    if (streams.fetch_add(1) >= settings.max_streams) {
      streams.fetch_sub(1);
      res.status = 503;
      res.set_content(
          fmt::format("too many open event streams (at most {})\n", settings.max_streams),
          "text/plain");
      return;
    }
    res.set_header("Cache-Control", "no-store");
    res.set_chunked_content_provider(
        "text/event-stream",
        [this, poll = std::move(poll), quiet_s = 0.0](size_t, httplib::DataSink& sink) mutable {
          std::string text;
          try {
            text = poll();
          } catch (const std::exception& e) {
            text = Event("failure", {{"message", e.what()}});
          }
          if (text.empty() && quiet_s >= kKeepAliveS) text = ": keep-alive\n\n";
          quiet_s = text.empty() ? quiet_s + settings.poll_s : 0.0;
          if (!text.empty() && !sink.write(text.data(), text.size())) return false;
          if (!Wait(settings.poll_s)) {
            sink.done();
            return false;
          }
          return sink.is_writable();
        },
        [this](bool) { streams.fetch_sub(1); });
  }

  void Routes() {
    const std::string generator = fmt::format("evogait {}", kVersion);
    server.Get("/", [this, generator](const httplib::Request&, httplib::Response& res) {
      res.set_content(ViewerHtml("evogait dashboard", "evogait-dashboard",
                                 {{"page", "runs"}, {"db", settings.db}, {"generator", generator}}),
                      kHtml);
    });
    server.Get(R"(/runs/(\d{1,18}))", [this, generator](const httplib::Request& req,
                                                        httplib::Response& res) {
      const int64_t id = std::stoll(req.matches[1]);
      res.set_content(
          ViewerHtml(fmt::format("evogait dashboard: run {}", id), "evogait-dashboard",
                     {{"page", "run"}, {"run", id}, {"db", settings.db}, {"generator", generator}}),
          kHtml);
    });
    // Browsers ask for it on their own: nothing, rather than an error in their console.
    server.Get("/favicon.ico",
               [](const httplib::Request&, httplib::Response& res) { res.status = 204; });
    server.Get("/api/runs", [this](const httplib::Request&, httplib::Response& res) {
      res.set_content(RunsJson(Open()).dump(), kJson);
    });
    server.Get(R"(/api/runs/(\d{1,18}))",
               [this](const httplib::Request& req, httplib::Response& res) {
                 const RunStore store = Open();
                 const RecordedRun run = LoadRecordedRun(store, std::stoll(req.matches[1]));
                 res.set_content(ReportData({run}).dump(), kJson);
               });
    server.Get("/api/events", [this](const httplib::Request&, httplib::Response& res) {
      Stream(res, [this, last = std::string()]() mutable {
        const std::string now = RunsJson(Open()).dump();
        if (now == last) return std::string();
        last = now;
        return fmt::format("event: runs\ndata: {}\n\n", now);
      });
    });
    server.Get(R"(/api/runs/(\d{1,18})/events)",
               [this](const httplib::Request& req, httplib::Response& res) {
                 const int64_t id = std::stoll(req.matches[1]);
                 int64_t after = 0;
                 if (req.has_param("after")) {
                   const std::string text = req.get_param_value("after");
                   if (text.empty() || text.size() > 18 ||
                       text.find_first_not_of("0123456789") != std::string::npos) {
                     throw std::invalid_argument(
                         fmt::format("after must be a generation number, got '{}'", text));
                   }
                   after = std::stoll(text);
                 }
                 Open().Load(id);  // an unknown run: 404 before the stream starts
                 Stream(res, [this, id, after, last_row = std::string()]() mutable {
                   const RunStore store = Open();
                   const RunRecord row = store.Load(id);
                   const std::vector<GenerationStats> news = store.Generations(id, after);
                   nlohmann::json j = RunRowJson(row);
                   j.erase("updated");  // changes with every write; the rest says what changed
                   const std::string now = j.dump();
                   if (news.empty() && now == last_row) return std::string();
                   last_row = now;
                   if (!news.empty()) after = news.back().generation;
                   return Event("generations", {{"run", RunRowJson(row)}, {"log", LogJson(news)}});
                 });
               });
  }
};

Dashboard::Dashboard(const DashboardSettings& settings) : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.settings = settings;
  if (settings.port < 0 || settings.port > 65535) {
    throw std::invalid_argument(
        fmt::format("--port must be 0 (any free port) to 65535, got {}", settings.port));
  }
  if (!(settings.poll_s > 0)) {
    throw std::invalid_argument(fmt::format("poll_s must be > 0, got {}", settings.poll_s));
  }
  if (settings.host.empty()) throw std::invalid_argument("--host must name an address, got ''");
  s.Open();  // the database exists and is one of ours
  s.Routes();
  const bool loopback = IsLoopbackHost(settings.host);
  s.server.set_pre_routing_handler([loopback](const httplib::Request& req, httplib::Response& res) {
    if (req.method != "GET" && req.method != "HEAD") {
      res.status = 405;
      res.set_content("the dashboard is read-only: GET only\n", "text/plain");
      return httplib::Server::HandlerResponse::Handled;
    }
    // A page of another site that resolves its own name to 127.0.0.1 (DNS rebinding) sends its
    // own name as Host: refused, so no other site can read the database through a browser.
    if (loopback && !IsLoopbackHost(HostOf(req.get_header_value("Host")))) {
      res.status = 403;
      res.set_content("this dashboard answers to loopback names only\n", "text/plain");
      return httplib::Server::HandlerResponse::Handled;
    }
    res.set_header("X-Content-Type-Options", "nosniff");
    res.set_header("Referrer-Policy", "no-referrer");
    res.set_header("Cache-Control", "no-store");
    return httplib::Server::HandlerResponse::Unhandled;
  });
  s.server.set_exception_handler(
      [](const httplib::Request&, httplib::Response& res, std::exception_ptr ep) {
        std::string message = "internal error";
        res.status = 500;
        try {
          std::rethrow_exception(ep);
        } catch (const std::invalid_argument& e) {
          // An unknown run or a bad parameter: the store's own words.
          message = e.what();
          res.status = std::string(e.what()).find(" is not in ") != std::string::npos ? 404 : 400;
        } catch (const std::exception& e) {
          message = e.what();
        }
        res.set_content(nlohmann::json{{"error", message}}.dump(), kJson);
      });
  s.server.set_error_handler([](const httplib::Request&, httplib::Response& res) {
    if (res.body.empty()) {
      res.set_content(res.status == 404 ? "not found\n" : fmt::format("error {}\n", res.status),
                      "text/plain");
    }
  });
  // Event streams hold a thread each: room for all of them and for plain requests beside.
  const int threads = settings.max_streams + 8;
  s.server.new_task_queue = [threads] { return new httplib::ThreadPool(threads); };
  s.server.set_keep_alive_timeout(2);
  // SO_REUSEADDR alone: httplib's default SO_REUSEPORT would let a second dashboard share a
  // port that is taken instead of failing.
  s.server.set_socket_options([](socket_t sock) {
    int yes = 1;
    setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof(yes));
  });
  s.port = settings.port == 0
               ? s.server.bind_to_any_port(settings.host)
               : (s.server.bind_to_port(settings.host, settings.port) ? settings.port : -1);
  if (s.port < 0) {
    throw std::invalid_argument(
        fmt::format("--port {}: cannot listen on {}:{} (in use, or "
                    "--host is not an address of this machine)",
                    settings.port, settings.host, settings.port));
  }
}

Dashboard::~Dashboard() { Stop(); }

int Dashboard::port() const { return impl_->port; }

std::string Dashboard::url() const {
  const std::string& host = impl_->settings.host;
  const bool v6 = host.find(':') != std::string::npos;
  return fmt::format("http://{}{}{}:{}/", v6 ? "[" : "", host, v6 ? "]" : "", impl_->port);
}

void Dashboard::Run(const std::function<bool()>& interrupted) {
  // Stop() may come before listen has begun, when the server's own stop does nothing: asked
  // again until listen returns.
  std::atomic<bool> done{false};
  std::thread watcher([this, &interrupted, &done] {
    while (!done) {
      if (interrupted && interrupted()) impl_->stopping = true;
      if (impl_->stopping) impl_->server.stop();
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  });
  impl_->server.listen_after_bind();
  done = true;
  watcher.join();
  impl_->stopping = true;
}

void Dashboard::Stop() {
  impl_->stopping = true;
  impl_->server.stop();
}

}  // namespace evogait
