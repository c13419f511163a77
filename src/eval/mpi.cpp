// Evaluations over MPI ranks. Rank 0 hands out genomes as ranks ask for them and collects whole
// evaluations; only the main thread of a rank calls MPI (MPI_THREAD_FUNNELED), its worker
// threads only simulate.
#include "evogait/eval/mpi.hpp"

#include <fmt/format.h>

#include <cstdlib>
#include <iostream>
#include <optional>
#include <stdexcept>

#ifdef EVOGAIT_MPI
#include <mpi.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

#include "mpi_internal.hpp"
#endif

namespace evogait::mpi {

bool Launched() {
  // OpenMPI's mpirun, PMIx (srun --mpi=pmix, mpirun 4.x), PMI-1/2 (srun, MPICH's hydra).
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"}) {
    if (std::getenv(v)) return true;
  }
  return false;
}

void CheckSettings(const Settings& s) {
  if (s.workers < 0) {
    throw std::invalid_argument(fmt::format("--workers must be >= 0, got {}", s.workers));
  }
  if (!(s.timeout_s > 0)) {
    throw std::invalid_argument(fmt::format("--mpi-timeout must be > 0 s, got {}", s.timeout_s));
  }
}

#ifndef EVOGAIT_MPI

bool Built() { return false; }

World::World(const std::string& what) {
  throw std::invalid_argument(fmt::format(
      "{}: this evogait was built without MPI (install libopenmpi-dev and openmpi-bin, then "
      "configure again)",
      what));
}
World::~World() = default;
std::string World::Share(const std::string&) { throw std::logic_error("no MPI"); }
std::vector<std::string> World::Gather(const std::string&) { throw std::logic_error("no MPI"); }
int World::Finish(int) { throw std::logic_error("no MPI"); }
void World::Post(int, int, const std::string&) { throw std::logic_error("no MPI"); }
std::optional<World::Message> World::Next(int, double) { throw std::logic_error("no MPI"); }
void World::Abort(const std::string& message, int status) {
  std::cerr << message << "\n";
  std::exit(status);
}
struct Evaluator::Impl {};
Evaluator::Evaluator(World&, Task, uint64_t, const Settings&) { throw std::logic_error("no MPI"); }
Evaluator::~Evaluator() = default;
std::vector<Evaluation> Evaluator::Evaluate(const std::vector<Genome>&, int64_t, int64_t) {
  throw std::logic_error("no MPI");
}
void Evaluator::set_interrupt(const std::function<bool()>&) {}
int Serve(World&, const Task&, uint64_t, const Settings&) { throw std::logic_error("no MPI"); }

#else

bool Built() { return true; }

namespace {

using Clock = std::chrono::steady_clock;
using internal::AllowedCores;
using internal::CoresWarning;
using internal::Done;
using internal::Job;
using internal::Reader;
using internal::Threads;
using internal::Writer;
using std::chrono::microseconds;

// How long rank 0 waits for a rank to finish its last episode when told to stop.
constexpr double kFinishS = 120;

enum Tag : int { kSetup = 1, kReady = 2, kWork = 3, kUpdate = 4, kStop = 5, kBye = 6 };

// Sleeps between tests of a wait: briefly first (an answer is usually on its way), then longer,
// at most 0.5 ms, so that an idle rank costs its node's workers next to nothing.
class Backoff {
 public:
  void Reset() { next_ = microseconds(5); }
  // `longest`: how long a wait may grow when nothing is due soon (every waiting thread's wakeup
  // preempts a worker on a busy node).
  microseconds Next(microseconds longest = microseconds(500)) {
    const microseconds d = std::min(next_, longest);
    next_ = std::min(next_ * 2, longest);
    return d;
  }
  void Sleep() { std::this_thread::sleep_for(Next()); }

