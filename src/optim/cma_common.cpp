// What cmaes and sep-cmaes share: the strategy parameters of Hansen 2016 ("The CMA Evolution
// Strategy: A Tutorial", arXiv:1604.00772, Appendix A), sampling into the box and its repair
// (seed 002, 3.2; Hansen 2011, "Injecting external solutions into CMA-ES"), recombination,
// cumulative step-size adaptation and the evolution path, seed 002's stop criteria (3.3, after
// Hansen 2009) and IPOP/BIPOP restarts (Hansen 2009, "Benchmarking a BI-population CMA-ES on
// the BBOB-2009 function testbed"). The covariance model (cma::Covariance) is the variant's.
// docs/papers.md says how we read the papers.
#include "cma_common.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <functional>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "evogait/core/stats.hpp"
#include "evogait/optim/cmaes.hpp"

namespace evogait {
namespace cma {

Covariance::~Covariance() = default;

Params MakeParams(int n, int64_t lambda, int64_t mu, double rate_factor) {
  Params p;
  const double dn = n;
  // Eq. (49); another mu than floor(lambda/2) gets ln(mu + 1/2), so that exactly the mu best
  // have positive weights.
  const double base = mu == lambda / 2 ? std::log((lambda + 1) / 2.0) : std::log(mu + 0.5);
  std::vector<double> wp(static_cast<size_t>(lambda));
  for (int64_t i = 0; i < lambda; ++i) wp[i] = base - std::log(static_cast<double>(i + 1));
  double pos = 0, pos2 = 0, neg = 0, neg2 = 0;
  for (int64_t i = 0; i < lambda; ++i) {
    if (i < mu) {
      pos += wp[i];
      pos2 += wp[i] * wp[i];
    } else {
      neg += -wp[i];
      neg2 += wp[i] * wp[i];
    }
  }
  p.mueff = pos * pos / pos2;                                // mu_eff, below eq. (49)
  const double mueff_neg = neg2 > 0 ? neg * neg / neg2 : 0;  // mu_eff^-
  const double alpha_cov = 2;
  p.c1 = rate_factor * (alpha_cov / ((dn + 1.3) * (dn + 1.3) + p.mueff));  // eq. (57)
  const double cmu = alpha_cov * (p.mueff - 2 + 1 / p.mueff) /
                     ((dn + 2) * (dn + 2) + alpha_cov * p.mueff / 2);  // eq. (58)
  p.cmu = std::min(1 - p.c1, rate_factor * cmu);
  const double inf = std::numeric_limits<double>::infinity();
  const double alpha_mu = p.cmu > 0 ? 1 + p.c1 / p.cmu : inf;                       // eq. (50)
  const double alpha_mueff = 1 + 2 * mueff_neg / (p.mueff + 2);                     // eq. (51)
  const double alpha_posdef = p.cmu > 0 ? (1 - p.c1 - p.cmu) / (dn * p.cmu) : inf;  // eq. (52)
  const double alpha_neg = std::min({alpha_mu, alpha_mueff, alpha_posdef});
  p.w.resize(wp.size());
  p.wsum = 0;
  for (size_t i = 0; i < wp.size(); ++i) {
    p.w[i] = wp[i] >= 0 ? wp[i] / pos : alpha_neg * wp[i] / neg;  // eq. (53)
    p.wsum += p.w[i];
  }
  p.cm = 1;                                                                      // eq. (54)
  p.cs = (p.mueff + 2) / (dn + p.mueff + 5);                                     // eq. (55)
  p.ds = 1 + 2 * std::max(0.0, std::sqrt((p.mueff - 1) / (dn + 1)) - 1) + p.cs;  // eq. (55)
  p.cc = (4 + p.mueff / dn) / (dn + 4 + 2 * p.mueff / dn);                       // eq. (56)
  p.chin = std::sqrt(dn) * (1 - 1 / (4 * dn) + 1 / (21 * dn * dn));  // E||N(0,I)||, after (44)
  return p;
}

nlohmann::json VecJson(const Eigen::VectorXd& v) {
  return std::vector<double>(v.data(), v.data() + v.size());
}

Eigen::VectorXd JsonVec(const nlohmann::json& state, int n, const char* key,
                        const std::string& owner) {
  const std::vector<double> v = state.at(key).get<std::vector<double>>();
  if (static_cast<int>(v.size()) != n) {
    throw std::invalid_argument(
        fmt::format("{}: state '{}' has {} values, expected {}", owner, key, v.size(), n));
  }
  return Eigen::Map<const Eigen::VectorXd>(v.data(), n);
}

}  // namespace cma

namespace {

constexpr int64_t kStagnationMax = 20000;  // Hansen 2009: at most 20000 iterations of history

template <typename T>
nlohmann::json DequeJson(const std::deque<T>& d) {
  return std::vector<T>(d.begin(), d.end());
}

template <typename T>
std::deque<T> JsonDeque(const nlohmann::json& j, const char* key) {
  const std::vector<T> v = j.at(key).get<std::vector<T>>();
  return std::deque<T>(v.begin(), v.end());
}

}  // namespace

struct CmaEvolutionStrategy::Impl {
  // Fixed by the space.
  int n = 0;
  Eigen::VectorXd lo, hi, scale;  // scale: width_i / mean width, sqrt of diag(C) at a start

