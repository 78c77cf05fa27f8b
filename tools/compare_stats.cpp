#include "tools/compare_stats.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <sstream>
#include <stdexcept>

namespace lfh::compare {
namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();

std::map<int, const SeedRun*> by_seed(const std::vector<SeedRun>& runs) {
  std::map<int, const SeedRun*> m;
  for (const auto& r : runs) m[r.seed] = &r;
  return m;
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(pos));
  const size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

// The ratio for one set of runs of each method; sets t_ref / t_method / target.
double ratio_of(const std::vector<SeedRun>& method, const std::vector<SeedRun>& reference, int last, Efficiency* e) {
  std::vector<double> finals;
  for (const auto& r : reference) {
    const double f = final_success(r, last);
    if (!std::isnan(f)) finals.push_back(f);
  }
  e->target = finals.empty() ? 0 : mean_se(finals).mean;
  e->t_ref = e->target > 0 ? first_reach(mean_curve(reference), e->target) : -1;
  e->t_method = e->target > 0 ? first_reach(mean_curve(method), e->target) : -1;
  e->reached = e->t_method > 0;
  if (e->t_ref <= 0) return kNaN;
  return e->reached ? double(e->t_ref) / e->t_method : kNaN;
}

}  // namespace

MeanSe mean_se(const std::vector<double>& v) {
  MeanSe m;
  m.n = static_cast<int>(v.size());
  if (v.empty()) {
    m.mean = kNaN;
    return m;
  }
  double s = 0;
  for (double x : v) s += x;
  m.mean = s / m.n;
  if (m.n < 2) return m;
  double ss = 0;
  for (double x : v) ss += (x - m.mean) * (x - m.mean);
  m.se = std::sqrt(ss / (m.n - 1)) / std::sqrt(double(m.n));
  return m;
}

double t975(int dof) {
  static const double t[] = {0,     12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228,
                             2.201, 2.179,  2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080,
                             2.074, 2.069,  2.064, 2.060, 2.056, 2.052, 2.048, 2.045, 2.042};
  if (dof < 1) return kNaN;
  return dof <= 30 ? t[dof] : 1.96;
}

