#include "evogait/eval/evaluator.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <stdexcept>
#include <thread>

namespace evogait {

// Persistent workers, each owning one Episode. A batch of jobs is handed out index by index
// through an atomic counter; results land by index, so order never depends on scheduling.
struct Evaluator::Pool {
  Evaluator* owner = nullptr;
  std::vector<std::unique_ptr<Episode>> episodes;  // one per worker; [0] is also the caller's
  std::vector<std::thread> threads;
  std::mutex mutex;
  std::condition_variable start_cv, done_cv;
  bool stopping = false;
  uint64_t batch = 0;  // incremented per batch; workers wait for a new one
  size_t count = 0;
  const std::function<void(Episode&, size_t)>* job = nullptr;
  std::atomic<size_t> next{0};
  int active = 0;
  std::exception_ptr error;

  void Work(Episode& episode) {
    for (size_t i = next.fetch_add(1); i < count; i = next.fetch_add(1)) {
      try {
        (*job)(episode, i);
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

  // Runs job(episode, i) for every i < n on all workers, the calling thread included.
  void ForEach(size_t n, const std::function<void(Episode&, size_t)>& f) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      count = n;
      job = &f;
      next = 0;
      error = nullptr;
      active = static_cast<int>(episodes.size()) - 1;
      ++batch;
    }
    start_cv.notify_all();
    Work(*episodes[0]);
    {
      std::unique_lock<std::mutex> lock(mutex);
      done_cv.wait(lock, [&] { return active == 0; });
      job = nullptr;
    }
    if (error) std::rethrow_exception(error);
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

std::vector<Metrics> Evaluator::Episodes(Episode& episode, const Genome& genome, int64_t generation,
                                         int64_t index, int begin, int end) const {
  const Fitness& fitness = *task_.fitness;
  const Randomization ranges =
      width_ < 1 ? fitness.randomization().Narrowed(width_) : fitness.randomization();
  std::vector<Metrics> runs;
  runs.reserve(end - begin);
  for (int e = begin; e < end; ++e) {
    // The evaluation's own stream: (seed, generation, index, episode); with common random
    // numbers the generation's, one index no candidate has standing for all of them.
    const uint64_t who =
        fitness.randomization().common ? ~uint64_t{0} : static_cast<uint64_t>(index);
    Rng rng =
        Rng::Derive(seed_, {static_cast<uint64_t>(generation), who, static_cast<uint64_t>(e)});
    std::unique_ptr<GaitController> controller = task_.gait->Controller(*task_.robot, genome);
    runs.push_back(episode.Run(*controller, task_.episode, ranges, &rng));
  }
  return runs;
}

Evaluation Evaluator::Scored(std::vector<Metrics> runs) const {
  const Fitness& fitness = *task_.fitness;
  Evaluation out;
  out.episodes = static_cast<int>(runs.size());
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

void Evaluator::set_width(double width) {
  if (!(width >= 0 && width <= 1)) {
    throw std::invalid_argument(fmt::format("width must be in [0, 1], got {}", width));
  }
  width_ = width;
}

int Evaluator::EpisodeCount() const {
  // A curriculum on nominal physics: the M episodes would all be the same one.
  const Fitness& fitness = *task_.fitness;
  if (fitness.curriculum().full_at > 0 && !fitness.randomization().Narrowed(width_).active()) {
    return 1;
  }
  return fitness.episodes();
}

void Evaluator::set_interrupt(const std::function<bool()>& interrupt) {
  for (const std::unique_ptr<Episode>& e : pool_->episodes) e->set_interrupt(interrupt);
}

Evaluation Evaluator::EvaluateOne(const Genome& genome, int64_t generation, int64_t index,
                                  int worker) {
  if (worker < 0 || worker >= workers_) {
    throw std::invalid_argument(fmt::format("worker must be in [0, {}), got {}", workers_, worker));
  }
  Evaluation e =
      Scored(Episodes(*pool_->episodes[worker], genome, generation, index, 0, EpisodeCount()));
  episodes_run_ += e.episodes;
  return e;
}

std::vector<Evaluation> Evaluator::Evaluate(const std::vector<Genome>& genomes, int64_t generation,
                                            int64_t first_index) {
  if (first_index < 0) {
    throw std::invalid_argument(fmt::format("first_index must be >= 0, got {}", first_index));
  }
  const Fitness& fitness = *task_.fitness;
  const int m = EpisodeCount();
  const size_t n = genomes.size();
  const auto index = [&](size_t i) { return first_index + static_cast<int64_t>(i); };
  std::vector<std::vector<Metrics>> runs(n);
  const Race& race = fitness.race();
  const int first = race.episodes > 0 ? std::min(race.episodes, m) : m;
  pool_->ForEach(n, [&](Episode& episode, size_t i) {
    runs[i] = Episodes(episode, genomes[i], generation, index(i), 0, first);
  });
  if (race.episodes > 0 && n > 0) {
    // The race: whoever is among the best `top` so far and has episodes left runs them all,
    // until the best `top` have run every one (Race).
    const size_t top = std::clamp<size_t>(
        static_cast<size_t>(std::ceil(race.top * static_cast<double>(n) - 1e-9)), 1, n);
    std::vector<double> score(n);
    std::vector<size_t> order(n), go;
    for (;;) {
      for (size_t i = 0; i < n; ++i) score[i] = fitness.Score(runs[i]);
      for (size_t i = 0; i < n; ++i) order[i] = i;
      std::stable_sort(order.begin(), order.end(),
                       [&](size_t a, size_t b) { return score[a] > score[b]; });
      go.clear();
      for (size_t k = 0; k < top; ++k) {
        if (static_cast<int>(runs[order[k]].size()) < m) go.push_back(order[k]);
      }
      if (go.empty()) break;
      pool_->ForEach(go.size(), [&](Episode& episode, size_t k) {
        const size_t i = go[k];
        std::vector<Metrics> rest = Episodes(episode, genomes[i], generation, index(i),
                                             static_cast<int>(runs[i].size()), m);
        for (Metrics& r : rest) runs[i].push_back(std::move(r));
      });
    }
  }
  std::vector<Evaluation> results(n);
  for (size_t i = 0; i < n; ++i) {
    results[i] = Scored(std::move(runs[i]));
    episodes_run_ += results[i].episodes;
  }
  return results;
}

}  // namespace evogait