  // The current run's strategy.
  int64_t lambda = 0, mu = 0;
  cma::Params p;
  Eigen::VectorXd mean, ps, pc;
  double sigma = 0;
  std::unique_ptr<cma::Covariance> cov;
  std::vector<Genome> samples;  // the last Ask()'s samples before projection
  bool with_initial = false;    // the last Ask() put the initial mean first (eval_initial)
  // Uncertainty handling (Hansen et al. 2009): the last Ask()'s reevaluations (copies of its
  // first samples, at its end) and the cumulated rank-change measure s-bar.
  int64_t reevaluations = 0;
  double noise_s = 0;
  int64_t run_generation = 0, run_evaluations = 0;

  // Histories of the stop criteria, for the current run.
  std::deque<double> fun_hist, stag_best, stag_median;
  std::deque<int> equal_hist;
  double last_best = -std::numeric_limits<double>::infinity();
  std::vector<std::string> fired;  // criteria of the last generation that end the whole run

  // Restarts (Hansen 2009).
  int64_t restarts = 0, large_restarts = 0;
  bool small_regime = false;
  int64_t small_budget = 0, large_budget = 0, last_large_budget = 0;
  int64_t run_max_iter = 0;  // > 0: the small-regime run's own limit

  // A fresh run: the initial distribution with this lambda and sigma.
  void StartRun(const CmaesSettings& s, const Eigen::VectorXd& m, int64_t new_lambda,
                double new_sigma) {
    lambda = new_lambda;
    if (s.mu_given) {
      mu = std::clamp<int64_t>(s.mu * lambda / s.lambda, 1, lambda);
    } else {
      mu = lambda / 2;
    }
    p = cov->MakeParams(n, lambda, mu);
    mean = m;
    sigma = new_sigma;
    ps = Eigen::VectorXd::Zero(n);
    pc = Eigen::VectorXd::Zero(n);
    cov->Reset(scale);
    run_generation = run_evaluations = 0;
    fun_hist.clear();
    stag_best.clear();
    stag_median.clear();
    equal_hist.clear();
    run_max_iter = 0;
  }

