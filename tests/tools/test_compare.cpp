// The comparison's statistics on hand-made runs whose answers are known: standard errors, the
// Wilson interval, paired differences over shared seeds only, the final success's last-k rule,
// and the sample-efficiency ratio with its paired bootstrap.
#include <catch2/catch.hpp>

#include <cmath>

#include "tools/compare_stats.hpp"

using namespace lfh::compare;
using Catch::Detail::Approx;

namespace {

// A run with success rates at steps 0, 10, 20, ... (episodes 100 each).
SeedRun run(int seed, std::vector<double> rates) {
  SeedRun r;
  r.seed = seed;
  for (size_t i = 0; i < rates.size(); ++i) {
    Eval e;
    e.episodes = 100;
    e.successes = static_cast<int>(std::lround(rates[i] * 100));
    r.evals[static_cast<int>(i) * 10] = e;
  }
  return r;
}

}  // namespace

TEST_CASE("mean, standard error and the t quantile", "[compare]") {
  const MeanSe m = mean_se({1, 2, 3, 4});
  CHECK(m.mean == Approx(2.5));
  CHECK(m.se == Approx(std::sqrt(5.0 / 3.0) / 2.0));  // sd = sqrt(5/3), n = 4
  CHECK(mean_se({7}).se == 0);
  CHECK(std::isnan(mean_se({}).mean));
  CHECK(t975(3) == Approx(3.182));
  CHECK(t975(100) == Approx(1.96));
}

TEST_CASE("the Wilson interval holds the proportion and stays inside [0, 1]", "[compare]") {
  const Interval w = wilson(30, 100);
  CHECK(w.lo < 0.3);
  CHECK(w.hi > 0.3);
  CHECK(w.lo == Approx(0.2189).margin(1e-3));  // the textbook value for 30 of 100
  CHECK(w.hi == Approx(0.3958).margin(1e-3));
  const Interval zero = wilson(0, 50);
  CHECK(zero.lo == 0);
  CHECK(zero.hi > 0);
  CHECK(wilson(50, 50).hi == 1);
}

TEST_CASE("final success averages the last evaluations after step 0", "[compare]") {
  CHECK(final_success(run(1, {0.1, 0.2, 0.4, 0.6, 0.8}), 3) == Approx(0.6));
  CHECK(final_success(run(1, {0.1, 0.2}), 3) == Approx(0.2));  // fewer than 3: what there is
  CHECK(std::isnan(final_success(run(1, {0.1}), 3)));          // only the initial policy
}

TEST_CASE("paired differences use the seeds both methods ran", "[compare]") {
  const std::vector<SeedRun> ref = {run(1, {0.1, 0.2}), run(2, {0.1, 0.4}), run(3, {0.1, 0.3})};
  const std::vector<SeedRun> m = {run(1, {0.1, 0.3}), run(2, {0.1, 0.6}), run(4, {0.1, 0.9})};
  const Paired p = paired_difference(m, ref, 1);
  REQUIRE(p.seeds == std::vector<int>{1, 2});
  CHECK(p.diffs[0] == Approx(0.1));
  CHECK(p.diffs[1] == Approx(0.2));
  CHECK(p.d.mean == Approx(0.15));
  CHECK(p.ci.lo == Approx(0.15 - 12.706 * p.d.se));
  CHECK(p.ci.hi == Approx(0.15 + 12.706 * p.d.se));
}

TEST_CASE("the sample-efficiency ratio: steps for the reference's final success, and its bootstrap", "[compare]") {
  // Reference reaches its final (mean of last 3 = 0.4) at step 40; the method at step 10.
  const std::vector<SeedRun> ref = {run(1, {0.0, 0.1, 0.2, 0.3, 0.4, 0.5}), run(2, {0.0, 0.1, 0.2, 0.3, 0.4, 0.5})};
  const std::vector<SeedRun> fast = {run(1, {0.0, 0.5, 0.5, 0.5, 0.5, 0.5}), run(2, {0.0, 0.5, 0.5, 0.5, 0.5, 0.5})};
  const Efficiency e = efficiency(fast, ref, 3, 200, 1);
  CHECK(e.target == Approx(0.4));
  CHECK(e.t_ref == 40);
  CHECK(e.t_method == 10);
  CHECK(e.ratio == Approx(4.0));
  CHECK(e.q05 == Approx(4.0));  // identical seeds: every resample gives the same ratio
  CHECK(e.q95 == Approx(4.0));
  CHECK(e.never_frac == 0);
  // A method that never gets there has no ratio, and every resample counts it as 0.
  const std::vector<SeedRun> slow = {run(1, {0.0, 0.1, 0.1, 0.1, 0.1, 0.1}), run(2, {0.0, 0.1, 0.1, 0.1, 0.1, 0.1})};
  const Efficiency n = efficiency(slow, ref, 3, 100, 1);
  CHECK_FALSE(n.reached);
  CHECK(std::isnan(n.ratio));
  CHECK(n.never_frac == 1.0);
  CHECK(n.q95 == 0);
  // Seeds that differ spread the bootstrap.
  const std::vector<SeedRun> mixed = {run(1, {0.0, 0.5, 0.5, 0.5, 0.5, 0.5}), run(2, {0.0, 0.0, 0.0, 0.1, 0.1, 0.1})};
  const Efficiency x = efficiency(mixed, ref, 3, 400, 1);
  CHECK(x.never_frac > 0);
  CHECK(x.never_frac < 1);
  CHECK(x.q95 > x.q05);
}