 private:
  microseconds next_{5};
};

double SecondsSince(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// Adds the time of its scope to `total`: what packing, sending, receiving and unpacking
// messages costs, as World::message_s() reports it.
class Timed {
 public:
  explicit Timed(double& total) : total_(total), start_(Clock::now()) {}
  ~Timed() { total_ += SecondsSince(start_); }
  Timed(const Timed&) = delete;
  Timed& operator=(const Timed&) = delete;

 private:
  double& total_;
  Clock::time_point start_;
};

bool Probe(int source, int tag, MPI_Status* status) {
  int flag = 0;
  MPI_Iprobe(source, tag, MPI_COMM_WORLD, &flag, status);
  return flag != 0;
}

// Sends that are not waited for: a small message is copied out at once, but its request
// completes only once the receiver looks at the network, and the receiver may be a rank that
// sleeps while its threads work. Requests are tested as the sender goes on; the order of
// messages between two ranks is kept (MPI does not let them overtake).
class Outbox {
 public:
  Outbox() = default;
  Outbox(const Outbox&) = delete;
  Outbox& operator=(const Outbox&) = delete;
  ~Outbox() { Drain(); }

  void Post(std::string bytes, int dest, int tag) {
    items_.push_back({std::move(bytes), MPI_REQUEST_NULL});
    Item& item = items_.back();
    MPI_Isend(item.bytes.data(), static_cast<int>(item.bytes.size()), MPI_BYTE, dest, tag,
              MPI_COMM_WORLD, &item.request);
    Progress();
  }
  // Forgets the sends that completed (in order).
  void Progress() {
    while (!items_.empty()) {
      int done = 0;
      MPI_Test(&items_.front().request, &done, MPI_STATUS_IGNORE);
      if (!done) return;
      items_.pop_front();
    }
  }
  // Waits, without spinning, until every send completed.
  void Drain();

 private:
  struct Item {
    std::string bytes;
    MPI_Request request;
  };
  std::deque<Item> items_;  // a deque: elements stay where MPI was told they are
};

std::string Receive(const MPI_Status& probed) {
  int count = 0;
  MPI_Get_count(&probed, MPI_BYTE, &count);
  std::string bytes(static_cast<size_t>(count), '\0');
  MPI_Recv(bytes.data(), count, MPI_BYTE, probed.MPI_SOURCE, probed.MPI_TAG, MPI_COMM_WORLD,
           MPI_STATUS_IGNORE);
  return bytes;
}

// A send that does not spin while a large message waits for its receiver.
void Send(const std::string& bytes, int dest, int tag) {
  MPI_Request request;
  MPI_Isend(bytes.data(), static_cast<int>(bytes.size()), MPI_BYTE, dest, tag, MPI_COMM_WORLD,
            &request);
  Backoff backoff;
  for (;;) {
    int done = 0;
    MPI_Test(&request, &done, MPI_STATUS_IGNORE);
    if (done) return;
    backoff.Sleep();
  }
}

void Outbox::Drain() {
  Backoff backoff;
  for (Progress(); !items_.empty(); Progress()) backoff.Sleep();
}

// What a rank other than 0 tells rank 0 after its threads finished something, or every second
// while it holds work: its thread count, how many more genomes it takes, its results.
std::string EncodeUpdate(int threads, int want, const std::vector<Done>& done, double message_s) {
  Writer w;
  w.Put<double>(message_s);
  w.Put<int32_t>(AllowedCores());
  w.Put<int32_t>(threads);
  w.Put<int32_t>(want);
  w.Put<uint32_t>(static_cast<uint32_t>(done.size()));
  for (const Done& d : done) {
    w.Put<uint64_t>(d.batch);
    w.Put<int64_t>(d.index);
    w.Put<uint8_t>(d.ok ? 1 : 0);
    w.PutString(d.ok ? internal::EncodeEvaluation(d.evaluation) : d.error);
  }
  return std::move(w.bytes());
}

}  // namespace

World::World(const std::string& what) {
  if (!Launched()) {
    throw std::invalid_argument(fmt::format(
        "{}: this evogait was not started by an MPI launcher; run it as mpirun -np N evogait ... "
        "{} (or srun under Slurm)",
        what, what));
  }
  int initialized = 0;
  MPI_Initialized(&initialized);
  if (initialized) throw std::logic_error("mpi::World: MPI is already initialized");
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  remote_message_s_.assign(static_cast<size_t>(size_), 0.0);
}

World::~World() {
  if (!finished_) {
    if (root()) {
      try {
        Finish(2);
      } catch (...) {
        MPI_Abort(MPI_COMM_WORLD, 2);
      }
    } else {
      // A rank leaving on its own (its error is on standard error already) would leave rank 0
      // waiting for it.
      MPI_Abort(MPI_COMM_WORLD, 1);
    }
  }
  MPI_Finalize();
}

void World::Abort(const std::string& message, int status) {
  std::cerr << message << std::endl;
  MPI_Abort(MPI_COMM_WORLD, status);
  std::_Exit(status);
}

std::string World::Share(const std::string& bytes) {
  if (root()) {
    for (int r = 1; r < size_; ++r) Send(bytes, r, kSetup);
    return bytes;
  }
  Backoff backoff;
  MPI_Status st;
  for (;;) {
    if (Probe(0, MPI_ANY_TAG, &st)) {
      const std::string word = Receive(st);
      if (st.MPI_TAG == kSetup) return word;
      if (st.MPI_TAG != kStop) continue;
      Send("", 0, kBye);
      finished_ = true;
      throw Stopped(Reader(word).Get<int32_t>());
    }
    backoff.Sleep();
  }
}

void World::Post(int dest, int tag, const std::string& bytes) {
  if (tag < kUserTag) throw std::logic_error(fmt::format("mpi::World::Post: tag {}", tag));
  Send(bytes, dest, tag);
}

std::optional<World::Message> World::Next(int source, double wait_s) {
  const Clock::time_point start = Clock::now();
  Backoff backoff;
  MPI_Status st;
  for (;;) {
    if (Probe(source < 0 ? MPI_ANY_SOURCE : source, MPI_ANY_TAG, &st)) {
      Message m{st.MPI_SOURCE, st.MPI_TAG, Receive(st)};
      if (m.tag >= kUserTag) return m;
      if (!root() && m.tag == kStop) {
        Send("", 0, kBye);
        finished_ = true;
        throw Stopped(Reader(m.bytes).Get<int32_t>());
      }
      continue;
    }
    if (SecondsSince(start) >= wait_s) return std::nullopt;
    backoff.Sleep();
  }
}

std::vector<std::string> World::Gather(const std::string& bytes) {
  if (!root()) {
    Send(bytes, 0, kReady);
    return {};
  }
  std::vector<std::string> all(static_cast<size_t>(size_));
  all[0] = bytes;
  const Clock::time_point start = Clock::now();
  Backoff backoff;
  MPI_Status st;
  for (int r = 1; r < size_; ++r) {
    while (!Probe(r, kReady, &st)) {
      if (SecondsSince(start) > 600) {
        Abort(fmt::format("mpi: rank {} did not load the robot within 600 s; aborting the job", r));
      }
      backoff.Sleep();
    }
    all[static_cast<size_t>(r)] = Receive(st);
  }
  return all;
}

int World::Finish(int status) {
  if (finished_) throw std::logic_error("mpi::World::Finish called twice");
  finished_ = true;
  if (!root()) {
    Backoff backoff;
    MPI_Status st;
    for (;;) {
      // One probe for any message: a second probe could be the one that sees the stop.
      if (Probe(0, MPI_ANY_TAG, &st)) {
        const std::string word = Receive(st);
        // Anything else rank 0 still sent (work for a batch nobody waits for) is dropped.
        if (st.MPI_TAG != kStop) continue;
        const auto s = Reader(word).Get<int32_t>();
        Send("", 0, kBye);
        return s;
      }
      backoff.Sleep();
    }
  }
  Writer w;
  w.Put<int32_t>(status);
  for (int r = 1; r < size_; ++r) Send(w.bytes(), r, kStop);
  // Each rank answers once its threads are done; what it sent before is read and dropped.
  std::vector<bool> bye(static_cast<size_t>(size_), false);
  int left = size_ - 1;
  const Clock::time_point start = Clock::now();
  Backoff backoff;
  MPI_Status st;
  while (left > 0) {
    if (Probe(MPI_ANY_SOURCE, MPI_ANY_TAG, &st)) {
      Receive(st);
      if (st.MPI_TAG == kBye && !bye[static_cast<size_t>(st.MPI_SOURCE)]) {
        bye[static_cast<size_t>(st.MPI_SOURCE)] = true;
        --left;
      }
      backoff.Reset();
      continue;
    }
    if (SecondsSince(start) > kFinishS) {
      for (int r = 1; r < size_; ++r) {
        if (!bye[static_cast<size_t>(r)]) {
          Abort(fmt::format("mpi: rank {} did not finish within {:g} s; aborting the job", r,
                            kFinishS));
        }
      }
    }
    backoff.Sleep();
  }
  return status;
}

struct Evaluator::Impl {
  World& world;
  Settings settings;
  evogait::Evaluator local_evaluator;
  std::unique_ptr<Threads> local;  // null: rank 0 does not evaluate
  std::function<bool()> interrupt;
  Outbox outbox;  // work on its way
  uint64_t batch = 0;
  double eval_s = 0;  // an evaluation's wall time on one thread, from the last batch
  // Per rank (index 0 unused): threads it reported, genomes it asked for and has not been
  // given, genomes it holds, when it was last heard from.
  std::vector<int> threads, wants, held;
  std::vector<Clock::time_point> heard;