  // The ranked generation's histories (seed 002 3.3, Hansen 2009), sorted best first.
  void PushHistories(const std::vector<double>& sorted) {
    last_best = sorted.front();
    fun_hist.push_back(sorted.front());
    const size_t fun_len = static_cast<size_t>(10 + (30 * n + lambda - 1) / lambda);
    while (fun_hist.size() > fun_len) fun_hist.pop_front();
    stag_best.push_back(sorted.front());
    stag_median.push_back(Median(sorted));
    const size_t stag_len = static_cast<size_t>(StagnationLength());
    while (stag_best.size() > stag_len) stag_best.pop_front();
    while (stag_median.size() > stag_len) stag_median.pop_front();
    const int64_t kth = std::min<int64_t>(
        lambda, std::max<int64_t>(2, 1 + static_cast<int64_t>(std::floor(0.1 + lambda / 4.0))));
    equal_hist.push_back(sorted.front() == sorted[kth - 1] ? 1 : 0);
    while (static_cast<int>(equal_hist.size()) > n) equal_hist.pop_front();
  }

  // The criteria that end this run (seed 002 3.3, Hansen 2009), after the update.
  std::vector<std::string> RunCriteria(const CmaesSettings& s,
                                       const std::vector<double>& sorted) const {
    std::vector<std::string> out;
    const double rs = sigma;
    bool tolx = true;
    for (int i = 0; i < n && tolx; ++i) {
      tolx = rs * std::abs(pc[i]) < s.tol_x && rs * std::sqrt(cov->Variance(i)) < s.tol_x;
    }
    if (tolx) out.push_back("TolX");
    const int64_t fun_len = 10 + (30 * n + lambda - 1) / lambda;
    if (static_cast<int64_t>(fun_hist.size()) >= fun_len) {
      const auto [lo_it, hi_it] = std::minmax_element(fun_hist.begin(), fun_hist.end());
      if (*hi_it - *lo_it < s.tol_fun && sorted.front() - sorted.back() < s.tol_fun) {
        out.push_back("TolFun");
      }
    }
    if (s.equal_fun_vals && run_generation >= n) {
      const int64_t count = std::accumulate(equal_hist.begin(), equal_hist.end(), int64_t{0});
      if (3 * count > n) out.push_back("EqualFunVals");
    }
    if (s.stagnation && static_cast<int64_t>(stag_best.size()) >= StagnationLength()) {
      auto oldest = [](const std::deque<double>& h) {
        return Median(std::vector<double>(h.begin(), h.begin() + 20));
      };
      auto newest = [](const std::deque<double>& h) {
        return Median(std::vector<double>(h.end() - 20, h.end()));
      };
      if (newest(stag_best) <= oldest(stag_best) && newest(stag_median) <= oldest(stag_median)) {
        out.push_back("Stagnation");
      }
    }
    if (cov->Condition() > s.condition_cov) out.push_back("ConditionCov");
    const int axis = static_cast<int>(run_generation % n);
    const double axis_length = cov->AxisLength(axis);
    bool no_axis = true;
    for (int j = 0; j < n && no_axis; ++j) {
      no_axis = mean[j] + 0.1 * rs * axis_length * cov->AxisCoordinate(j, axis) == mean[j];
    }
    if (no_axis) out.push_back("NoEffectAxis");
    for (int j = 0; j < n; ++j) {
      if (mean[j] + 0.2 * rs * std::sqrt(cov->Variance(j)) == mean[j]) {
        out.push_back("NoEffectCoord");
        break;
      }
    }
    return out;
  }

  int64_t StagnationLength() const {
    const double len = std::ceil(0.2 * static_cast<double>(run_generation) + 120 +
                                 30.0 * n / static_cast<double>(lambda));
    return std::min<int64_t>(kStagnationMax, static_cast<int64_t>(len));
  }

  // A blank state of the same space and covariance model, for DoRestore() to fill.
  std::unique_ptr<Impl> Blank() const {
    auto blank = std::make_unique<Impl>();
    blank->n = n;
    blank->lo = lo;
    blank->hi = hi;
    blank->scale = scale;
    blank->cov = cov->Clone();
    return blank;
  }

