// Seed 000's micro-segmented GA (μsGA): section 4, Figs. 6, 11 and 12.
//
// How we read the paper (it is vague, and its tables disagree: Table 2 gives 21 generations,
// Table 4 an average of 280.3 for the same algorithm):
// - The cycle is the micro-GA of Fig. 6 (see micro_ga.cpp): 12 individuals, the best copied
//   into the next population, an inner cycle until nominal convergence (bitwise diversity
//   under "convergence"), then general convergence: the best kept, the other 11 random.
// - Segments are the genes of the bit-coded space (seed 000: four bytes). "One random
//   crossover and one random mutation of a bit for each segment": every child gets, in each
//   segment, one cut strictly inside the segment between two selected parents (head from one,
//   tail from the other; Fig. 12) and one random bit flip (Fig. 11). Selection is binary
//   tournament.
// - "The best individual is formed from the bytes with the best fitness": when the task gives
//   per-gene scores (seed 000's eq. (1) scores byte j by -|255 - c(i, j)|), parents are
//   chosen segment by segment on that segment's score, the best version of each segment ever
//   seen is kept, and Best() is their assembly, with fitness the sum of its segments' scores
//   (the additive reading of eq. (1): r = sum over j). The assembly becomes the elite of the
//   next population and is asked once for a true evaluation; Best() keeps the assembled
//   score, which equals the evaluated fitness whenever the task's fitness is that sum.
// - Without gene scores, the same per-segment operators run with whole-individual selection
//   and the best individual is the elite, as in the plain micro-GA.
// - Generations are Ask/Tell cycles; an Ask has 11 newcomers (12 with the assembled elite).
#include "evogait/optim/musga.hpp"

#include <fmt/format.h>

#include <numeric>
#include <stdexcept>

#include "bits_ops.hpp"
#include "evogait/optim/registry.hpp"

