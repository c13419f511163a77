#pragma once

// The MPI layer's plain parts (src/eval/mpi.cpp): its wire format and a rank's worker threads.
// Nothing here calls MPI. Not installed.

#include <fmt/format.h>
#include <sched.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <cstring>
#include <deque>
#include <functional>
#include <mutex>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "evogait/eval/evaluator.hpp"

namespace evogait::mpi::internal {

using std::chrono::microseconds;

// Little-endian bytes are all MPI carries here: every rank runs this same build.
class Writer {
 public:
  template <typename T>
  void Put(T v) {
    const size_t at = bytes_.size();
    bytes_.resize(at + sizeof(T));
    std::memcpy(bytes_.data() + at, &v, sizeof(T));
  }
  void PutString(const std::string& s) {
    Put<uint64_t>(s.size());
    bytes_ += s;
  }
  void PutDoubles(const std::vector<double>& v) {
    Put<uint64_t>(v.size());
    const size_t at = bytes_.size();
    bytes_.resize(at + v.size() * sizeof(double));
    if (!v.empty()) std::memcpy(bytes_.data() + at, v.data(), v.size() * sizeof(double));
  }
  std::string& bytes() { return bytes_; }

 private:
  std::string bytes_;
};

class Reader {
 public:
  explicit Reader(const std::string& bytes) : bytes_(bytes) {}
  template <typename T>
  T Get() {
    Need(sizeof(T));
    T v;
    std::memcpy(&v, bytes_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return v;
  }
  std::string GetString() {
    const auto n = Get<uint64_t>();
    Need(n);
    std::string s = bytes_.substr(at_, n);
    at_ += n;
    return s;
  }
  std::vector<double> GetDoubles() {
    const auto n = Get<uint64_t>();
    Need(n * sizeof(double));
    std::vector<double> v(n);
    if (n > 0) std::memcpy(v.data(), bytes_.data() + at_, n * sizeof(double));
    at_ += n * sizeof(double);
    return v;
  }

 private:
  void Need(size_t n) const {
    if (bytes_.size() - at_ < n) throw std::runtime_error("mpi: a message ended early");
  }
  const std::string& bytes_;
  size_t at_ = 0;
};

// An evaluation as it travels: the run store's JSON of it (exact doubles in MessagePack) and
// the tracking moments, which that JSON leaves out.
inline std::string EncodeEvaluation(const Evaluation& e) {
  nlohmann::json j = e;
  const TrackingMoments& t = e.metrics.tracking;
  j["tracking"] = {t.time, t.tt, t.xt, t.xx, t.yy, t.zz, t.vx, t.vxvx, t.vyvy, t.vzvz};
  const std::vector<uint8_t> packed = nlohmann::json::to_msgpack(j);
  return std::string(packed.begin(), packed.end());
}

inline Evaluation DecodeEvaluation(const std::string& bytes) {
  const nlohmann::json j = nlohmann::json::from_msgpack(bytes);
  Evaluation e = j.get<Evaluation>();
  const std::vector<double> t = j.at("tracking").get<std::vector<double> >();
  if (t.size() != 10) throw std::runtime_error("mpi: an evaluation's tracking moments are short");
  e.metrics.tracking = {t[0], t[1], t[2], t[3], t[4], t[5], t[6], t[7], t[8], t[9]};
  return e;
}

struct Job {
  uint64_t batch = 0;
  int64_t generation = 0, index = 0;
  Genome genome;
};
struct Done {
  uint64_t batch = 0;
  int64_t index = 0;
  bool ok = true;
  Evaluation evaluation;
  std::string error;  // !ok: what went wrong
};

// A rank's worker threads, each with its own Episode of one evogait::Evaluator: they take jobs
// from a queue and leave results for the main thread, the only one that talks MPI.
class Threads {
 public:
  explicit Threads(evogait::Evaluator& evaluator) : evaluator_(evaluator) {
    // An episode stops at its next step when the run is interrupted or its batch is over.
    evaluator_.set_interrupt([this] {
      return (interrupt_ && interrupt_()) || RunningBatch() < first_live_batch_.load();
    });
    for (int w = 0; w < evaluator.workers(); ++w) threads_.emplace_back([this, w] { Loop(w); });
  }
  ~Threads() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stopping_ = true;
      jobs_.clear();
    }
    job_cv_.notify_all();
    for (std::thread& t : threads_) t.join();
  }