  void Restart(const CmaesSettings& settings, Rng& rng);
};

CmaEvolutionStrategy::CmaEvolutionStrategy(std::string name, const SearchSpace& space,
                                           uint64_t seed, CmaesSettings settings,
                                           std::unique_ptr<cma::Covariance> covariance)
    : Optimizer(std::move(name), space, seed), settings_(std::move(settings)), impl_(new Impl) {
  Impl& s = *impl_;
  s.n = static_cast<int>(space.dim());
  s.cov = std::move(covariance);
  s.lo = Eigen::Map<const Eigen::VectorXd>(space.Lower().data(), s.n);
  s.hi = Eigen::Map<const Eigen::VectorXd>(space.Upper().data(), s.n);
  // C starts as diag((width_i / mean width)^2): sigma0 is in the units of a parameter of mean
  // width, and every parameter starts with a spread proportional to its range.
  s.scale = Eigen::VectorXd::Ones(s.n);
  const Eigen::VectorXd width = s.hi - s.lo;
  if (width.maxCoeff() != width.minCoeff()) s.scale = width / width.mean();
  if (!settings_.stds.empty()) {
    s.scale = s.scale.cwiseProduct(Eigen::Map<const Eigen::VectorXd>(settings_.stds.data(), s.n));
  }
  s.StartRun(settings_, Eigen::Map<const Eigen::VectorXd>(settings_.mean.data(), s.n),
             settings_.lambda, settings_.sigma0);
}

CmaEvolutionStrategy::~CmaEvolutionStrategy() = default;

std::vector<Genome> CmaEvolutionStrategy::DoAsk() {
  Impl& s = *impl_;
  // eval_initial (pycma's eval_initial_x): the very first generation starts with the initial
  // mean; no normals are drawn for it.
  s.with_initial = settings_.eval_initial && generation() == 0;
  std::vector<Genome> out(static_cast<size_t>(s.lambda));
  Eigen::VectorXd z(s.n), x(s.n);
  s.samples.clear();
  const int64_t redraws = settings_.bounds == "resample" ? settings_.max_resampling : 0;
  for (Genome& g : out) {
    Genome sample;
    for (int64_t draw = 0; draw <= redraws; ++draw) {
      for (int i = 0; i < s.n; ++i) z[i] = rng().Normal();  // eq. (38)
      s.cov->Sample(z, x);                                  // eq. (39): y = C^1/2 z
      x = s.mean + s.sigma * x;                             // eq. (40)
      sample.assign(x.data(), x.data() + s.n);
      if (space().Contains(sample)) break;  // "resample": redraw until feasible
    }
    g = space().Project(sample);  // seed 002, 3.2
    s.samples.push_back(std::move(sample));
  }
  // Hansen et al. 2009: lambda_reev = floor(r lambda), one more with the fractional part's
  // probability; the first samples are as random as any.
  s.reevaluations = 0;
  if (settings_.noise_handling) {
    const double want = settings_.reevaluate * static_cast<double>(s.lambda);
    s.reevaluations = static_cast<int64_t>(std::floor(want));
    if (rng().Uniform() < want - std::floor(want)) ++s.reevaluations;
    s.reevaluations = std::min(s.reevaluations, s.lambda);
    for (int64_t k = 0; k < s.reevaluations; ++k) out.push_back(out[k]);
  }
  if (s.with_initial) {
    const Genome m(s.mean.data(), s.mean.data() + s.n);
    out.insert(out.begin(), space().Project(m));
  }
  return out;
}

namespace {

// Hansen et al. 2009, eqs. (2)-(4): the rank-change measure s of one generation from the
// lambda values and the reevaluations of its first ones (maximized: rank 1 is the best). Each
// reevaluated candidate's rank change |Delta_i| against its partner, corrected by the change
// chance alone would give (the theta/2 percentile of the distances to every other rank).
double RankChange(const std::vector<double>& first, const std::vector<double>& again,
                  double theta) {
  const size_t lambda = first.size(), reev = again.size(), all = lambda + reev;
  std::vector<double> values(first);
  values.insert(values.end(), again.begin(), again.end());
  std::vector<size_t> order(all);
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return values[a] > values[b]; });
  std::vector<double> rank(all);
  for (size_t k = 0; k < all; ++k) rank[order[k]] = static_cast<double>(k + 1);
  // Delta_lim(R): the theta/2 quantile of |j - R|, j = 1 .. all - 1 (the partner left out).
  auto limit = [&](double r) {
    std::vector<double> d;
    for (size_t j = 1; j < all; ++j) d.push_back(std::abs(static_cast<double>(j) - r));
    return Quantile(d, theta / 2);
  };
  double sum = 0;
  for (size_t i = 0; i < reev; ++i) {
    const double a = rank[i], b = rank[lambda + i];
    const double sign = a > b ? 1.0 : a < b ? -1.0 : 0.0;
    const double delta = a - b - sign;  // eq. (2)
    sum += 2 * std::abs(delta) - limit(a - (a > b ? 1 : 0)) - limit(b - (b > a ? 1 : 0));
  }
  return reev > 0 ? sum / static_cast<double>(reev) : 0.0;
}

}  // namespace