namespace evogait {

namespace {
constexpr const char* kName = "musga";
}  // namespace

MusgaSettings MusgaSettings::FromJson(const nlohmann::json& settings) {
  SettingsReader r(kName, settings);
  MusgaSettings s;
  s.population = bits::ReadCount(r, "population", s.population, 2);
  s.crossover_rate = r.RealIn("crossover_rate", s.crossover_rate, 0, 1);
  s.mutations = bits::ReadCount(r, "mutations", s.mutations, 0, 64);
  s.convergence = r.RealIn("convergence", s.convergence, 0, 1);
  s.tournament = bits::ReadCount(r, "tournament", s.tournament, 1);
  s.bits = bits::ReadBits(r);
  r.Done();
  return s;
}

nlohmann::json MusgaSettings::ToJson() const {
  return {{"population", population}, {"crossover_rate", crossover_rate},
          {"mutations", mutations},   {"convergence", convergence},
          {"tournament", tournament}, {"bits", bits}};
}

Musga::Musga(const SearchSpace& space, uint64_t seed, MusgaSettings settings)
    : Optimizer(kName, space, seed),
      settings_(settings),
      bit_space_(bits::BitSpace(space, settings.bits)),
      codec_(bit_space_),
      archive_(codec_.genes()),
      archive_scores_(codec_.genes(), 0.0) {}

bool Musga::ArchiveComplete() const {
  return std::all_of(archive_.begin(), archive_.end(), [](const auto& a) { return !a.empty(); });
}

std::vector<uint8_t> Musga::Breed(bool by_segment) {
  const std::vector<bits::Range> segments = bits::GeneRanges(codec_);
  std::vector<uint8_t> child(codec_.total_bits());
  size_t p1 = 0, p2 = 0;
  if (!by_segment) {  // whole-individual selection: one pair of parents for the child
    p1 = bits::Tournament(rng(), pop_.fitness, settings_.tournament);
    p2 = bits::Tournament(rng(), pop_.fitness, settings_.tournament);
  }
  std::vector<double> column(pop_.strings.size());
  for (size_t s = 0; s < segments.size(); ++s) {
    const bits::Range r = segments[s];
    if (by_segment) {  // each segment chosen on its own score
      for (size_t i = 0; i < pop_.strings.size(); ++i) column[i] = scores_[i][s];
      p1 = bits::Tournament(rng(), column, settings_.tournament);
      p2 = bits::Tournament(rng(), column, settings_.tournament);
    }
    size_t head = p1, tail = p2;
    std::copy(pop_.strings[head].begin() + r.begin, pop_.strings[head].begin() + r.end,
              child.begin() + r.begin);
    if (rng().Bernoulli(settings_.crossover_rate) && r.size() >= 2) {
      // seed 000, Fig. 12: one cut inside the segment; which parent gives the head is random.
      if (rng().Next() >> 63) std::swap(head, tail);
      const size_t cut = r.begin + 1 + rng().Below(r.size() - 1);
      std::copy(pop_.strings[head].begin() + r.begin, pop_.strings[head].begin() + cut,
                child.begin() + r.begin);
      std::copy(pop_.strings[tail].begin() + cut, pop_.strings[tail].begin() + r.end,
                child.begin() + cut);
    }
    bits::FlipDistinct(rng(), child, r, settings_.mutations);  // seed 000, Fig. 11
  }
  return child;
}

std::vector<Genome> Musga::DoAsk() {
  const size_t n = static_cast<size_t>(settings_.population);
  const size_t length = codec_.total_bits();
  pop_.pending.clear();
  pending_has_elite_ = false;
  if (pop_.strings.empty()) {
    for (size_t i = 0; i < n; ++i) pop_.pending.push_back(bits::Random(rng(), length));
  } else {
    if (elite_unevaluated_) {
      pop_.pending.push_back(pop_.strings[0]);
      pending_has_elite_ = true;
    }
    const bool by_segment =
        std::all_of(scores_.begin(), scores_.end(), [](const auto& s) { return !s.empty(); });
    for (size_t i = 1; i < n; ++i) {
      // General convergence (Fig. 6): random newcomers; otherwise the inner cycle's children.
      pop_.pending.push_back(pop_.restart ? bits::Random(rng(), length) : Breed(by_segment));
    }
    pop_.restart = false;
  }
  std::vector<Genome> genomes;
  for (const auto& s : pop_.pending) genomes.push_back(bits::Decode(space(), codec_, s));
  return genomes;
}

void Musga::DoTell(const std::vector<Genome>&, const std::vector<double>& fitness,
                   const GeneScores& gene_scores) {
  const std::vector<bits::Range> segments = bits::GeneRanges(codec_);
  // The next population: the kept elite (when it was not asked again), then all told.
  std::vector<std::vector<uint8_t>> next;
  std::vector<double> next_fitness;
  std::vector<std::vector<double>> next_scores;
  if (!pop_.strings.empty() && !pending_has_elite_) {
    next.push_back(pop_.strings[0]);
    next_fitness.push_back(pop_.fitness[0]);
    next_scores.push_back(scores_[0]);
  }
  for (size_t i = 0; i < pop_.pending.size(); ++i) {
    next.push_back(std::move(pop_.pending[i]));
    next_fitness.push_back(fitness[i]);
    next_scores.push_back(gene_scores.empty() ? std::vector<double>{} : gene_scores[i]);
    // The archive of best segments ("the best individual is formed from the bytes with the
    // best fitness", section 4). Ties keep the segment found first.
    if (gene_scores.empty()) continue;
    for (size_t s = 0; s < segments.size(); ++s) {
      if (archive_[s].empty() || gene_scores[i][s] > archive_scores_[s]) {
        archive_[s].assign(next.back().begin() + segments[s].begin,
                           next.back().begin() + segments[s].end);
        archive_scores_[s] = gene_scores[i][s];
      }
    }
  }
  pop_.strings = std::move(next);
  pop_.fitness = std::move(next_fitness);
  scores_ = std::move(next_scores);
  pop_.pending.clear();
  pending_has_elite_ = false;
  elite_unevaluated_ = false;

  size_t elite = bits::BestIndex(pop_.fitness);
  if (ArchiveComplete()) {
    std::vector<uint8_t> assembled;
    for (const auto& a : archive_) assembled.insert(assembled.end(), a.begin(), a.end());
    const double score = std::accumulate(archive_scores_.begin(), archive_scores_.end(), 0.0);
    elite = pop_.strings.size();
    for (size_t i = 0; i < pop_.strings.size(); ++i) {
      if (pop_.strings[i] == assembled) {
        elite = i;
        break;
      }
    }
    if (elite == pop_.strings.size()) {
      // Not evaluated yet: it replaces the worst individual (the last one on ties) and is
      // asked next time. Its scores are known already: they are the archive's.
      elite = 0;
      for (size_t i = 1; i < pop_.fitness.size(); ++i) {
        if (pop_.fitness[i] <= pop_.fitness[elite]) elite = i;
      }
      pop_.strings[elite] = assembled;
      pop_.fitness[elite] = score;
      scores_[elite] = archive_scores_;
      elite_unevaluated_ = true;
    }
    set_best(Individual{bits::Decode(space(), codec_, assembled), score});
  }
  std::swap(pop_.strings[0], pop_.strings[elite]);
  std::swap(pop_.fitness[0], pop_.fitness[elite]);
  std::swap(scores_[0], scores_[elite]);

  pop_.Converge(0, settings_.convergence);  // nominal convergence (Fig. 6)
}

Stats Musga::DoStats() const {
  Stats out = pop_.stats();
  // The archive's best score of each segment so far (section 4): which genes still hold the
  // assembled best back.
  for (size_t s = 0; s < archive_.size(); ++s) {
    if (!archive_[s].empty()) out[fmt::format("segment_best_{:02}", s + 1)] = archive_scores_[s];
  }
  return out;
}

nlohmann::json Musga::DoState() const {
  nlohmann::json scores = nlohmann::json::array();
  for (const auto& s : scores_) scores.push_back(s);
  nlohmann::json archive = nlohmann::json::array();
  for (size_t s = 0; s < archive_.size(); ++s) {
    archive.push_back(archive_[s].empty() ? nlohmann::json(nullptr)
                                          : nlohmann::json{{"bits", bits::ToText(archive_[s])},
                                                           {"score", archive_scores_[s]}});
  }
  nlohmann::json state = {{"scores", scores},
                          {"elite_unevaluated", elite_unevaluated_},
                          {"pending_has_elite", pending_has_elite_},
                          {"archive", archive}};
  pop_.ToJson(state);
  return state;
}

void Musga::DoRestore(const nlohmann::json& state) {
  MicroPopulation pop;
  pop.Restore(state, codec_.total_bits(), kName);
  auto scores = state.at("scores").get<std::vector<std::vector<double>>>();
  const nlohmann::json& archive = state.at("archive");
  if (scores.size() != pop.strings.size() || archive.size() != codec_.genes()) {
    throw std::invalid_argument(fmt::format("{}: inconsistent state", kName));
  }
  std::vector<std::vector<uint8_t>> archive_bits(codec_.genes());
  std::vector<double> archive_scores(codec_.genes(), 0.0);
  for (size_t s = 0; s < archive.size(); ++s) {
    if (archive[s].is_null()) continue;
    archive_bits[s] = bits::FromText(archive[s].at("bits").get<std::string>(),
                                     static_cast<size_t>(codec_.bits(s)), kName);
    archive_scores[s] = archive[s].at("score").get<double>();
  }
  const bool elite_unevaluated = state.at("elite_unevaluated").get<bool>();
  const bool pending_has_elite = state.at("pending_has_elite").get<bool>();
  pop_ = std::move(pop);
  scores_ = std::move(scores);
  elite_unevaluated_ = elite_unevaluated;
  pending_has_elite_ = pending_has_elite;
  archive_ = std::move(archive_bits);
  archive_scores_ = std::move(archive_scores);
}

OptimizerInfo MusgaInfo() {
  return {"musga", "seed 000's micro-segmented GA: byte segments, per-segment operators",
          FactoryOf<Musga, MusgaSettings>(), BitStringTraits()};
}

}  // namespace evogait
