#include "evogait/optim/cmaes.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "evogait/core/rng.hpp"
#include "evogait/optim/registry.hpp"
#include "functions.hpp"

namespace evogait {
namespace {

using Fitness = std::function<double(const Genome&, int64_t generation)>;

bool Has(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

std::unique_ptr<Optimizer> Make(const SearchSpace& space, const nlohmann::json& settings,
                                uint64_t seed = 7) {
  return MakeOptimizer("cmaes", space, seed, settings);
}

// One ask/tell cycle; returns the genomes asked.
std::vector<Genome> Step(Optimizer& opt, const Fitness& f) {
  const std::vector<Genome> genomes = opt.Ask();
  std::vector<double> fitness;
  for (const Genome& g : genomes) fitness.push_back(f(g, opt.generation()));
  opt.Tell(genomes, fitness);
  return genomes;
}

// Steps until Stop() fires or max_generations pass.
void RunUntilStop(Optimizer& opt, const Fitness& f, int64_t max_generations) {
  while (opt.generation() < max_generations && opt.Stop().empty()) Step(opt, f);
}

Fitness Minimize(const std::string& name, int dim) {
  bench::TestFunction fn(name, dim);
  return [fn](const Genome& x, int64_t) { return -fn(x); };
}

double Constant(const Genome&, int64_t) { return 1.0; }

Parameter Param(const std::string& name, double lo, double hi, double init,
                Encoding encoding = Encoding::Real()) {
  Parameter p;
  p.name = name;
  p.lo = lo;
  p.hi = hi;
  p.init = init;
  p.encoding = encoding;
  return p;
}

std::string ErrorOf(const SearchSpace& space, const nlohmann::json& settings) {
  try {
    Make(space, settings);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no error";
}

TEST(CmaesTest, ConvergesOnSphere) {
  const SearchSpace space = SearchSpace::Box(5, -5, 5);
  auto opt = Make(space, {{"sigma0", 2.0}, {"mean", {3.0, -2.0, 4.0, 1.0, -3.0}}});
  const Fitness f = Minimize("sphere", 5);
  while (opt->evaluations() < 5000 && !(opt->has_best() && opt->Best().fitness >= -1e-10)) {
    Step(*opt, f);
  }
  EXPECT_GE(opt->Best().fitness, -1e-10);
  EXPECT_LT(opt->evaluations(), 1500);  // about 1000 for this seed
  EXPECT_TRUE(opt->Stop().empty());
}

TEST(CmaesTest, AdaptsCovarianceToEllipsoid) {
  const SearchSpace space = SearchSpace::Box(5, -5, 5);
  auto opt = Make(space, {{"sigma0", 2.0}, {"mean", {3.0, -2.0, 4.0, 1.0, -3.0}}});
  const Fitness f = Minimize("ellipsoid", 5);
  EXPECT_EQ(opt->stats()["condition"], 1.0);
  for (int g = 0; g < 300; ++g) Step(*opt, f);
  // The Hessian's condition is 1e6; C learns its inverse.
  EXPECT_GT(opt->stats()["condition"], 1e5);
  EXPECT_GE(opt->Best().fitness, -1e-8);
}

TEST(CmaesTest, DefaultSettings) {
  const SearchSpace space = SearchSpace::Box(10, -5, 5);
  const nlohmann::json s = Make(space, {})->settings();
  EXPECT_EQ(s["lambda"], 10);  // 4 + floor(3 ln 10)
  EXPECT_EQ(s["mu"], 5);
  EXPECT_DOUBLE_EQ(s["sigma0"].get<double>(), 3.0);  // 0.3 * width
  EXPECT_EQ(s["mean"], nlohmann::json(space.Initial()));
  EXPECT_EQ(s["max_iter"], 10000);  // 100000 / lambda
  EXPECT_DOUBLE_EQ(s["tol_x"].get<double>(), 3e-12);
  EXPECT_EQ(s["tol_fun"], 1e-12);
  EXPECT_EQ(s["condition_cov"], 1e14);
  EXPECT_EQ(s["stagnation"], true);
  EXPECT_EQ(s["equal_fun_vals"], true);
  EXPECT_EQ(s["bounds"], "reproject");
  EXPECT_EQ(s["max_resampling"], 100);
  EXPECT_TRUE(s["good_enough"].is_null());
  EXPECT_EQ(s["restarts"], "none");
  EXPECT_EQ(s["max_restarts"], 9);
  EXPECT_EQ(s["ipop_factor"], 2.0);
  EXPECT_EQ(s["stds"], nlohmann::json::array());
  EXPECT_EQ(s["eval_initial"], false);
  EXPECT_EQ(Make(space, {{"lambda", 20}})->settings()["max_iter"], 5000);
}

TEST(CmaesTest, SettingsValidationMessages) {
  const SearchSpace space = SearchSpace::Box(3, -5, 5);
  EXPECT_EQ(ErrorOf(space, {{"sigma0", -1}}), "cmaes: setting 'sigma0' must be > 0, got -1");
  EXPECT_EQ(ErrorOf(space, {{"lambda", 1}}), "cmaes: setting 'lambda' must be >= 2, got 1");
  EXPECT_EQ(ErrorOf(space, {{"lambda", 6}, {"mu", 7}}),
            "cmaes: setting 'mu' must be in [1, 6], got 7");
  EXPECT_EQ(ErrorOf(space, {{"mu", 0}}), "cmaes: setting 'mu' must be in [1, 7], got 0");
  EXPECT_EQ(ErrorOf(space, {{"mean", {1.0, 2.0}}}),
            "cmaes: setting 'mean' must have 3 values, got 2");
  EXPECT_EQ(ErrorOf(space, {{"mean", {1.0, 6.0, 0.0}}}),
            "cmaes: setting 'mean' must lie in the box, got mean[1] (x1) = 6 outside [-5, 5]");
  EXPECT_EQ(ErrorOf(space, {{"max_iter", 0}}), "cmaes: setting 'max_iter' must be >= 1, got 0");
  EXPECT_EQ(ErrorOf(space, {{"tol_fun", -1}}), "cmaes: setting 'tol_fun' must be >= 0, got -1");
  EXPECT_EQ(ErrorOf(space, {{"condition_cov", 1}}),
            "cmaes: setting 'condition_cov' must be > 1, got 1");
  EXPECT_EQ(ErrorOf(space, {{"ipop_factor", 1}}),
            "cmaes: setting 'ipop_factor' must be > 1, got 1");
  EXPECT_EQ(ErrorOf(space, {{"max_restarts", -1}}),
            "cmaes: setting 'max_restarts' must be >= 0, got -1");
  EXPECT_EQ(ErrorOf(space, {{"restarts", "lpop"}}),
            "cmaes: setting 'restarts' must be one of none, ipop, bipop, got 'lpop'");
  EXPECT_EQ(ErrorOf(space, {{"bounds", "clip"}}),
            "cmaes: setting 'bounds' must be one of reproject, resample, got 'clip'");
  EXPECT_EQ(ErrorOf(space, {{"max_resampling", -1}}),
            "cmaes: setting 'max_resampling' must be >= 0, got -1");
  EXPECT_EQ(ErrorOf(space, {{"stagnation", 1}}),
            "cmaes: setting 'stagnation' must be true or false, got 1");
  EXPECT_NE(ErrorOf(space, {{"sigma", 1}}).find("cmaes: unknown setting 'sigma'"),
            std::string::npos);
}

TEST(CmaesTest, MaxIterCountsGenerations) {
  auto opt = Make(SearchSpace::Box(4, -5, 5), {{"max_iter", 3}});
  const Fitness f = Minimize("sphere", 4);
  Step(*opt, f);
  Step(*opt, f);
  EXPECT_TRUE(opt->Stop().empty());
  Step(*opt, f);
  EXPECT_EQ(opt->Stop(), std::vector<std::string>{"MaxIter"});
}

TEST(CmaesTest, TolFunOnConstantFunction) {
  auto opt = Make(SearchSpace::Box(2, -5, 5), {{"equal_fun_vals", false}});
  RunUntilStop(*opt, Constant, 1000);
  EXPECT_EQ(opt->Stop(), std::vector<std::string>{"TolFun"});
  EXPECT_EQ(opt->generation(), 10 + 10);  // 10 + ceil(30 * 2 / 6)
}

TEST(CmaesTest, EqualFunValsOnPlateau) {
  auto opt = Make(SearchSpace::Box(4, -5, 5), {});
  // A plateau with a small step: best and k-th best tie in most generations.
  const Fitness plateau = [](const Genome& x, int64_t) { return x[0] > 4.5 ? 1.0 : 0.0; };
  RunUntilStop(*opt, plateau, 1000);
  EXPECT_TRUE(Has(opt->Stop(), "EqualFunVals"));
  EXPECT_GE(opt->generation(), 4);  // needs n generations of history
  EXPECT_LT(opt->generation(), 20);
}

TEST(CmaesTest, ConditionCovFires) {
  auto opt = Make(SearchSpace::Box(4, -5, 5), {{"condition_cov", 2.0}});
  RunUntilStop(*opt, Minimize("ellipsoid", 4), 1000);
  EXPECT_EQ(opt->Stop(), std::vector<std::string>{"ConditionCov"});
  EXPECT_GT(opt->stats()["condition"], 2.0);
}

TEST(CmaesTest, TolXFires) {
  auto opt = Make(SearchSpace::Box(4, -5, 5), {{"tol_x", 1e-4}});
  RunUntilStop(*opt, Minimize("sphere", 4), 1000);
  EXPECT_EQ(opt->Stop(), std::vector<std::string>{"TolX"});
  EXPECT_GT(opt->Best().fitness, -1e-6);
}

TEST(CmaesTest, StagnationFires) {
  // Fitness that worsens every generation, with distinct pseudo-random values within one, so
  // that no other criterion fires.
  auto opt = Make(SearchSpace::Box(2, -100, 100), {{"sigma0", 1.0}});
  const Fitness worse = [](const Genome& x, int64_t g) {
    const double h = std::sin(x[0] * 12.9898 + x[1] * 78.233) * 43758.5453;
    return -static_cast<double>(g) + 1e-3 * (h - std::floor(h));
  };
  RunUntilStop(*opt, worse, 1000);
  EXPECT_EQ(opt->Stop(), std::vector<std::string>{"Stagnation"});
  // The histories are full once t >= ceil(0.2 t + 120 + 30 * 2 / 6), at t = 163.
  EXPECT_EQ(opt->generation(), 163);
  auto off = Make(SearchSpace::Box(2, -100, 100), {{"sigma0", 1.0}, {"stagnation", false}});
  RunUntilStop(*off, worse, 300);
  EXPECT_TRUE(off->Stop().empty());
}

TEST(CmaesTest, NoEffectCriteriaFire) {
  // Around 1e15, adding 0.2 sigma (sigma0 = 0.3) changes nothing in double precision.
  const SearchSpace space(
      {Param("a", 1e15, 1e15 + 1, 1e15 + 0.5), Param("b", 1e15, 1e15 + 1, 1e15)});
  auto opt = Make(space, {});
  Step(*opt, Constant);
  const std::vector<std::string> stop = opt->Stop();
  EXPECT_TRUE(Has(stop, "NoEffectCoord"));
  EXPECT_TRUE(Has(stop, "NoEffectAxis"));
}

TEST(CmaesTest, GoodEnoughLooksAtTheLastGeneration) {
  auto opt = Make(SearchSpace::Box(3, -5, 5), {{"good_enough", -0.5}, {"mean", {4, 4, 4}}});
  const Fitness f = Minimize("sphere", 3);
  RunUntilStop(*opt, f, 1000);
  EXPECT_EQ(opt->Stop(), std::vector<std::string>{"GoodEnough"});
  EXPECT_GT(opt->Best().fitness, -0.5);
  // A later generation that is worse than the threshold clears it.
  Step(*opt, [](const Genome&, int64_t) { return -10.0; });
  EXPECT_TRUE(opt->Stop().empty());
}

TEST(CmaesTest, ProjectionKeepsSamplesInBoundsWithOptimumOutside) {
  const SearchSpace space = SearchSpace::Box(4, -1, 1);
  auto opt = Make(space, {{"sigma0", 1.0}});
  const Fitness far = [](const Genome& x, int64_t) {
    double f = 0;
    for (size_t i = 0; i < x.size(); ++i)
      f += (x[i] - 10.0 * (i % 2 ? -1 : 1)) * (x[i] - 10.0 * (i % 2 ? -1 : 1));
    return -f;
  };
  for (int g = 0; g < 150; ++g) {
    for (const Genome& x : Step(*opt, far)) ASSERT_TRUE(space.Contains(x));
  }
  const Genome& best = opt->Best().genome;
  for (size_t i = 0; i < best.size(); ++i) EXPECT_EQ(best[i], i % 2 ? -1.0 : 1.0);
  EXPECT_TRUE(std::isfinite(opt->stats()["sigma"]));
  const nlohmann::json mean = opt->State()["impl"]["mean"];
  for (const auto& m : mean) EXPECT_TRUE(m.get<double>() >= -1 && m.get<double>() <= 1);
}

// Points of the first generation with a coordinate exactly on a bound of [-1, 1].
int OnBound(const std::vector<Genome>& genomes) {
  int count = 0;
  for (const Genome& x : genomes) {
    count += std::any_of(x.begin(), x.end(), [](double v) { return std::abs(v) == 1.0; });
  }
  return count;
}

TEST(CmaesTest, ResampleEvaluatesUnmodifiedSamplesInTheBox) {
  // sigma0 = 1 on [-1, 1]^4: about 4 in 5 samples leave the box.
  const SearchSpace space = SearchSpace::Box(4, -1, 1);
  const nlohmann::json settings = {{"sigma0", 1.0}, {"lambda", 50}};
  nlohmann::json resample = settings;
  resample["bounds"] = "resample";
  auto a = Make(space, resample);
  const std::vector<Genome> asked = a->Ask();
  EXPECT_EQ(OnBound(asked), 0);  // redrawn, not clipped
  for (const Genome& x : asked) EXPECT_TRUE(space.Contains(x));
  // The evaluated points are the samples themselves.
  EXPECT_EQ(a->State()["impl"]["samples"], nlohmann::json(asked));
  EXPECT_GT(OnBound(Make(space, settings)->Ask()), 10);  // reproject clips

  // max_resampling = 0 is reprojection, bit for bit.
  resample["max_resampling"] = 0;
  EXPECT_EQ(Make(space, resample)->Ask(), Make(space, settings)->Ask());
}

TEST(CmaesTest, ResampleKeepsSamplesInBoundsWithOptimumOutside) {
  // The optimum lies outside the box, beyond a corner. Redrawing keeps the points inside; the
  // mean moves to the corner while sigma shrinks (the feasible samples are its near side), so
  // the corner is approached, not necessarily hit.
  const SearchSpace space = SearchSpace::Box(4, -1, 1);
  auto opt = Make(space, {{"sigma0", 1.0}, {"bounds", "resample"}, {"max_resampling", 5}});
  const Fitness far = [](const Genome& x, int64_t) {
    double f = 0;
    for (size_t i = 0; i < x.size(); ++i)
      f += (x[i] - 10.0 * (i % 2 ? -1 : 1)) * (x[i] - 10.0 * (i % 2 ? -1 : 1));
    return -f;
  };
  for (int g = 0; g < 150; ++g) {
    for (const Genome& x : Step(*opt, far)) ASSERT_TRUE(space.Contains(x));
  }
  const Genome& best = opt->Best().genome;
  for (size_t i = 0; i < best.size(); ++i) EXPECT_NEAR(best[i], i % 2 ? -1.0 : 1.0, 1e-3);
  EXPECT_TRUE(std::isfinite(opt->stats()["sigma"]));
}

TEST(CmaesTest, IpopRestartDoublesLambda) {
  auto opt = Make(SearchSpace::Box(3, -5, 5), {{"restarts", "ipop"}, {"max_restarts", 2}});
  EXPECT_EQ(opt->stats()["lambda"], 7);
  int64_t restarts = 0;
  std::vector<double> lambdas;
  while (opt->generation() < 1000 && opt->Stop().empty()) {
    Step(*opt, Constant);
    if (opt->stats()["restarts"] != static_cast<double>(restarts)) {
      restarts = static_cast<int64_t>(opt->stats()["restarts"]);
      lambdas.push_back(opt->stats()["lambda"]);
    }
  }
  EXPECT_EQ(lambdas, (std::vector<double>{14, 28}));
  // Restarts spent: the criterion that ended the last run is reported.
  EXPECT_TRUE(Has(opt->Stop(), "EqualFunVals"));
  EXPECT_EQ(opt->stats()["restarts"], 2);
}

TEST(CmaesTest, BipopAlternatesRegimes) {
  auto opt = Make(SearchSpace::Box(3, -5, 5), {{"restarts", "bipop"}, {"max_restarts", 3}});
  std::vector<double> lambdas, sigmas;
  int64_t restarts = 0;
  while (opt->generation() < 5000 && opt->Stop().empty()) {
    Step(*opt, Constant);
    if (opt->stats()["restarts"] != static_cast<double>(restarts)) {
      restarts = static_cast<int64_t>(opt->stats()["restarts"]);
      lambdas.push_back(opt->stats()["lambda"]);
      sigmas.push_back(opt->stats()["sigma"]);
    }
  }
  EXPECT_FALSE(opt->Stop().empty());
  // Large runs: 14, 28, 56; small runs in between draw lambda in [7, last large] and sigma
  // in [sigma0 / 100, sigma0].
  std::vector<double> large;
  for (size_t i = 0; i < lambdas.size(); ++i) {
    if (sigmas[i] == 3.0 && (lambdas[i] == 14 || lambdas[i] == 28 || lambdas[i] == 56)) {
      large.push_back(lambdas[i]);
    } else {
      EXPECT_GE(lambdas[i], 7);
      EXPECT_LE(sigmas[i], 3.0);
      EXPECT_GE(sigmas[i], 0.03);
    }
  }
  EXPECT_EQ(large, (std::vector<double>{14, 28, 56}));
  EXPECT_GT(lambdas.size(), large.size());  // at least one small-regime run
}

// "Run a + b generations" equals "run a, save, restore into a fresh optimizer, run b".
void ExpectRestoreEquivalent(const SearchSpace& space, const nlohmann::json& settings,
                             const Fitness& f, int a, int b) {
  auto straight = Make(space, settings);
  std::vector<std::vector<Genome>> expected;
  for (int g = 0; g < a + b; ++g) expected.push_back(Step(*straight, f));

  auto first = Make(space, settings);
  for (int g = 0; g < a; ++g) Step(*first, f);
  const std::string saved = first->State().dump();
  auto second = Make(space, settings);
  second->Restore(nlohmann::json::parse(saved));
  for (int g = a; g < a + b; ++g) ASSERT_EQ(Step(*second, f), expected[g]) << "generation " << g;
  EXPECT_EQ(second->State(), straight->State());
  EXPECT_EQ(second->stats(), straight->stats());
}

TEST(CmaesTest, RestoreContinuesBitForBitAcrossLazyEigendecomposition) {
  // At D = 100 the decomposition runs every second generation: the state saved after
  // generation 3 holds B and D older than C.
  const SearchSpace space = SearchSpace::Box(100, -5, 5);
  ExpectRestoreEquivalent(space, {{"sigma0", 2.0}}, Minimize("ellipsoid", 100), 3, 3);
}

// UH-CMA-ES (Hansen et al. 2009): a share of each generation is asked again at the end; with
// noise that swamps the differences between candidates the rank-change measure turns positive
// and sigma grows, without noise it stays negative; the state restores bit for bit.
TEST(CmaesTest, NoiseHandlingReevaluatesAndRaisesSigmaUnderNoise) {
  const SearchSpace space = SearchSpace::Box(5, -5, 5);
  const nlohmann::json uh = {{"sigma0", 0.5}, {"noise_handling", true}, {"reevaluate", 0.5}};
  auto opt = Make(space, uh);
  EXPECT_EQ(opt->settings()["reevaluate"], 0.5);
  EXPECT_FALSE(Make(space, {{"sigma0", 0.5}})->settings().contains("noise_handling"));
  const std::vector<Genome> asked = opt->Ask();
  const size_t lambda = static_cast<size_t>(opt->stats()["lambda"]);
  ASSERT_GT(asked.size(), lambda);
  for (size_t k = lambda; k < asked.size(); ++k) EXPECT_EQ(asked[k], asked[k - lambda]);

  Rng noise(11);
  const Fitness noisy = [&](const Genome& x, int64_t) {
    double f = 0;
    for (double v : x) f += v * v;
    return -1e-6 * f + noise.Normal();  // the noise swamps the sphere
  };
  auto a = Make(space, uh), plain = Make(space, {{"sigma0", 0.5}});
  for (int g = 0; g < 30; ++g) {
    Step(*a, noisy);
    Step(*plain, noisy);
  }
  EXPECT_GT(a->stats()["noise_s"], 0);
  EXPECT_GT(a->stats()["sigma"], 2 * plain->stats()["sigma"]);

  auto clean = Make(space, uh);
  for (int g = 0; g < 30; ++g) Step(*clean, Minimize("sphere", 5));
  EXPECT_LT(clean->stats()["noise_s"], 0);
  ExpectRestoreEquivalent(space, uh, Minimize("rosenbrock", 5), 3, 4);
}

TEST(CmaesTest, RestoreContinuesBitForBitWithResampling) {
  // The optimum at a corner of a small box: redraws, and projections after the last one.
  const SearchSpace space = SearchSpace::Box(4, -1, 1);
  const Fitness corner = [](const Genome& x, int64_t) {
    double f = 0;
    for (double v : x) f += (v - 2) * (v - 2);
    return -f;
  };
  for (int a = 1; a < 5; ++a) {
    ExpectRestoreEquivalent(space, {{"sigma0", 1.0}, {"bounds", "resample"}, {"max_resampling", 3}},
                            corner, a, 8 - a);
  }
  ExpectRestoreEquivalent(space, {{"sigma0", 1.0}, {"bounds", "resample"}},
                          Minimize("rosenbrock", 4), 3, 3);
}

TEST(CmaesTest, RestoreContinuesBitForBitAcrossIpopRestart) {
  const SearchSpace space = SearchSpace::Box(3, -5, 5);
  // The constant function ends a run by EqualFunVals after 3 generations.
  for (int a = 1; a < 6; ++a) {
    ExpectRestoreEquivalent(space, {{"restarts", "ipop"}}, Constant, a, 6 - a);
    ExpectRestoreEquivalent(space, {{"restarts", "bipop"}}, Constant, a, 30 - a);
  }
  auto opt = Make(space, {{"restarts", "ipop"}});
  for (int g = 0; g < 6; ++g) Step(*opt, Constant);
  EXPECT_GE(opt->stats()["restarts"], 1);
}

TEST(CmaesTest, RestoreWithPendingAsk) {
  const SearchSpace space = SearchSpace::Box(5, -5, 5);
  const Fitness f = Minimize("rosenbrock", 5);
  auto a = Make(space, {});
  for (int g = 0; g < 4; ++g) Step(*a, f);
  const std::vector<Genome> asked = a->Ask();
  auto b = Make(space, {});
  b->Restore(nlohmann::json::parse(a->State().dump()));
  std::vector<double> fitness;
  for (const Genome& g : asked) fitness.push_back(f(g, 0));
  a->Tell(asked, fitness);
  b->Tell(asked, fitness);
  EXPECT_EQ(Step(*a, f), Step(*b, f));
}

TEST(CmaesTest, RestoreRejectsBadState) {
  const SearchSpace space = SearchSpace::Box(3, -5, 5);
  auto a = Make(space, {});
  Step(*a, Constant);
  nlohmann::json state = a->State();
  state["impl"]["mean"] = {1.0, 2.0};
  auto b = Make(space, {});
  const nlohmann::json before = b->State();
  EXPECT_THROW(b->Restore(state), std::invalid_argument);
  EXPECT_EQ(b->State(), before);
}

TEST(CmaesTest, EvalInitialAsksTheMeanFirstAndLeavesTheUpdateAlone) {
  const SearchSpace space = SearchSpace::Box(4, -5, 5);
  const Fitness f = Minimize("sphere", 4);
  const nlohmann::json mean = {1.0, -2.0, 0.5, 3.0};
  auto with = Make(space, {{"mean", mean}, {"eval_initial", true}});
  auto without = Make(space, {{"mean", mean}});
  const std::vector<Genome> first = Step(*with, f);
  const std::vector<Genome> plain = Step(*without, f);
  ASSERT_EQ(first.size(), plain.size() + 1);
  EXPECT_EQ(first[0], mean.get<Genome>());
  // The samples are the plain run's, and the update ignores the initial mean: both runs go on
  // with the same distribution.
  EXPECT_EQ(std::vector<Genome>(first.begin() + 1, first.end()), plain);
  EXPECT_EQ(with->evaluations(), without->evaluations() + 1);
  EXPECT_EQ(Step(*with, f), Step(*without, f));  // one extra individual only in generation 0
}

TEST(CmaesTest, EvalInitialCanBeTheBest) {
  const SearchSpace space = SearchSpace::Box(3, -5, 5);
  const Genome mean = {0.0, 0.0, 0.0};  // the sphere's optimum: no sample beats it
  auto opt = Make(space, {{"mean", mean}, {"eval_initial", true}});
  Step(*opt, Minimize("sphere", 3));
  EXPECT_EQ(opt->Best().genome, mean);
  EXPECT_EQ(opt->Best().fitness, 0.0);
}

TEST(CmaesTest, EvalInitialRestoresBitForBit) {
  const SearchSpace space = SearchSpace::Box(5, -5, 5);
  const nlohmann::json settings = {{"eval_initial", true}, {"mean", {1, 1, 1, 1, 1}}};
  for (int a = 1; a < 3; ++a) {
    ExpectRestoreEquivalent(space, settings, Minimize("rosenbrock", 5), a, 3);
  }
  // Saved while generation 0 (with the initial mean) is asked but not told.
  auto a = Make(space, settings);
  const std::vector<Genome> asked = a->Ask();
  auto b = Make(space, settings);
  b->Restore(nlohmann::json::parse(a->State().dump()));
  std::vector<double> fitness;
  for (const Genome& g : asked) fitness.push_back(-g[0] * g[0]);
  a->Tell(asked, fitness);
  b->Tell(asked, fitness);
  EXPECT_EQ(a->State(), b->State());
}

TEST(CmaesTest, StdsScaleTheInitialSpreadPerParameter) {
  const SearchSpace space = SearchSpace::Box(2, -100, 100);
  auto opt = Make(space, {{"lambda", 200}, {"sigma0", 10.0}, {"stds", {1.0, 0.1}}});
  double s0 = 0, s1 = 0;
  for (const Genome& x : opt->Ask()) {
    s0 += x[0] * x[0];
    s1 += x[1] * x[1];
  }
  EXPECT_GT(s0 / s1, 50);  // variance ratio 10^2
  EXPECT_LT(s0 / s1, 200);
  EXPECT_EQ(ErrorOf(space, {{"stds", {1.0}}}), "cmaes: setting 'stds' must have 2 values, got 1");
  EXPECT_EQ(ErrorOf(space, {{"stds", {1.0, 0.0}}}),
            "cmaes: setting 'stds' must be > 0, got stds[1] (x1) = 0");
}

TEST(CmaesTest, SameSeedSameGenomes) {
  const SearchSpace space = SearchSpace::Box(6, -2, 3);
  const Fitness f = Minimize("rastrigin", 6);
  auto a = Make(space, {}, 42), b = Make(space, {}, 42), c = Make(space, {}, 43);
  for (int g = 0; g < 5; ++g) EXPECT_EQ(Step(*a, f), Step(*b, f));
  EXPECT_NE(a->Ask(), c->Ask());
}

TEST(CmaesTest, ScalesToParameterRanges) {
  // A wide and a narrow parameter: initial spreads follow the widths.
  const SearchSpace space({Param("wide", -100, 100, 0), Param("narrow", -1, 1, 0)});
  auto opt = Make(space, {{"lambda", 200}, {"sigma0", 10.0}});
  double s0 = 0, s1 = 0;
  for (const Genome& x : opt->Ask()) {
    s0 += x[0] * x[0];
    s1 += x[1] * x[1];
  }
  EXPECT_GT(s0 / s1, 1000);  // variance ratio (200/2)^2 = 10^4, up to clipping
}

TEST(CmaesTest, BitCodedSpace) {
  std::vector<Parameter> params;
  for (const char* name : {"g0", "g1", "g2", "g3", "g4"}) {
    params.push_back(Param(name, 0, 1, 0.5, Encoding::Bits(8)));
  }
  const SearchSpace space(params);
  auto opt = Make(space, {});
  for (int g = 0; g < 20; ++g) {
    for (const Genome& x : Step(*opt, Minimize("sphere", 5))) ASSERT_TRUE(space.Contains(x));
  }
}

TEST(CmaesTest, LargeDimension) {
  const SearchSpace space = SearchSpace::Box(200, -5, 5);
  auto opt = Make(space, {{"sigma0", 2.0}});
  const Fitness f = Minimize("sphere", 200);
  for (int g = 0; g < 5; ++g) {
    for (const Genome& x : Step(*opt, f)) ASSERT_TRUE(space.Contains(x));
  }
  const Stats s = opt->stats();
  EXPECT_EQ(s.at("lambda"), 19);  // 4 + floor(3 ln 200)
  EXPECT_TRUE(std::isfinite(s.at("sigma")) && s.at("sigma") > 0);
  EXPECT_TRUE(std::isfinite(s.at("condition")) && s.at("condition") >= 1);
  EXPECT_TRUE(std::isfinite(opt->Best().fitness));
}

}  // namespace
}  // namespace evogait