void CmaEvolutionStrategy::DoTell(const std::vector<Genome>& all_genomes,
                                  const std::vector<double>& all_fitness, const GeneScores&) {
  Impl& s = *impl_;
  // The evaluated initial mean (eval_initial) is not a sample of the distribution: it is
  // reported (the base class keeps the best) but left out of the update, as in pycma.
  const size_t skip = s.with_initial ? 1 : 0;
  s.with_initial = false;
  const size_t reev = static_cast<size_t>(s.reevaluations);
  s.reevaluations = 0;
  const std::vector<Genome> genomes(all_genomes.begin() + skip, all_genomes.end() - reev);
  std::vector<double> fitness(all_fitness.begin() + skip, all_fitness.end() - reev);
  bool noisy = false;
  if (settings_.noise_handling) {
    const std::vector<double> again(all_fitness.end() - reev, all_fitness.end());
    // eq. (5): s-bar <- (1 - c_s) s-bar + c_s s; the update ranks the reevaluated candidates
    // by the mean of their two values.
    s.noise_s = (1 - settings_.noise_cum) * s.noise_s +
                settings_.noise_cum * RankChange(fitness, again, settings_.noise_theta);
    for (size_t i = 0; i < reev; ++i) fitness[i] = 0.5 * (fitness[i] + again[i]);
    noisy = s.noise_s > 0;
  }
  const int n = s.n;
  const cma::Params& p = s.p;
  const int64_t lambda = static_cast<int64_t>(genomes.size());
  std::vector<size_t> order(genomes.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return fitness[a] > fitness[b]; });
  std::vector<double> sorted(order.size());
  // y_{i:lambda} = (x_{i:lambda} - m) / sigma, best first: y of the evaluated (projected) points
  // for the mean and the paths, so that the mean stays in the box; yc of the samples, true
  // samples of N(0, C), for the covariance.
  Eigen::MatrixXd y(n, lambda), yc(n, lambda);
  for (int64_t k = 0; k < lambda; ++k) {
    sorted[k] = fitness[order[k]];
    const Genome& g = genomes[order[k]];
    const Genome& raw = s.samples[order[k]];
    bool repaired = false;
    for (int i = 0; i < n; ++i) {
      y(i, k) = (g[i] - s.mean[i]) / s.sigma;
      yc(i, k) = (raw[i] - s.mean[i]) / s.sigma;
      repaired = repaired || g[i] != raw[i];
    }
    if (repaired) {  // Hansen 2011: ||C^-1/2 y|| <= sqrt(n) + 2n / (n + 2) for a repaired point
      const double cy = std::sqrt(static_cast<double>(n)) + 2.0 * n / (n + 2);
      const double len = s.cov->Whiten(y.col(k)).norm();
      if (len > cy) y.col(k) *= cy / len;
    }
  }

  // Selection and recombination, eqs. (41), (42).
  Eigen::VectorXd yw = Eigen::VectorXd::Zero(n);
  for (int64_t k = 0; k < s.mu; ++k) yw += p.w[k] * y.col(k);
  s.mean += p.cm * s.sigma * yw;

  // Step-size control, eqs. (43), (44).
  s.ps = (1 - p.cs) * s.ps + std::sqrt(p.cs * (2 - p.cs) * p.mueff) * s.cov->Whiten(yw);
  const double ps_norm = s.ps.norm();
  s.sigma *= std::exp(p.cs / p.ds * (ps_norm / p.chin - 1));

  // Covariance matrix adaptation, eqs. (45)-(47); h_sigma and delta(h_sigma) as after (45), with
  // the exponent 2(g + 1) for the (g + 1)-th update.
  const double g1 = static_cast<double>(s.run_generation + 1);
  const bool hs =
      ps_norm / std::sqrt(1 - std::pow(1 - p.cs, 2 * g1)) < (1.4 + 2.0 / (n + 1)) * p.chin;
  s.pc = (1 - p.cc) * s.pc;
  if (hs) s.pc += std::sqrt(p.cc * (2 - p.cc) * p.mueff) * yw;
  Eigen::VectorXd wo(lambda);  // eq. (46): negative weights scaled by n / ||C^-1/2 y||^2
  for (int64_t k = 0; k < lambda; ++k) {
    if (p.w[k] >= 0) {
      wo[k] = p.w[k];
    } else {
      const double q = s.cov->Whiten(yc.col(k)).squaredNorm();
      wo[k] = q > 0 ? p.w[k] * n / q : 0.0;
    }
  }
  // Hansen et al. 2009, Section IV: while noise dominates the ranking, sigma grows by alpha =
  // 1 + 2 / (n + 10), so that the steps outgrow the noise.
  if (noisy) s.sigma *= 1 + 2.0 / (n + 10);
  ++s.run_generation;
  s.run_evaluations += lambda;
  s.cov->Update(p, s.pc, yc, wo, hs ? 0.0 : p.cc * (2 - p.cc), s.run_evaluations);

  s.PushHistories(sorted);
  s.fired = s.RunCriteria(settings_, sorted);
  const bool run_limit = s.run_max_iter > 0 && s.run_generation >= s.run_max_iter;
  if ((s.fired.empty() && !run_limit) || settings_.restarts == "none") return;
  // Success ends everything: no restart once GoodEnough or FitnessTarget holds.
  if (settings_.good_enough && s.last_best > *settings_.good_enough) return;
  if (target() && has_best() && Best().fitness >= *target()) return;
  s.Restart(settings_, rng());
}