  Impl(World& w, Task task, uint64_t seed, const Settings& s)
      : world(w),
        settings(s),
        local_evaluator(std::move(task), s.work_on_root ? s.workers : 1, seed),
        threads(static_cast<size_t>(w.size()), 0),
        wants(static_cast<size_t>(w.size()), 0),
        held(static_cast<size_t>(w.size()), 0),
        heard(static_cast<size_t>(w.size()), Clock::now()) {
    if (s.work_on_root) {
      local = std::make_unique<Threads>(local_evaluator);
      const int cores = AllowedCores();
      if (cores > 0 && local->size() > cores) {
        std::cerr << CoresWarning(0, local->size(), cores) << std::endl;
      }
    }
  }

  void SendWork(int r, const std::vector<Genome>& genomes, int64_t generation, int64_t first_index,
                const std::vector<size_t>& items) {
    const Clock::time_point t0 = Clock::now();
    Writer w;
    w.Put<uint64_t>(batch);
    w.Put<int64_t>(generation);
    w.Put<uint32_t>(static_cast<uint32_t>(items.size()));
    for (size_t i : items) {
      w.Put<int64_t>(first_index + static_cast<int64_t>(i));
      w.PutDoubles(genomes[i]);
    }
    world.bytes_sent_ += static_cast<int64_t>(w.bytes().size());
    outbox.Post(std::move(w.bytes()), r, kWork);
    world.message_s_ += SecondsSince(t0);
  }

