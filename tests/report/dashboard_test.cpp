#include "evogait/report/dashboard.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <httplib.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>

#include "../test_util.hpp"
#include "evogait/store/store.hpp"

namespace evogait {
namespace {

using test::ErrorOf;

std::string Bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

RunRecord Header(const std::string& name) {
  RunRecord r;
  r.name = name;
  r.seed = 1;
  r.config = {{"seed", 1}};
  r.robot = "quadruped";
  r.gait = "cpg";
  r.optimizer = "cmaes";
  r.fitness = "distance";
  r.parameter_names = {"a"};
  return r;
}

void Record(RunStore& store, int64_t run, int64_t generation) {
  GenerationStats g;
  g.generation = generation;
  g.evaluations = 4 * generation;
  g.best_fitness = g.generation_best = 0.5 * static_cast<double>(generation);
  g.stats = {{"sigma", 1.0 / static_cast<double>(generation)}};
  IndividualRecord i;
  i.generation = generation;
  i.genome = {0.1};
  i.normalized = {0.1};
  i.fitness = g.best_fitness;
  i.metrics = nlohmann::json::object();
  store.RecordGeneration(run, g, {i}, {generation, {{"x", 1}}, nlohmann::json::object()}, 4, {});
}

// A dashboard on an ephemeral port, served on its own thread for one test.
class Served {
 public:
  explicit Served(const std::string& db)
      : dashboard_([&] {
          DashboardSettings s;
          s.db = db;
          s.port = 0;
          s.poll_s = 0.05;
          return s;
        }()) {
    thread_ = std::thread([this] { dashboard_.Run(); });
  }
  ~Served() {
    dashboard_.Stop();
    thread_.join();
  }
  httplib::Client Client() const { return httplib::Client("127.0.0.1", dashboard_.port()); }
  const Dashboard& dashboard() const { return dashboard_; }