// A new run after the last one stopped (Hansen 2009): the mean uniform in the box, the paths
// zero, C as at the start; IPOP doubles lambda (ipop_factor), BIPOP alternates with small runs.
void CmaEvolutionStrategy::Impl::Restart(const CmaesSettings& settings, Rng& rng) {
  const Eigen::VectorXd width = hi - lo;
  auto uniform_mean = [&] {
    Eigen::VectorXd m(n);
    for (int i = 0; i < n; ++i) m[i] = lo[i] + width[i] * rng.Uniform();
    return m;
  };
  auto large_lambda = [&](int64_t k) {
    return static_cast<int64_t>(
        std::floor(static_cast<double>(settings.lambda) * std::pow(settings.ipop_factor, k)));
  };
  if (settings.restarts == "ipop") {
    if (restarts >= settings.max_restarts) return;
    ++restarts;
    const Eigen::VectorXd m = uniform_mean();
    StartRun(settings, m, large_lambda(restarts), settings.sigma0);
    fired.clear();
    return;
  }
  // BIPOP: the first run counts for neither budget; a small run when the small regime has used
  // fewer evaluations than the large one.
  int64_t small_used = small_budget, large_used = large_budget, last_large = last_large_budget;
  if (small_regime) {
    small_used += run_evaluations;
  } else if (restarts > 0) {
    large_used += run_evaluations;
    last_large = run_evaluations;
  }
  const bool small = small_used < large_used;
  if (!small && large_restarts >= settings.max_restarts) return;
  small_budget = small_used;
  large_budget = large_used;
  last_large_budget = last_large;
  ++restarts;
  const Eigen::VectorXd m = uniform_mean();
  if (small) {
    // lambda_s = floor(lambda0 (lambda_l / (2 lambda0))^(U^2)), sigma = sigma0 10^(-2U'), for
    // at most half the evaluations of the last large run.
    const double lambda0 = static_cast<double>(settings.lambda);
    const double lambda_l = static_cast<double>(large_lambda(large_restarts + 1));
    const double u = rng.Uniform();
    const double u_sigma = rng.Uniform();
    const int64_t lambda_s = std::max<int64_t>(
        2, static_cast<int64_t>(std::floor(lambda0 * std::pow(0.5 * lambda_l / lambda0, u * u))));
    StartRun(settings, m, lambda_s, settings.sigma0 * std::pow(10.0, -2 * u_sigma));
    run_max_iter = std::max<int64_t>(1, last_large / 2 / lambda_s);
    small_regime = true;
  } else {
    ++large_restarts;
    StartRun(settings, m, large_lambda(large_restarts), settings.sigma0);
    small_regime = false;
  }
  fired.clear();
}