TEST_CASE("redrawing the evaluations: one seed's ratio gets the evaluation's noise", "[compare]") {
  const std::vector<SeedRun> ref = {run(1, {0.0, 0.1, 0.2, 0.3, 0.4, 0.5})};
  const std::vector<SeedRun> m = {run(1, {0.0, 0.2, 0.38, 0.4, 0.45, 0.5})};
  const Efficiency fixed = efficiency(m, ref, 3, 400, 1);
  // The reference's final 0.4 is reached at step 40 by it, at step 30 by the method (0.38 at
  // step 20 is just short): 4 / 3, and within the evaluation's noise of 2.
  CHECK(fixed.ratio == Approx(40.0 / 30.0));
  CHECK(fixed.q05 == fixed.q95);  // one seed: resampling seeds alone shows no spread
  const Efficiency noisy = efficiency(m, ref, 3, 400, 1, /*redraw_episodes=*/true);
  CHECK(noisy.ratio == Approx(fixed.ratio));  // the point estimate is the measured one
  CHECK(noisy.q05 < noisy.q95);
  CHECK(noisy.q05 <= fixed.ratio);
  CHECK(noisy.q95 >= fixed.ratio);
  // A redraw keeps the episode counts and stays near the measured rate over many draws.
  std::mt19937_64 rng(3);
  double sum = 0;
  for (int i = 0; i < 500; ++i) {
    const SeedRun d = redrawn(m[0], rng);
    CHECK(d.evals.at(10).episodes == 100);
    CHECK(d.evals.at(0).successes == 0);  // step 0 kept as measured
    sum += d.evals.at(20).rate();
  }
  CHECK(sum / 500 == Approx(0.38).margin(0.01));
}

TEST_CASE("content words drop articles and 'up'", "[compare]") {
  CHECK(content_words("Pick up the blue cube.") == std::vector<std::string>{"pick", "blue", "cube"});
  CHECK(content_words("put the red cube in the bowl") == std::vector<std::string>{"put", "red", "cube", "in", "bowl"});
}

TEST_CASE("the per-step curve keeps the steps every run was evaluated at", "[compare]") {
  SeedRun a = run(1, {0.1, 0.3, 0.5}), b = run(2, {0.1, 0.5, 0.7});
  Eval off;
  off.episodes = 100;
  off.successes = 90;
  a.evals[14] = off;  // one run's evaluation off the 10-step grid
  const auto st = step_stats({a, b});
  REQUIRE(st.size() == 3);
  CHECK_FALSE(st.count(14));
  CHECK(st.at(20).mean == Approx(0.6));
  CHECK(st.at(20).n == 2);
  CHECK(mean_curve({a, b}).count(14) == 0);
}

TEST_CASE("a ratio of paired means, with a bootstrap over the units", "[compare]") {
  // Neighbours gain half of what the trained goal gains, unit by unit, with noise.
  const std::vector<double> den = {0.4, 0.6, 0.5, 0.3, 0.7, 0.5};
  const std::vector<double> num = {0.22, 0.28, 0.25, 0.14, 0.36, 0.25};
  const Ratio r = ratio_of_means(num, den, 2000, 3);
  CHECK(r.n == 6);
  CHECK(r.ratio == Approx(1.5 / 3.0));
  CHECK(r.q05 < r.ratio);
  CHECK(r.q95 > r.ratio);
  CHECK(r.q95 - r.q05 < 0.1);  // the units agree: a narrow interval
  CHECK(r.se > 0);
  CHECK(r.se < 0.05);
  // Units that disagree widen it.
  const Ratio wide = ratio_of_means({0.5, -0.3, 0.6, -0.2, 0.4, 0.0}, den, 2000, 3);
  CHECK(wide.q95 - wide.q05 > 4 * (r.q95 - r.q05));
  CHECK(std::isnan(ratio_of_means({0.1, 0.2}, {0, 0}).ratio));  // nothing trained: undefined
  CHECK(std::isnan(ratio_of_means({0.1}, {0.2}).se));           // one unit: no spread to tell
  CHECK_THROWS(ratio_of_means({0.1}, {0.2, 0.3}));
}
