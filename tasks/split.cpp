#include "tasks/split.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <sstream>

#include "common/error.hpp"
#include "common/messages.hpp"

namespace lfh::tasks {
namespace {

constexpr Direction kDirections[] = {Direction::Left, Direction::Right, Direction::Forward, Direction::Back};

std::vector<std::string> split_words(const std::string& s) {
  std::vector<std::string> w;
  std::istringstream in(s);
  for (std::string t; in >> t;) w.push_back(t);
  return w;
}

std::string underscored(const std::string& s) {
  std::string o = s;
  std::replace(o.begin(), o.end(), ' ', '_');
  return o;
}

std::string task_id(const Goal& g) {
  const std::string o = underscored(g.object);
  switch (g.pred) {
    case Pred::Lifted:
      return "pick_" + o;
    case Pred::Pushed:
      return "push_" + o + "_" + to_string(g.direction);
    case Pred::On:
      return o + "_on_" + underscored(g.target);
    case Pred::In:
      return o + "_in_" + underscored(g.target);
    case Pred::Near:
      return o + "_near_" + underscored(g.target);
    default:
      throw Error("split: no task id for " + std::string(to_string(g.pred)));
  }
}

uint64_t hash_of(uint64_t seed, const std::string& a, const std::string& b) {
  const std::string key = std::to_string(seed) + "/" + a + "/" + b;
  return fnv1a64(reinterpret_cast<const uint8_t*>(key.data()), key.size());
}

// Every goal of object o; near targets from `near_pool`.
std::vector<Goal> goals_of(const std::string& o, const std::vector<std::string>& near_pool, const SplitSpec& spec) {
  std::vector<Goal> g;
  g.push_back({Pred::Lifted, o, "", Direction::None});
  for (Direction d : kDirections) g.push_back({Pred::Pushed, o, "", d});
  for (const auto& r : spec.on) g.push_back({Pred::On, o, r, Direction::None});
  for (const auto& r : spec.in) g.push_back({Pred::In, o, r, Direction::None});
  for (const auto& t : near_pool)
    if (t != o) g.push_back({Pred::Near, o, t, Direction::None});
  return g;
}

bool contains(const std::vector<Goal>& v, const Goal& g) { return std::find(v.begin(), v.end(), g) != v.end(); }

// The layout of one task: the receptacles, the goal's small objects and distractors from `pool`
// on seeded slots.
std::map<std::string, std::array<double, 3>> layout_for(const Goal& g, const std::string& suite,
                                                        const std::vector<std::string>& pool, const SplitSpec& spec) {
  std::mt19937_64 rng(hash_of(spec.seed, suite, task_id(g)));
  std::vector<std::string> named = {g.object};
  if (g.pred == Pred::Near) named.push_back(g.target);
  std::vector<std::string> others;
  for (const auto& o : pool)
    if (std::find(named.begin(), named.end(), o) == named.end()) others.push_back(o);
  std::shuffle(others.begin(), others.end(), rng);
  std::vector<std::array<double, 2>> slots = spec.slots;
  std::shuffle(slots.begin(), slots.end(), rng);
  std::map<std::string, std::array<double, 3>> layout;
  for (const auto& [name, xyyaw] : spec.receptacles) layout[name] = xyyaw;
  if (named.size() == 2) {
    // A near: the two on neighbouring slots of a row, so that the push between them crosses no other.
    std::vector<std::pair<size_t, size_t>> pairs;
    for (size_t a = 0; a < slots.size(); ++a)
      for (size_t b = 0; b < slots.size(); ++b)
        if (a != b && std::abs(slots[a][0] - slots[b][0]) < 1e-9 &&
            std::abs(slots[a][1] - slots[b][1]) < spec.near_slots)
          pairs.emplace_back(a, b);
    if (pairs.empty()) throw Error("split: no two slots of a row are within near_slots of each other");
    const auto [a, b] = pairs[rng() % pairs.size()];
    std::swap(slots[0], slots[a]);
    std::swap(slots[1], slots[b == 0 ? a : b]);
  }
  const size_t n = std::min<size_t>(spec.on_table, slots.size());
  for (size_t k = 0; k < n; ++k) {
    const std::string& o = k < named.size() ? named[k] : others.at(k - named.size());
    layout[o] = {slots[k][0], slots[k][1], 0};
  }
  return layout;
}

const char* description_of(const std::string& name) {
  if (name == "blocks_pretrain")
    return "The blocks world's pretraining, the analogue of a VLA's: every goal of its seven pretrained\n"
           "  objects except the held-out suites' novel pairings; three objects are never named.";
  if (name == "blocks_validation")
    return "Held-out goals where every method, variant and setting is chosen: the goals of one novel\n"
           "  object and six novel pairings.";
  if (name == "blocks_claim")
    return "The registered claim's held-out goals (docs/RESULTS.md): the goals of one novel object and\n"
           "  six novel pairings; run once with the claim protocol, never used to choose anything.";
  if (name == "blocks_final")
    return "Held-out goals that appear only in the final report: the goals of one novel object and six\n"
           "  novel pairings.";
  return "Pretrained goals across the verbs, evaluated beside every checkpoint to measure forgetting.";
}

}  // namespace

std::vector<std::string> content_words(const Goal& g) {
  std::vector<std::string> w = {to_string(g.pred)};
  for (const auto& x : split_words(g.object)) w.push_back(x);
  if (g.direction != Direction::None) w.push_back(to_string(g.direction));
  for (const auto& x : split_words(g.target)) w.push_back(x);
  return w;
}

std::vector<std::string> check_split(const std::vector<Goal>& pretrain, const std::vector<std::vector<Goal>>& held_out,
                                     int min_word_count) {
  std::vector<std::string> bad;
  std::map<std::string, int> count;
  std::set<std::string> pretrained_objects;
  for (const auto& g : pretrain) {
    for (const auto& w : content_words(g)) ++count[w];
    pretrained_objects.insert(g.object);
    if (!g.target.empty()) pretrained_objects.insert(g.target);
  }
  std::map<std::string, std::set<size_t>> novel_in;  // object no pretraining task names -> suites naming it
  for (size_t s = 0; s < held_out.size(); ++s)
    for (const auto& g : held_out[s]) {
      const std::string what = "held-out suite " + std::to_string(s) + ": '" + describe(g) + "'";
      if (contains(pretrain, g)) bad.push_back(what + " is a pretraining task");
      for (size_t t = s + 1; t < held_out.size(); ++t)
        if (contains(held_out[t], g)) bad.push_back(what + " is also in held-out suite " + std::to_string(t));
      for (const auto& w : content_words(g))
        if (count[w] < min_word_count)
          bad.push_back(what + ": '" + w + "' is in " + std::to_string(count[w]) + " pretraining tasks, fewer than " +
                        std::to_string(min_word_count));
      for (const auto* o : {&g.object, &g.target})
        if (!o->empty() && !pretrained_objects.count(*o)) novel_in[*o].insert(s);
    }
  for (const auto& [o, suites] : novel_in)
    if (suites.size() > 1) bad.push_back("novel object '" + o + "' is named by more than one held-out suite");
  return bad;
}

std::vector<SplitSuite> make_split(const Scene& scene, const SplitSpec& spec) {
  std::vector<std::string> small, novel, trained;
  for (const auto& o : scene.objects)
    if (!spec.receptacles.count(o)) small.push_back(o);
  for (const auto& [suite, o] : spec.held_out) {
    if (std::find(small.begin(), small.end(), o) == small.end())
      throw Error("split: novel object '" + o + "' of suite " + suite + " is not a small object of scene " +
                  scene.name);
    if (std::find(novel.begin(), novel.end(), o) != novel.end())
      throw Error("split: '" + o + "' is the novel object of two suites");
    novel.push_back(o);
  }
  for (const auto& o : small)
    if (std::find(novel.begin(), novel.end(), o) == novel.end()) trained.push_back(o);
  if (spec.on_table > static_cast<int>(spec.slots.size()))
    throw Error("split: on_table " + std::to_string(spec.on_table) + " needs as many slots, there are " +
                std::to_string(spec.slots.size()));
  std::mt19937_64 rng(spec.seed);

  // Novel pairings: per held-out suite two pushes, a pick, an on, an in and a near, each on its
  // own object within its family across suites, directions dealt round.
  const size_t n_suites = spec.held_out.size();
  auto shuffled = [&](std::vector<std::string> v) {
    std::shuffle(v.begin(), v.end(), rng);
    return v;
  };
  std::vector<std::vector<Goal>> pairings(n_suites);
  const auto push_objects = shuffled(trained), pick_objects = shuffled(trained), on_objects = shuffled(trained),
             in_objects = shuffled(trained), near_objects = shuffled(trained);
  const size_t need = 2 * n_suites;
  if (push_objects.size() < need)
    throw Error("split: " + std::to_string(n_suites) + " held-out suites need " + std::to_string(need) +
                " pretrained objects for their pushes, the scene leaves " + std::to_string(trained.size()));
  int dir = static_cast<int>(rng() % 4);
  for (size_t s = 0; s < n_suites; ++s) {
    auto& p = pairings[s];
    for (int k = 0; k < 2; ++k) p.push_back({Pred::Pushed, push_objects[2 * s + k], "", kDirections[dir++ % 4]});
    p.push_back({Pred::Lifted, pick_objects[s], "", Direction::None});
    p.push_back({Pred::On, on_objects[s], spec.on.at(0), Direction::None});
    p.push_back({Pred::In, in_objects[s], spec.in.at(0), Direction::None});
    const std::string& x = near_objects[s];
    std::vector<std::string> targets;
    for (const auto& t : trained)
      if (t != x) targets.push_back(t);
    p.push_back({Pred::Near, x, targets[rng() % targets.size()], Direction::None});
    p.resize(std::min<size_t>(p.size(), spec.novel_pairings));
  }

  std::vector<SplitSuite> out;
  SplitSuite pre{"blocks_pretrain", "", spec.pretrain_states, spec.seed + 1, {}};
  for (const auto& o : trained)
    for (const auto& g : goals_of(o, trained, spec)) {
      bool held = false;
      for (const auto& p : pairings) held = held || contains(p, g);
      if (!held) pre.tasks.push_back({task_id(g), g, "pretrain", layout_for(g, pre.name, trained, spec)});
    }
  std::vector<Goal> pre_goals;
  for (const auto& t : pre.tasks) pre_goals.push_back(t.goal);

  std::vector<std::vector<Goal>> held_goals;
  for (size_t s = 0; s < n_suites; ++s) {
    SplitSuite h{"blocks_" + spec.held_out[s].first, "", spec.held_out_states, spec.seed + 2 + s, {}};
    const std::string& o = spec.held_out[s].second;
    std::vector<std::string> with_novel = trained;
    with_novel.push_back(o);
    // Every goal of the novel object, one near (a seeded pretrained target) among them.
    const std::vector<std::string> near_target = {trained[rng() % trained.size()]};
    for (const auto& g : goals_of(o, near_target, spec))
      h.tasks.push_back({task_id(g), g, "novel object", layout_for(g, h.name, with_novel, spec)});
    for (const auto& g : pairings[s])
      h.tasks.push_back({task_id(g), g, "novel pairing", layout_for(g, h.name, trained, spec)});
    std::vector<Goal> gs;
    for (const auto& t : h.tasks) gs.push_back(t.goal);
    held_goals.push_back(gs);
    out.push_back(std::move(h));
  }
  const auto bad = check_split(pre_goals, held_goals, spec.min_word_count);
  if (!bad.empty()) throw Error("split: " + bad.front());

  // Retention: pretrained goals across the verbs (a pick, pushes, an on, an in, a near).
  SplitSuite keep{"blocks_retain", "", spec.held_out_states, spec.seed + 10, {}};
  std::vector<SplitTask> by_family[5];
  for (const auto& t : pre.tasks) {
    const int f = t.goal.pred == Pred::Lifted   ? 0
                  : t.goal.pred == Pred::Pushed ? 1
                  : t.goal.pred == Pred::On     ? 2
                  : t.goal.pred == Pred::In     ? 3
                                                : 4;
    by_family[f].push_back(t);
  }
  const int per_family[5] = {1, 2, 1, 1, 1};
  for (int f = 0; f < 5 && static_cast<int>(keep.tasks.size()) < spec.retain; ++f) {
    std::shuffle(by_family[f].begin(), by_family[f].end(), rng);
    for (int k = 0; k < per_family[f] && k < static_cast<int>(by_family[f].size()); ++k) {
      SplitTask t = by_family[f][k];
      t.kind = "retain";
      keep.tasks.push_back(t);
    }
  }
  out.insert(out.begin(), std::move(pre));
  out.push_back(std::move(keep));
  for (auto& s : out) s.description = description_of(s.name);
  return out;
}

std::string suite_yaml(const SplitSuite& s, const std::string& scene) {
  std::string y = "# Made by `lfh-suite split` (tasks/split.hpp): change the split, not this file.\n";
  y += fmt::format("suite: {}\nscene: {}\n", s.name, scene);
  y += "description: >\n  " + s.description + "\n";
  y += fmt::format("max_steps: 40\ninitial_states: {}\nseed: {}\njitter: 0.02\nyaw_jitter: 0.3\ntasks:\n",
                   s.initial_states, s.seed);
  for (const auto& t : s.tasks) {
    const bool long_task = t.goal.pred == Pred::On || t.goal.pred == Pred::In || t.goal.pred == Pred::Near;
    std::string layout;
    for (const auto& [name, p] : t.layout)
      layout += fmt::format("{}{}: [{:.3f}, {:.3f}, {:.1f}]", layout.empty() ? "" : ", ", name, p[0], p[1], p[2]);
    y += fmt::format("  {}:  # {}\n    instruction: {}\n{}    layout: {{{}}}\n", t.id, t.kind, describe(t.goal),
                     long_task ? "    max_steps: 60\n" : "", layout);
  }
  return y;
}

}  // namespace lfh::tasks