std::vector<std::string> CmaEvolutionStrategy::DoStop() const {
  std::vector<std::string> out = impl_->fired;
  if (generation() >= settings_.max_iter) out.push_back("MaxIter");
  if (settings_.good_enough && impl_->last_best > *settings_.good_enough) {
    out.push_back("GoodEnough");
  }
  return out;
}

Stats CmaEvolutionStrategy::DoStats() const {
  const Impl& s = *impl_;
  Stats out = {{"sigma", s.sigma},
               {"lambda", static_cast<double>(s.lambda)},
               {"mu", static_cast<double>(s.mu)},
               {"condition", s.cov->Condition()},
               {"axis_ratio", std::sqrt(s.cov->Condition())},
               {"restarts", static_cast<double>(s.restarts)}};
  if (settings_.noise_handling) out["noise_s"] = s.noise_s;
  // pycma's plot(): the principal axis lengths sqrt(eig(C)) largest first, and the standard
  // deviation sigma * sqrt(C_jj) of every coordinate in the space's units.
  const int n = static_cast<int>(space().dim());
  std::vector<double> axes(n);
  for (int i = 0; i < n; ++i) axes[i] = s.cov->AxisLength(i);
  std::sort(axes.begin(), axes.end(), std::greater<>());
  const int width = n >= 100 ? 3 : 2;
  for (int i = 0; i < n; ++i) out[fmt::format("axis_length_{:0{}}", i + 1, width)] = axes[i];
  for (int j = 0; j < n; ++j) {
    out["sd_" + space()[j].name] = s.sigma * std::sqrt(s.cov->Variance(j));
  }
  return out;
}

nlohmann::json CmaEvolutionStrategy::DoSettings() const { return settings_.ToJson(); }

