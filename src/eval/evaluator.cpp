#include "evogait/eval/evaluator.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <thread>

namespace evogait {

// Persistent workers, each owning one Episode. A generation is handed out index by index
// through an atomic counter; results land by index, so order never depends on scheduling.
struct Evaluator::Pool {
  Evaluator* owner = nullptr;
  std::vector<std::unique_ptr<Episode>> episodes;  // one per worker; [0] is also the caller's
  std::vector<std::thread> threads;
  std::mutex mutex;
  std::condition_variable start_cv, done_cv;
  bool stopping = false;
  uint64_t batch = 0;  // incremented per generation; workers wait for a new one
  const std::vector<Genome>* genomes = nullptr;
  std::vector<Evaluation>* results = nullptr;
  int64_t generation = 0;
  int64_t first_index = 0;  // the index of genomes[0] in its generation
  std::atomic<size_t> next{0};
  int active = 0;
  std::exception_ptr error;

  void Work(Episode& episode) {
    for (size_t i = next.fetch_add(1); i < genomes->size(); i = next.fetch_add(1)) {
      try {
        (*results)[i] =
            owner->Run(episode, (*genomes)[i], generation, first_index + static_cast<int64_t>(i));
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!error) error = std::current_exception();
      }
    }
  }

  void Loop(int w) {
    uint64_t seen = 0;
    for (;;) {
      {
        std::unique_lock<std::mutex> lock(mutex);
        start_cv.wait(lock, [&] { return stopping || batch != seen; });
        if (stopping) return;
        seen = batch;
      }
      Work(*episodes[w]);
      std::lock_guard<std::mutex> lock(mutex);
      if (--active == 0) done_cv.notify_all();
    }
  }
};

Evaluator::Evaluator(Task task, int workers, uint64_t seed)
    : task_(std::move(task)), workers_(workers), seed_(seed), pool_(std::make_unique<Pool>()) {
  if (workers < 0)
    throw std::invalid_argument(fmt::format("workers must be >= 0, got {}", workers));
  if (!task_.robot || !task_.gait || !task_.fitness) {
    throw std::invalid_argument("a task needs a robot, a gait and a fitness");
  }
  if (workers_ == 0) workers_ = std::max(1u, std::thread::hardware_concurrency());
  pool_->owner = this;
  for (int w = 0; w < workers_; ++w) {
    pool_->episodes.push_back(std::make_unique<Episode>(task_.robot));
  }
  // Worker 0 is the calling thread; the others wait for generations.
  for (int w = 1; w < workers_; ++w) pool_->threads.emplace_back([this, w] { pool_->Loop(w); });
}

Evaluator::~Evaluator() {
  {
    std::lock_guard<std::mutex> lock(pool_->mutex);
    pool_->stopping = true;
  }
  pool_->start_cv.notify_all();
  for (std::thread& t : pool_->threads) t.join();
}

Evaluation Evaluator::Run(Episode& episode, const Genome& genome, int64_t generation,
                          int64_t index) {
  const Fitness& fitness = *task_.fitness;
  std::unique_ptr<GaitController> controller = task_.gait->Controller(*task_.robot, genome);
  std::vector<Metrics> runs;
  runs.reserve(fitness.episodes());
  for (int e = 0; e < fitness.episodes(); ++e) {
    // The evaluation's own stream: (seed, generation, index, episode); with common random
    // numbers the generation's, one index no candidate has standing for all of them.
    const uint64_t who =
        fitness.randomization().common ? ~uint64_t{0} : static_cast<uint64_t>(index);
    Rng rng =
        Rng::Derive(seed_, {static_cast<uint64_t>(generation), who, static_cast<uint64_t>(e)});
    if (e > 0) controller = task_.gait->Controller(*task_.robot, genome);
    runs.push_back(episode.Run(*controller, task_.episode, fitness.randomization(), &rng));
  }
  Evaluation out;
  out.episodes = fitness.episodes();
  out.fitness = fitness.Score(runs, &out.flags);
  // Report the episode that decided the score: the worst of them (Algorithm 1's f_i).
  size_t worst = 0;
  double worst_score = fitness.ScoreOne(runs[0]);
  for (size_t e = 1; e < runs.size(); ++e) {
    const double s = fitness.ScoreOne(runs[e]);
    if (s < worst_score) {
      worst_score = s;
      worst = e;
    }
  }
  out.metrics = std::move(runs[worst]);
  return out;
}

void Evaluator::set_interrupt(const std::function<bool()>& interrupt) {
  for (const std::unique_ptr<Episode>& e : pool_->episodes) e->set_interrupt(interrupt);
}

Evaluation Evaluator::EvaluateOne(const Genome& genome, int64_t generation, int64_t index,
                                  int worker) {
  if (worker < 0 || worker >= workers_) {
    throw std::invalid_argument(fmt::format("worker must be in [0, {}), got {}", workers_, worker));
  }
  Evaluation e = Run(*pool_->episodes[worker], genome, generation, index);
  episodes_run_ += e.episodes;
  return e;
}

std::vector<Evaluation> Evaluator::Evaluate(const std::vector<Genome>& genomes, int64_t generation,
                                            int64_t first_index) {
  if (first_index < 0) {
    throw std::invalid_argument(fmt::format("first_index must be >= 0, got {}", first_index));
  }
  std::vector<Evaluation> results(genomes.size());
  Pool& p = *pool_;
  {
    std::lock_guard<std::mutex> lock(p.mutex);
    p.genomes = &genomes;
    p.results = &results;
    p.generation = generation;
    p.first_index = first_index;
    p.next = 0;
    p.error = nullptr;
    p.active = workers_ - 1;
    ++p.batch;
  }
  p.start_cv.notify_all();
  p.Work(*p.episodes[0]);
  {
    std::unique_lock<std::mutex> lock(p.mutex);
    p.done_cv.wait(lock, [&] { return p.active == 0; });
    p.genomes = nullptr;
    p.results = nullptr;
  }
  if (p.error) std::rethrow_exception(p.error);
  for (const Evaluation& e : results) episodes_run_ += e.episodes;
  return results;
}

}  // namespace evogait