  // Threads evaluating over every rank, as far as the ranks have said.
  int AllThreads() const {
    int all = local ? local->size() : 0;
    for (int r = 1; r < world.size(); ++r) all += threads[static_cast<size_t>(r)];
    return all;
  }

  // How long rank 0 may sleep between looks at the network. While the batch still has genomes
  // to hand out, every rank holds one waiting beside its threads, so a result read late stalls
  // nobody: a tenth of an evaluation is safe. At the batch's end each answer is awaited.
  microseconds Patience(bool ending) const {
    if (ending || eval_s <= 0) return microseconds(500);
    const auto tenth = microseconds(static_cast<int64_t>(eval_s * 1e5));
    return std::clamp(tenth, microseconds(500), microseconds(5000));
  }

  std::vector<Evaluation> Evaluate(const std::vector<Genome>& genomes, int64_t generation,
                                   int64_t first_index) {
    ++batch;
    if (local) local->DropBefore(batch);
    const size_t n = genomes.size();
    const Clock::time_point started = Clock::now();
    std::vector<Evaluation> results(n);
    std::vector<bool> have(n, false);
    size_t next = 0, received = 0;
    // Who holds each genome (0: rank 0's threads), in the order handed out, and which were
    // handed out twice (see below).
    std::vector<int> owner(n, -1);
    std::vector<bool> twice(n, false);
    std::vector<size_t> order;
    order.reserve(n);
    auto take = [&](int rank, Done& d) {
      // A finished batch's answer: a genome that was handed out twice, or a batch abandoned by
      // an interrupt.
      if (d.batch != batch) return;
      if (!d.ok) {
        if (d.error == "interrupted") throw EpisodeInterrupted();
        throw std::runtime_error(rank == 0 ? d.error : fmt::format("rank {}: {}", rank, d.error));
      }
      const size_t i = static_cast<size_t>(d.index - first_index);
      if (i >= n || (have[i] && !twice[i])) {
        throw std::runtime_error("mpi: an evaluation came back twice");
      }
      if (have[i]) return;  // the other copy was first; both are the same, bit for bit
      results[i] = std::move(d.evaluation);
      have[i] = true;
      ++received;
    };
    // Once every genome is out, a thread left idle takes a copy of the genome handed out last
    // that is still out elsewhere (most likely waiting behind another one there): whichever
    // copy finishes first counts, and as an evaluation depends only on (seed, generation,
    // index) the two are the same. The batch's end then waits for no queue.
    auto copy_for = [&](int rank) -> std::optional<size_t> {
      for (auto it = order.rbegin(); it != order.rend(); ++it) {
        if (!have[*it] && !twice[*it] && owner[*it] != rank) return *it;
      }
      return std::nullopt;
    };
    Backoff backoff;
    std::vector<Done> done;
    while (received < n) {
      bool progress = false;
      MPI_Status st;
      while (Probe(MPI_ANY_SOURCE, kUpdate, &st)) {
        const Timed timed(world.message_s_);
        progress = true;
        const int r = st.MPI_SOURCE;
        const std::string bytes = Receive(st);
        world.bytes_received_ += static_cast<int64_t>(bytes.size());
        heard[static_cast<size_t>(r)] = Clock::now();
        Reader in(bytes);
        world.remote_message_s_[static_cast<size_t>(r)] = in.Get<double>();
        const auto cores = in.Get<int32_t>();
        const auto rank_threads = in.Get<int32_t>();
        if (threads[static_cast<size_t>(r)] == 0 && cores > 0 && rank_threads > cores) {
          std::cerr << CoresWarning(r, rank_threads, cores) << std::endl;
        }
        threads[static_cast<size_t>(r)] = rank_threads;
        wants[static_cast<size_t>(r)] += in.Get<int32_t>();
        const auto count = in.Get<uint32_t>();
        for (uint32_t k = 0; k < count; ++k) {
          Done d;
          d.batch = in.Get<uint64_t>();
          d.index = in.Get<int64_t>();
          d.ok = in.Get<uint8_t>() != 0;
          const std::string payload = in.GetString();
          if (d.ok) {
            d.evaluation = internal::DecodeEvaluation(payload);
          } else {
            d.error = payload;
          }
          --held[static_cast<size_t>(r)];
          take(r, d);
        }
      }
      // Hand out what is left: at most two genomes a message, and one genome beyond a rank's
      // threads (waiting there while its threads finish) only while the batch has more left
      // than there are threads to run it, so that no rank sits idle at the batch's end while
      // another still holds a queue.
      const int all_threads = AllThreads();
      auto may_take = [&](int held_now, int own_threads) {
        return held_now < own_threads ||
               (held_now == own_threads && static_cast<int>(n - next) > all_threads);
      };
      auto hand = [&](int rank) {
        owner[next] = rank;
        order.push_back(next);
        return next++;
      };
      for (int r = 1; r < world.size(); ++r) {
        const size_t ru = static_cast<size_t>(r);
        std::vector<size_t> items;
        while (items.size() < 2 && wants[ru] > 0 && next < n && may_take(held[ru], threads[ru])) {
          items.push_back(hand(r));
          --wants[ru];
          ++held[ru];
        }
        if (next == n && items.empty() && wants[ru] > 0 && held[ru] < threads[ru]) {
          if (const std::optional<size_t> i = copy_for(r)) {
            twice[*i] = true;
            items.push_back(*i);
            --wants[ru];
            ++held[ru];
          }
        }
        if (!items.empty()) {
          if (held[ru] == static_cast<int>(items.size())) heard[ru] = Clock::now();
          SendWork(r, genomes, generation, first_index, items);
          progress = true;
        }
      }
      if (local) {
        while (next < n && may_take(local->held(), local->size())) {
          const size_t i = hand(0);
          local->Push({batch, generation, first_index + static_cast<int64_t>(i), genomes[i]});
          progress = true;
        }
        if (next == n && local->held() < local->size()) {
          if (const std::optional<size_t> i = copy_for(0)) {
            twice[*i] = true;
            local->Push({batch, generation, first_index + static_cast<int64_t>(*i), genomes[*i]});
            progress = true;
          }
        }
      }
      if (progress) backoff.Reset();
      done.clear();
      outbox.Progress();
      const microseconds patience = Patience(static_cast<int>(n - next) <= all_threads);
      if (local) {
        local->Collect(&done, progress ? microseconds(0) : backoff.Next(patience));
      } else if (!progress) {
        std::this_thread::sleep_for(backoff.Next(patience));
      }
      for (Done& d : done) take(0, d);
      if (interrupt && interrupt()) throw EpisodeInterrupted();
      for (int r = 1; r < world.size(); ++r) {
        const size_t ru = static_cast<size_t>(r);
        if (held[ru] > 0 && SecondsSince(heard[ru]) > settings.timeout_s) {
          world.Abort(fmt::format(
              "mpi: rank {} sent nothing for {:g} s while evaluating generation {} "
              "(--mpi-timeout): aborting the job; evogait resume continues the run from its "
              "last complete generation",
              r, settings.timeout_s, generation));
        }
      }
    }
    if (n > 0) eval_s = SecondsSince(started) * AllThreads() / static_cast<double>(n);
    return results;
  }
};

Evaluator::Evaluator(World& world, Task task, uint64_t seed, const Settings& settings) {
  CheckSettings(settings);
  if (!world.root()) throw std::invalid_argument("mpi::Evaluator runs on rank 0");
  if (world.size() == 1 && !settings.work_on_root) {
    throw std::invalid_argument(
        "--mpi-no-work-on-root: with one rank nobody would evaluate; start more ranks");
  }
  impl_ = std::make_unique<Impl>(world, std::move(task), seed, settings);
  total_workers_ = impl_->local ? impl_->local->size() : 0;
}

Evaluator::~Evaluator() = default;

std::vector<Evaluation> Evaluator::Evaluate(const std::vector<Genome>& genomes, int64_t generation,
                                            int64_t first_index) {
  if (first_index < 0) {
    throw std::invalid_argument(fmt::format("first_index must be >= 0, got {}", first_index));
  }
  return impl_->Evaluate(genomes, generation, first_index);
}

void Evaluator::set_interrupt(const std::function<bool()>& interrupt) {
  impl_->interrupt = interrupt;
  if (impl_->local) impl_->local->set_interrupt(interrupt);
}

int Serve(World& world, const Task& task, uint64_t seed, const Settings& settings) {
  CheckSettings(settings);
  if (world.root()) throw std::invalid_argument("mpi::Serve runs on the ranks other than 0");
  evogait::Evaluator evaluator(task, settings.workers, seed);
  std::atomic<bool> stopping{false};
  Threads threads(evaluator);
  threads.set_interrupt([&stopping] { return stopping.load(); });
  const int n_threads = threads.size();
  // Enough to keep every thread busy and one genome waiting, so that a thread finishing finds
  // its next one here rather than after a round trip.
  double message_s = 0;
  Outbox outbox;
  outbox.Post(EncodeUpdate(n_threads, n_threads + 1, {}, 0), 0, kUpdate);
  Clock::time_point last_sent = Clock::now();
  Backoff backoff;
  std::vector<Done> done;
  MPI_Status st;
  for (;;) {
    bool progress = false;
    while (Probe(0, MPI_ANY_TAG, &st)) {
      const std::string bytes = Receive(st);
      if (st.MPI_TAG == kStop) {
        const int status = Reader(bytes).Get<int32_t>();
        stopping = true;  // the running episodes end at their next step
        outbox.Drain();
        Send("", 0, kBye);
        world.finished_ = true;
        return status;
      }
      if (st.MPI_TAG != kWork) continue;
      const Timed timed(message_s);
      progress = true;
      Reader in(bytes);
      const auto batch = in.Get<uint64_t>();
      threads.DropBefore(batch);
      const auto generation = in.Get<int64_t>();
      const auto count = in.Get<uint32_t>();
      for (uint32_t k = 0; k < count; ++k) {
        Job job;
        job.batch = batch;
        job.generation = generation;
        job.index = in.Get<int64_t>();
        job.genome = in.GetDoubles();
        threads.Push(std::move(job));
      }
    }
    if (progress) backoff.Reset();
    outbox.Progress();
    done.clear();
    // With every thread busy and one genome waiting, nothing is due from rank 0: wait for the
    // threads (they wake this one) and look at the network seldom.
    const bool full = threads.held() > n_threads;
    threads.Collect(&done, progress ? microseconds(0)
                                    : backoff.Next(full ? microseconds(20000) : microseconds(500)));
    const bool heartbeat = threads.held() > 0 && SecondsSince(last_sent) > 1.0;
    if (!done.empty() || heartbeat) {
      const Timed timed(message_s);
      outbox.Post(EncodeUpdate(n_threads, static_cast<int>(done.size()), done, message_s), 0,
                  kUpdate);
      last_sent = Clock::now();
      backoff.Reset();
    }
  }
}

#endif  // EVOGAIT_MPI

}  // namespace evogait::mpi
