#pragma once

#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "evogait/optim/optimizer.hpp"
#include "evogait/space/space.hpp"

namespace evogait {

// The settings of `cmaes` and `sep-cmaes`, resolved against a search space (defaults filled in).
struct CmaesSettings {
  int64_t lambda = 0;        // offspring per generation; default 4 + floor(3 ln D)
  int64_t mu = 0;            // parents; default floor(lambda / 2)
  bool mu_given = false;     // mu was set explicitly (restarts then scale it with lambda)
  double sigma0 = 0.0;       // initial step size in the space's units; default 0.3 * mean width
  std::vector<double> mean;  // initial mean; default space.Initial()
  // Per-parameter multipliers of sigma0 (pycma's CMA_stds): C starts as diag((stds_i *
  // width_i / mean width)^2). Empty: all 1.
  std::vector<double> stds;
  // Evaluate the initial mean itself, as individual 0 of generation 0 (pycma's eval_initial_x):
  // it counts as an evaluation and can be the best, but does not enter the update.
  bool eval_initial = false;
  int64_t max_iter = 0;  // generations of the whole run; default 100000 / lambda
  double tol_x = 0.0;    // default 1e-12 * sigma0
  double tol_fun = 1e-12;
  double condition_cov = 1e14;
  bool stagnation = true;
  bool equal_fun_vals = true;
  // Box handling: "reproject" projects every sample into the box (seed 002, 3.2); "resample"
  // draws a sample again, up to max_resampling times, until it lies in the box, and projects it
  // only if it still does not (as python cmaes 0.9.1 does).
  std::string bounds = "reproject";   // reproject | resample
  int64_t max_resampling = 100;       // redraws per sample with bounds = "resample"
  std::optional<double> good_enough;  // GoodEnough: best of the last generation exceeds it
  std::string restarts = "none";      // none | ipop | bipop
  int64_t max_restarts = 9;
  double ipop_factor = 2.0;
  // Uncertainty handling (UH-CMA-ES, Hansen et al. 2009): each generation reevaluates a share
  // `reevaluate` of its candidates (each copy meets its own noise: another slot), measures how
  // much the reevaluations change the ranking, and raises sigma while that change exceeds what
  // chance ranks would give (noise dominates the selection). The reevaluated candidates enter
  // the update with the mean of their two values; reevaluations count in the budget.
  bool noise_handling = false;
  double reevaluate = 0.3;   // r_lambda: reevaluations per generation, lambda * r on average
  double noise_theta = 0.5;  // theta: the rank-change limit's percentile, theta / 2
  double noise_cum = 0.3;    // c_s: cumulation of the measure

  // Throws std::invalid_argument with "<optimizer>: setting '<key>' ..." for a bad or unknown
  // key.
  static CmaesSettings FromJson(const SearchSpace& space, const nlohmann::json& settings,
                                const std::string& optimizer = "cmaes");
  nlohmann::json ToJson() const;
};

namespace cma {
class Covariance;  // how a variant stores, samples and adapts C (src/optim/cma_common.hpp)
}  // namespace cma

// What cmaes and sep-cmaes share (Hansen 2016, "The CMA Evolution Strategy: A Tutorial",
// Appendix A): sampling into the box (seed 002, 3.2), weighted recombination, cumulative
// step-size adaptation, the evolution path, seed 002's stop criteria (3.3) and IPOP/BIPOP
// restarts (Hansen 2009). The covariance model is the variant's. Implemented in
// src/optim/cma_common.cpp.
class CmaEvolutionStrategy : public Optimizer {
 public:
  ~CmaEvolutionStrategy() override;

  const CmaesSettings& cmaes_settings() const { return settings_; }

 protected:
  CmaEvolutionStrategy(std::string name, const SearchSpace& space, uint64_t seed,
                       CmaesSettings settings, std::unique_ptr<cma::Covariance> covariance);

 private:
  struct Impl;

  std::vector<Genome> DoAsk() override;
  void DoTell(const std::vector<Genome>& genomes, const std::vector<double>& fitness,
              const GeneScores& gene_scores) override;
  std::vector<std::string> DoStop() const override;
  Stats DoStats() const override;
  nlohmann::json DoSettings() const override;
  nlohmann::json DoState() const override;
  void DoRestore(const nlohmann::json& state) override;

  const CmaesSettings settings_;  // immutable; the evolving state is impl_
  std::unique_ptr<Impl> impl_;
};

// CMA-ES (Hansen 2016, Appendix A) with a full covariance matrix and the active covariance
// update, seed 002's projection into the box and its stop criteria, and optional IPOP/BIPOP
// restarts (Hansen 2009). docs/papers.md says how we read the papers.
class Cmaes final : public CmaEvolutionStrategy {
 public:
  Cmaes(const SearchSpace& space, uint64_t seed, CmaesSettings settings);
};

}  // namespace evogait