  int size() const { return static_cast<int>(threads_.size()); }
  // Checked within every episode, with the end of its batch; set before any Push.
  void set_interrupt(std::function<bool()> interrupt) { interrupt_ = std::move(interrupt); }
  // Jobs of batches before `batch` are not wanted any more (copies handed out twice whose other
  // copy won): the running ones stop, the queued ones are dropped, each answered as
  // "interrupted" for its own, finished batch.
  void DropBefore(uint64_t batch) {
    if (batch <= first_live_batch_.load()) return;
    first_live_batch_ = batch;
    job_cv_.notify_all();
  }
  void Push(Job job) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      jobs_.push_back(std::move(job));
      ++held_;
    }
    job_cv_.notify_one();
  }
  // Jobs queued or running.
  int held() {
    std::lock_guard<std::mutex> lock(mutex_);
    return held_;
  }
  // Moves the finished results into `out`; waits up to `wait` for one when there is none yet.
  void Collect(std::vector<Done>* out, microseconds wait) {
    std::unique_lock<std::mutex> lock(mutex_);
    if (done_.empty() && wait.count() > 0) {
      done_cv_.wait_for(lock, wait, [&] { return !done_.empty(); });
    }
    for (Done& d : done_) out->push_back(std::move(d));
    done_.clear();
  }

 private:
  void Loop(int w) {
    for (;;) {
      Job job;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        job_cv_.wait(lock, [&] { return stopping_ || !jobs_.empty(); });
        if (stopping_) return;
        job = std::move(jobs_.front());
        jobs_.pop_front();
      }
      Done d;
      d.batch = job.batch;
      d.index = job.index;
      RunningBatch() = job.batch;
      try {
        if (job.batch < first_live_batch_.load()) throw EpisodeInterrupted();
        d.evaluation = evaluator_.EvaluateOne(job.genome, job.generation, job.index, w);
      } catch (const EpisodeInterrupted&) {
        d.ok = false;
        d.error = "interrupted";
      } catch (const std::exception& e) {
        d.ok = false;
        d.error = e.what();
      }
      {
        std::lock_guard<std::mutex> lock(mutex_);
        done_.push_back(std::move(d));
        --held_;
      }
      done_cv_.notify_all();
    }
  }

  // The batch of the job this thread runs.
  static uint64_t& RunningBatch() {
    thread_local uint64_t batch = 0;
    return batch;
  }

  evogait::Evaluator& evaluator_;
  std::function<bool()> interrupt_;
  std::atomic<uint64_t> first_live_batch_{0};
  std::vector<std::thread> threads_;
  std::mutex mutex_;
  std::condition_variable job_cv_, done_cv_;
  std::deque<Job> jobs_;
  std::vector<Done> done_;
  int held_ = 0;
  bool stopping_ = false;
};

// The cores this process may run on: mpirun binds each rank to one core by default, which a
// rank of several threads must be told not to (--bind-to none).
inline int AllowedCores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof(set), &set) != 0) return 0;
  return CPU_COUNT(&set);
}

inline std::string CoresWarning(int rank, int threads, int cores) {
  return fmt::format(
      "mpi: warning: rank {} runs {} threads on {} core{} it is bound to: start mpirun with "
      "--bind-to none (or --map-by slot:PE={}), srun with --cpus-per-task={}",
      rank, threads, cores, cores == 1 ? "" : "s", threads, threads);
}

}  // namespace evogait::mpi::internal