 private:
  Dashboard dashboard_;
  std::thread thread_;
};

class DashboardTest : public ::testing::Test {
 protected:
  void SetUp() override {
    scratch_ = std::make_unique<test::ScratchDir>();
    dir_ = scratch_->dir.string();
    db_ = dir_ + "/runs.db";
    RunStore store(db_);
    run_ = store.BeginRun(Header("walker"));
    Record(store, run_, 1);
  }
  std::unique_ptr<test::ScratchDir> scratch_;
  std::string dir_, db_;
  int64_t run_ = 0;
};

TEST_F(DashboardTest, ListsRunsAndServesTheirPages) {
  Served served(db_);
  httplib::Client client = served.Client();
  auto runs = client.Get("/api/runs");
  ASSERT_TRUE(runs);
  EXPECT_EQ(runs->status, 200);
  const nlohmann::json list = nlohmann::json::parse(runs->body);
  ASSERT_EQ(list.size(), 1u);
  EXPECT_EQ(list[0]["name"], "walker");
  EXPECT_EQ(list[0]["status"], "running");
  EXPECT_EQ(list[0]["generations"], 1);

  auto page = client.Get("/runs/1");
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  EXPECT_NE(page->body.find("id=\"evogait-dashboard\">{\"db\":"), std::string::npos);
  EXPECT_NE(page->get_header_value("Content-Type").find("text/html"), std::string::npos);
  auto index = client.Get("/");
  ASSERT_TRUE(index);
  EXPECT_NE(index->body.find("\"page\":\"runs\""), std::string::npos);

  auto unknown = client.Get("/api/runs/9");
  ASSERT_TRUE(unknown);
  EXPECT_EQ(unknown->status, 404);
  EXPECT_EQ(nlohmann::json::parse(unknown->body)["error"], "run 9 is not in " + db_);
  auto stream_of_unknown = client.Get("/api/runs/9/events");
  ASSERT_TRUE(stream_of_unknown);
  EXPECT_EQ(stream_of_unknown->status, 404);
  auto bad_after = client.Get("/api/runs/1/events?after=x");
  ASSERT_TRUE(bad_after);
  EXPECT_EQ(bad_after->status, 400);
  EXPECT_EQ(nlohmann::json::parse(bad_after->body)["error"],
            "after must be a generation number, got 'x'");
}

// Nothing but what the database holds is served: no file of the disk, however the path is
// spelled; and nothing is ever written.
TEST_F(DashboardTest, ServesNoFileAndWritesNothing) {
  std::ofstream(dir_ + "/secret.txt") << "the secret\n";
  const std::string before = Bytes(db_);
  {
    Served served(db_);
    httplib::Client client = served.Client();
    for (const std::string path :
         {"/../secret.txt", "/secret.txt", "/runs/../secret.txt", "/runs/1/../../secret.txt",
          "/%2e%2e/secret.txt", "/runs/%2e%2e%2fsecret.txt", "/api/runs/1/..%2f..%2fsecret.txt",
          "/..%5csecret.txt", "/runs.db", "/api/../runs.db", "//etc/passwd", "/etc/passwd",
          "/runs/1%00.txt", "/api/runs/1/../../../../etc/passwd"}) {
      auto res = client.Get(path);
      ASSERT_TRUE(res) << path;
      EXPECT_TRUE(res->status == 404 || res->status == 400) << path << ": " << res->status;
      EXPECT_EQ(res->body.find("the secret"), std::string::npos) << path;
      EXPECT_EQ(res->body.find("root:"), std::string::npos) << path;
      EXPECT_EQ(res->body.find("SQLite format"), std::string::npos) << path;
    }
    auto post = client.Post("/api/runs", "{}", "application/json");
    ASSERT_TRUE(post);
    EXPECT_EQ(post->status, 405);
    auto del = client.Delete("/api/runs/1");
    ASSERT_TRUE(del);
    EXPECT_EQ(del->status, 405);
    ASSERT_TRUE(client.Get("/api/runs/1"));
  }
  EXPECT_EQ(Bytes(db_), before);
}

// A page of another site resolving its name to 127.0.0.1 names itself in Host: refused.
TEST_F(DashboardTest, RefusesForeignHostNamesOnLoopback) {
  Served served(db_);
  httplib::Client client = served.Client();
  auto foreign = client.Get("/api/runs", {{"Host", "evil.example:8765"}});
  ASSERT_TRUE(foreign);
  EXPECT_EQ(foreign->status, 403);
  auto local = client.Get("/api/runs", {{"Host", "localhost:8765"}});
  ASSERT_TRUE(local);
  EXPECT_EQ(local->status, 200);
  EXPECT_TRUE(IsLoopbackHost("127.0.0.1"));
  EXPECT_TRUE(IsLoopbackHost("127.1.2.3"));
  EXPECT_TRUE(IsLoopbackHost("::1"));
  EXPECT_FALSE(IsLoopbackHost("0.0.0.0"));
  EXPECT_FALSE(IsLoopbackHost("192.168.1.2"));
  EXPECT_FALSE(IsLoopbackHost("evil.example"));
}

// Each generation another process records reaches an open stream as an event.
TEST_F(DashboardTest, StreamsNewGenerations) {
  Served served(db_);
  httplib::Client client = served.Client();
  std::mutex mutex;
  std::string received;
  std::thread writer([&] {
    RunStore store(db_);
    for (int64_t g = 2; g <= 3; ++g) {
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
      Record(store, run_, g);
    }
  });
  const auto start = std::chrono::steady_clock::now();
  client.set_read_timeout(5, 0);
  client.Get("/api/runs/1/events?after=1", [&](const char* data, size_t length) {
    std::lock_guard<std::mutex> lock(mutex);
    received.append(data, length);
    const bool done = received.find("\"generation\":[3]") != std::string::npos ||
                      received.find("\"generation\":[2,3]") != std::string::npos;
    return !done && std::chrono::steady_clock::now() - start < std::chrono::seconds(20);
  });
  writer.join();
  // Only generations after 1; each event a LogJson of the new ones and the run's row.
  EXPECT_EQ(received.find("\"generation\":[1"), std::string::npos) << received;
  EXPECT_NE(received.find("event: generations\ndata: "), std::string::npos) << received;
  EXPECT_NE(received.find("\"stats\":{\"sigma\":["), std::string::npos) << received;
  EXPECT_NE(received.find("\"generations\":3"), std::string::npos) << received;
}

TEST_F(DashboardTest, RefusesBadSettings) {
  DashboardSettings s;
  s.db = dir_ + "/none.db";
  EXPECT_EQ(ErrorOf([&] { Dashboard d(s); }),
            s.db + ": no such run database (evogait learn records runs into it)");
  s.db = db_;
  s.port = 70000;
  EXPECT_EQ(ErrorOf([&] { Dashboard d(s); }),
            "--port must be 0 (any free port) to 65535, got 70000");
  s.port = 0;
  Dashboard first(s);
  s.port = first.port();
  EXPECT_EQ(ErrorOf([&] { Dashboard d(s); }),
            fmt::format("--port {0}: cannot listen on 127.0.0.1:{0} (in use, or --host is not an "
                        "address of this machine)",
                        s.port));
}

}  // namespace
}  // namespace evogait
