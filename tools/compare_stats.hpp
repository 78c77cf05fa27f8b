// The statistics of a comparison (run_comparison.sh's run folders): per-step means with
// standard errors over seeds, the final success with its intervals, per-seed paired
// differences against a reference method, and the sample-efficiency ratio with a bootstrap
// over seeds. Plain functions of numbers: lfh-compare reads the files, the tests call these.
#pragma once

#include <cstdint>
#include <map>
#include <random>
#include <string>
#include <vector>

namespace lfh::compare {

struct Eval {
  int successes = 0, episodes = 0;
  std::map<std::string, std::pair<int, int>> tasks;  // task id -> (successes, episodes)
  double rate() const { return episodes ? double(successes) / episodes : 0.0; }
};

// One run: its frozen evaluations by learner step (step 0: the initial policy's).
struct SeedRun {
  int seed = 0;
  std::map<int, Eval> evals;
  std::string build;  // the build that trained it (RUN/build.json; "" : not recorded)
};

struct MeanSe {
  double mean = 0, se = 0;  // se: sample sd / sqrt(n); 0 for n < 2
  int n = 0;
};
MeanSe mean_se(const std::vector<double>& v);

// The two-sided 95 % Student t quantile for `dof` degrees of freedom (normal beyond 30).
double t975(int dof);

struct Interval {
  double lo = 0, hi = 0;
};
// Wilson score interval of a binomial proportion (95 %).
Interval wilson(int successes, int n);

// A run's final success: the mean of its last `last` evaluations after step 0 (fewer when it
// has fewer); NaN when it has none.
double final_success(const SeedRun& r, int last = 3);

// Success per evaluated step, mean ± SE over the runs; only steps every run was evaluated at
// (an evaluation one run made off the grid, e.g. at an interrupted run's checkpoint, would
// otherwise stand alone as the mean of one seed).
std::map<int, MeanSe> step_stats(const std::vector<SeedRun>& runs);
// The seed means of step_stats.
std::map<int, double> mean_curve(const std::vector<SeedRun>& runs);

// The first step (> 0) at which `curve` reaches `target` (within 1e-9), or -1.
int first_reach(const std::map<int, double>& curve, double target);

// Per-seed differences (method - reference) of final success over the seeds both have.
struct Paired {
  std::vector<int> seeds;
  std::vector<double> diffs;
  MeanSe d;
  Interval ci;  // mean +- t975(n-1) * se; lo = hi = mean for n < 2
};
Paired paired_difference(const std::vector<SeedRun>& method, const std::vector<SeedRun>& reference, int last = 3);

// The sample-efficiency ratio t_ref / t_method (the paper's "5x"): s* = the reference's seed-mean final
// success, t the first step each seed-mean curve reaches s*. `ratio` is NaN when undefined
// (s* = 0, or the method never reaches s*: then reached = false). The bootstrap resamples the
// shared seeds with replacement (paired) `resamples` times from a fixed seed and reports the 5th,
// 50th and 95th percentiles of the ratio, counting a resample where the method never reaches s*
// as ratio 0 (its share is `never_frac`). With `redraw_episodes` each resampled run's evaluations
// after step 0 are also drawn again, per task, from a binomial at their measured rate: the
// evaluation's own noise, which is all the uncertainty a single seed shows.
struct Efficiency {
  double target = 0;
  int t_ref = -1, t_method = -1;
  double ratio = 0;
  bool reached = false;
  double q05 = 0, q50 = 0, q95 = 0, never_frac = 0;
  int resamples = 0;
};
Efficiency efficiency(const std::vector<SeedRun>& method, const std::vector<SeedRun>& reference, int last = 3,
                      int resamples = 2000, uint64_t seed = 1, bool redraw_episodes = false);
// `r` with every evaluation after step 0 drawn again per task from Binomial(n, k / n).
SeedRun redrawn(const SeedRun& r, std::mt19937_64& rng);

// The ratio of two paired means, mean(num) / mean(den), over units that each give one value of
// both (a transfer coefficient: the change on neighbouring goals over the change on the goal
// trained, per trained goal and seed), with a bootstrap that resamples the units: the ratio's
// 5th and 95th percentiles, and an SE read from them (their distance / 2 x 1.645, robust to the
// resamples whose denominator comes near 0). NaN where mean(den) is 0; resamples whose den mean
// is 0 are left out.
struct Ratio {
  double ratio = 0, se = 0, q05 = 0, q95 = 0;
  int n = 0;
};
Ratio ratio_of_means(const std::vector<double>& num, const std::vector<double>& den, int resamples = 2000,
                     uint64_t seed = 1);

// Content words of an instruction: lower case, without articles and "up".
std::vector<std::string> content_words(const std::string& instruction);

}  // namespace lfh::compare
