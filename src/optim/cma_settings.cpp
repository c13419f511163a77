// The settings of the CMA-ES variants (cmaes, sep-cmaes) and their registry entry: one reader,
// messages under the variant's name. Defaults: Hansen 2016, eq. (48) for lambda and mu; seed 002
// (3.3, after Hansen 2009) for the stop criteria.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "cma_common.hpp"
#include "evogait/optim/cmaes.hpp"

namespace evogait {

CmaesSettings CmaesSettings::FromJson(const SearchSpace& space, const nlohmann::json& settings,
                                      const std::string& optimizer) {
  SettingsReader r(optimizer, settings);
  CmaesSettings s;
  const int n = static_cast<int>(space.dim());
  const int64_t default_lambda =
      4 + static_cast<int64_t>(std::floor(3 * std::log(static_cast<double>(n))));  // eq. (48)
  s.lambda = r.IntAtLeast("lambda", default_lambda, 2);
  s.mu_given = r.Has("mu");
  s.mu = r.IntIn("mu", s.lambda / 2, 1, s.lambda);  // eq. (48)
  double mean_width = 0;
  for (size_t i = 0; i < space.dim(); ++i) mean_width += space[i].hi - space[i].lo;
  mean_width /= n;
  s.sigma0 = r.RealAbove("sigma0", 0.3 * mean_width, 0);
  if (!std::isfinite(s.sigma0)) r.Fail("sigma0", fmt::format("must be finite, got {}", s.sigma0));
  const std::optional<std::vector<double>> mean = r.OptionalRealVector("mean");
  s.mean = mean ? *mean : space.Initial();
  if (s.mean.size() != space.dim()) {
    r.Fail("mean", fmt::format("must have {} values, got {}", space.dim(), s.mean.size()));
  }
  for (size_t i = 0; i < space.dim(); ++i) {
    if (!(s.mean[i] >= space[i].lo && s.mean[i] <= space[i].hi)) {
      r.Fail("mean", fmt::format("must lie in the box, got mean[{}] ({}) = {} outside [{}, {}]", i,
                                 space[i].name, s.mean[i], space[i].lo, space[i].hi));
    }
  }
  const std::optional<std::vector<double>> stds = r.OptionalRealVector("stds");
  if (stds && !stds->empty()) {  // empty: all 1 (what settings() reports for none)
    if (stds->size() != space.dim()) {
      r.Fail("stds", fmt::format("must have {} values, got {}", space.dim(), stds->size()));
    }
    for (size_t i = 0; i < stds->size(); ++i) {
      if (!((*stds)[i] > 0) || !std::isfinite((*stds)[i])) {
        r.Fail("stds",
               fmt::format("must be > 0, got stds[{}] ({}) = {}", i, space[i].name, (*stds)[i]));
      }
    }
    s.stds = *stds;
  }
  s.eval_initial = r.Bool("eval_initial", false);
  s.max_iter =
      r.IntAtLeast("max_iter", std::max<int64_t>(1, 100000 / s.lambda), 1);  // seed 002, 3.3
  s.tol_x = r.RealAtLeast("tol_x", 1e-12 * s.sigma0, 0);
  s.tol_fun = r.RealAtLeast("tol_fun", 1e-12, 0);
  s.condition_cov = r.RealAbove("condition_cov", 1e14, 1);
  s.stagnation = r.Bool("stagnation", true);
  s.equal_fun_vals = r.Bool("equal_fun_vals", true);
  s.good_enough = r.OptionalReal("good_enough");
  s.bounds = r.String("bounds", "reproject", {"reproject", "resample"});
  s.max_resampling = r.IntAtLeast("max_resampling", 100, 0);
  s.restarts = r.String("restarts", "none", {"none", "ipop", "bipop"});
  s.max_restarts = r.IntAtLeast("max_restarts", 9, 0);
  s.ipop_factor = r.RealAbove("ipop_factor", 2.0, 1);
  if (!std::isfinite(s.ipop_factor)) {
    r.Fail("ipop_factor", fmt::format("must be finite, got {}", s.ipop_factor));
  }
  s.noise_handling = r.Bool("noise_handling", false);
  s.reevaluate = r.RealIn("reevaluate", 0.3, 0, 1);
  s.noise_theta = r.RealIn("noise_theta", 0.5, 0, 1);
  s.noise_cum = r.RealIn("noise_cum", 0.3, 0, 1);
  if (s.noise_handling && !(s.reevaluate * static_cast<double>(s.lambda) >= 0.5)) {
    r.Fail("reevaluate", fmt::format("must reevaluate at least one candidate in two generations "
                                     "(lambda {} x {} < 0.5)",
                                     s.lambda, s.reevaluate));
  }
  r.Done();
  return s;
}

nlohmann::json CmaesSettings::ToJson() const {
  nlohmann::json j = {
      {"lambda", lambda},
      {"mu", mu},
      {"sigma0", sigma0},
      {"mean", mean},
      {"stds", stds},
      {"eval_initial", eval_initial},
      {"max_iter", max_iter},
      {"tol_x", tol_x},
      {"tol_fun", tol_fun},
      {"condition_cov", condition_cov},
      {"stagnation", stagnation},
      {"equal_fun_vals", equal_fun_vals},
      {"bounds", bounds},
      {"max_resampling", max_resampling},
      {"good_enough", good_enough ? nlohmann::json(*good_enough) : nlohmann::json(nullptr)},
      {"restarts", restarts},
      {"max_restarts", max_restarts},
      {"ipop_factor", ipop_factor}};
  // Written only when on, so that the settings of runs without it stay as they were.
  if (noise_handling) {
    j["noise_handling"] = true;
    j["reevaluate"] = reevaluate;
    j["noise_theta"] = noise_theta;
    j["noise_cum"] = noise_cum;
  }
  return j;
}

namespace cma {

OptimizerInfo VariantInfo(const std::string& name, std::string summary, VariantFactory make) {
  OptimizerInfo info;
  info.name = name;
  info.summary = std::move(summary);
  info.make = [name, make](const SearchSpace& space, uint64_t seed,
                           const nlohmann::json& settings) {
    return make(space, seed, CmaesSettings::FromJson(space, settings, name));
  };
  // Gaits want a small first step: seed 002 found a large sigma0 led to chaotic runs and
  // crawlers, and its best runs used 0.10 of the box. The start genome (the robot's designed gait,
  // or --init-from's best) is worth evaluating as it is (pycma's eval_initial_x).
  info.traits.learn_defaults = {{"sigma0", 0.1}, {"eval_initial", true}};
  info.traits.population_setting = "lambda";
  return info;
}

}  // namespace cma

}  // namespace evogait