nlohmann::json CmaEvolutionStrategy::DoState() const {
  const Impl& s = *impl_;
  nlohmann::json j = {{"lambda", s.lambda},
                      {"mu", s.mu},
                      {"mean", cma::VecJson(s.mean)},
                      {"sigma", s.sigma},
                      {"p_sigma", cma::VecJson(s.ps)},
                      {"p_c", cma::VecJson(s.pc)},
                      {"run_generation", s.run_generation},
                      {"run_evaluations", s.run_evaluations},
                      {"fun_hist", DequeJson(s.fun_hist)},
                      {"stag_best", DequeJson(s.stag_best)},
                      {"stag_median", DequeJson(s.stag_median)},
                      {"equal_hist", DequeJson(s.equal_hist)},
                      {"last_best", FiniteOrNull(s.last_best)},
                      {"fired", s.fired},
                      {"restarts", s.restarts},
                      {"large_restarts", s.large_restarts},
                      {"small_regime", s.small_regime},
                      {"small_budget", s.small_budget},
                      {"large_budget", s.large_budget},
                      {"last_large_budget", s.last_large_budget},
                      {"run_max_iter", s.run_max_iter},
                      {"samples", s.samples},
                      {"with_initial", s.with_initial}};
  if (settings_.noise_handling) {
    j["reevaluations"] = s.reevaluations;
    j["noise_s"] = s.noise_s;
  }
  s.cov->ToJson(j);
  return j;
}

void CmaEvolutionStrategy::DoRestore(const nlohmann::json& j) {
  std::unique_ptr<Impl> next = impl_->Blank();
  Impl& s = *next;
  const int n = s.n;
  try {
    s.lambda = j.at("lambda").get<int64_t>();
    s.mu = j.at("mu").get<int64_t>();
    if (s.lambda < 2 || s.mu < 1 || s.mu > s.lambda) {
      throw std::invalid_argument(
          fmt::format("{}: state has lambda {} and mu {}", name(), s.lambda, s.mu));
    }
    s.p = s.cov->MakeParams(n, s.lambda, s.mu);
    s.mean = cma::JsonVec(j, n, "mean", name());
    s.sigma = j.at("sigma").get<double>();
    s.cov->Restore(j, n, name());
    s.ps = cma::JsonVec(j, n, "p_sigma", name());
    s.pc = cma::JsonVec(j, n, "p_c", name());
    s.run_generation = j.at("run_generation").get<int64_t>();
    s.run_evaluations = j.at("run_evaluations").get<int64_t>();
    s.fun_hist = JsonDeque<double>(j, "fun_hist");
    s.stag_best = JsonDeque<double>(j, "stag_best");
    s.stag_median = JsonDeque<double>(j, "stag_median");
    s.equal_hist = JsonDeque<int>(j, "equal_hist");
    s.last_best = FromFiniteOrNull(j.at("last_best"), -std::numeric_limits<double>::infinity());
    s.fired = j.at("fired").get<std::vector<std::string>>();
    s.restarts = j.at("restarts").get<int64_t>();
    s.large_restarts = j.at("large_restarts").get<int64_t>();
    s.small_regime = j.at("small_regime").get<bool>();
    s.small_budget = j.at("small_budget").get<int64_t>();
    s.large_budget = j.at("large_budget").get<int64_t>();
    s.last_large_budget = j.at("last_large_budget").get<int64_t>();
    s.run_max_iter = j.at("run_max_iter").get<int64_t>();
    s.samples = j.at("samples").get<std::vector<Genome>>();
    // Absent in states recorded before eval_initial existed.
    s.with_initial = j.value("with_initial", false);
    s.reevaluations = j.value("reevaluations", int64_t{0});
    s.noise_s = j.value("noise_s", 0.0);
    if (s.reevaluations < 0 || s.reevaluations > s.lambda) {
      throw std::invalid_argument(fmt::format("{}: state has {} reevaluations for lambda {}",
                                              name(), s.reevaluations, s.lambda));
    }
    for (const Genome& g : s.samples) {
      if (static_cast<int>(g.size()) != n) {
        throw std::invalid_argument(
            fmt::format("{}: state sample has {} values, expected {}", name(), g.size(), n));
      }
    }
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(fmt::format("{}: bad state: {}", name(), e.what()));
  }
  impl_ = std::move(next);
}

}  // namespace evogait