Interval wilson(int k, int n) {
  if (n <= 0) return {kNaN, kNaN};
  const double z = 1.96, p = double(k) / n, z2n = z * z / n;
  const double centre = (p + z2n / 2) / (1 + z2n);
  const double half = z * std::sqrt(p * (1 - p) / n + z2n / (4.0 * n)) / (1 + z2n);
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

double final_success(const SeedRun& r, int last) {
  std::vector<double> v;
  for (auto it = r.evals.rbegin(); it != r.evals.rend() && static_cast<int>(v.size()) < last; ++it)
    if (it->first > 0) v.push_back(it->second.rate());
  return v.empty() ? kNaN : mean_se(v).mean;
}

std::map<int, MeanSe> step_stats(const std::vector<SeedRun>& runs) {
  std::map<int, std::vector<double>> at;
  for (const auto& r : runs)
    for (const auto& [step, e] : r.evals) at[step].push_back(e.rate());
  std::map<int, MeanSe> out;
  for (const auto& [step, v] : at)
    if (v.size() == runs.size()) out[step] = mean_se(v);
  return out;
}

std::map<int, double> mean_curve(const std::vector<SeedRun>& runs) {
  std::map<int, double> out;
  for (const auto& [step, m] : step_stats(runs)) out[step] = m.mean;
  return out;
}

int first_reach(const std::map<int, double>& curve, double target) {
  for (const auto& [step, v] : curve)
    if (step > 0 && v + 1e-9 >= target) return step;
  return -1;
}

Paired paired_difference(const std::vector<SeedRun>& method, const std::vector<SeedRun>& reference, int last) {
  Paired p;
  const auto ref = by_seed(reference);
  for (const auto& r : method) {
    const auto it = ref.find(r.seed);
    if (it == ref.end()) continue;
    const double a = final_success(r, last), b = final_success(*it->second, last);
    if (std::isnan(a) || std::isnan(b)) continue;
    p.seeds.push_back(r.seed);
    p.diffs.push_back(a - b);
  }
  p.d = mean_se(p.diffs);
  const double half = p.d.n >= 2 ? t975(p.d.n - 1) * p.d.se : 0;
  p.ci = {p.d.mean - half, p.d.mean + half};
  return p;
}

SeedRun redrawn(const SeedRun& r, std::mt19937_64& rng) {
  SeedRun out = r;
  for (auto& [step, e] : out.evals) {
    if (step == 0) continue;  // the shared initial policy is not part of either method's noise
    const auto draw = [&rng](int k, int n) {
      return n > 0 ? std::binomial_distribution<int>(n, double(k) / n)(rng) : 0;
    };
    if (e.tasks.empty()) {
      e.successes = draw(e.successes, e.episodes);
      continue;
    }
    e.successes = 0;
    for (auto& [task, kn] : e.tasks) {
      kn.first = draw(kn.first, kn.second);
      e.successes += kn.first;
    }
  }
  return out;
}

Efficiency efficiency(const std::vector<SeedRun>& method, const std::vector<SeedRun>& reference, int last,
                      int resamples, uint64_t seed, bool redraw_episodes) {
  Efficiency e;
  e.ratio = ratio_of(method, reference, last, &e);
  // Paired resampling: the seeds both methods ran.
  const auto ref = by_seed(reference), mine = by_seed(method);
  std::vector<int> shared;
  for (const auto& [s, r] : mine)
    if (ref.count(s)) shared.push_back(s);
  if (shared.empty() || resamples <= 0) return e;
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<size_t> pick(0, shared.size() - 1);
  std::vector<double> ratios;
  int never = 0;
  for (int b = 0; b < resamples; ++b) {
    std::vector<SeedRun> m, r;
    for (size_t i = 0; i < shared.size(); ++i) {
      const int s = shared[pick(rng)];
      m.push_back(redraw_episodes ? redrawn(*mine.at(s), rng) : *mine.at(s));
      r.push_back(redraw_episodes ? redrawn(*ref.at(s), rng) : *ref.at(s));
      m.back().seed = r.back().seed = static_cast<int>(i);  // a seed drawn twice counts twice
    }
    Efficiency one;
    const double x = ratio_of(m, r, last, &one);
    if (one.t_ref <= 0) continue;  // no reference step in this resample: undefined, left out
    if (!one.reached) ++never;
    ratios.push_back(one.reached ? x : 0.0);
  }
  e.resamples = static_cast<int>(ratios.size());
  if (ratios.empty()) return e;
  e.q05 = percentile(ratios, 0.05);
  e.q50 = percentile(ratios, 0.5);
  e.q95 = percentile(ratios, 0.95);
  e.never_frac = double(never) / ratios.size();
  return e;
}

Ratio ratio_of_means(const std::vector<double>& num, const std::vector<double>& den, int resamples, uint64_t seed) {
  if (num.size() != den.size()) throw std::invalid_argument("ratio_of_means: num and den differ in length");
  Ratio r;
  r.n = static_cast<int>(num.size());
  const auto ratio = [&](const std::vector<size_t>& idx) {
    double a = 0, b = 0;
    for (size_t i : idx) {
      a += num[i];
      b += den[i];
    }
    return b == 0 ? kNaN : a / b;
  };
  std::vector<size_t> all(num.size());
  for (size_t i = 0; i < all.size(); ++i) all[i] = i;
  r.ratio = num.empty() ? kNaN : ratio(all);
  if (num.size() < 2) {
    r.se = r.q05 = r.q95 = kNaN;
    return r;
  }
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<size_t> pick(0, num.size() - 1);
  std::vector<double> draws;
  std::vector<size_t> idx(num.size());
  for (int b = 0; b < resamples; ++b) {
    for (auto& i : idx) i = pick(rng);
    const double x = ratio(idx);
    if (std::isfinite(x)) draws.push_back(x);
  }
  r.q05 = percentile(draws, 0.05);
  r.q95 = percentile(draws, 0.95);
  // From the interval, not the resamples' sd: a resample whose denominator comes near 0 sends
  // the ratio far out, which would make the sd of a well-measured ratio huge.
  r.se = draws.size() > 1 ? (r.q95 - r.q05) / (2 * 1.6449) : kNaN;
  return r;
}

std::vector<std::string> content_words(const std::string& instruction) {
  static const std::set<std::string> skip = {"the", "a", "an", "up"};
  std::vector<std::string> out;
  std::istringstream in(instruction);
  for (std::string w; in >> w;) {
    std::string c;
    for (char ch : w)
      if (std::isalpha(static_cast<unsigned char>(ch)))
        c += static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    if (!c.empty() && !skip.count(c)) out.push_back(c);
  }
  return out;
}

}  // namespace lfh::compare
