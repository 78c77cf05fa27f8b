#include "relabeler/rules.hpp"

#include <random>

#include "common/error.hpp"
#include "tasks/grammar.hpp"

namespace lfh::relabeler {
namespace {

HindsightGroup skeleton(const TrajectoryGroup& g, const Rules& r, const std::string& backend, const std::string& id) {
  HindsightGroup h;
  h.experiment = g.experiment;
  h.group_id = g.group_id;
  h.policy_version = g.policy_version;
  h.mode = r.mode;
  h.original_instruction = g.instruction;
  h.backend = backend;
  h.relabeler_id = id;
  h.group_digest = group_digest(g);  // the rollouts this answer judges: the learner checks it
  return h;
}

std::vector<float> env_rewards(const TrajectoryGroup& g) {
  std::vector<float> r;
  for (const auto& t : g.trajectories) r.push_back(t.reward);
  return r;
}

}  // namespace

Proposal grammar_rephrase(const TrajectoryGroup& g) {
  Proposal p;
  try {
    p.instruction = tasks::paraphrase(tasks::parse(g.instruction, {g.scene_objects, g.fixture_joints}));
    p.kind = Proposal::Kind::Instruction;
    p.reasoning = "the grammar's other wording of the same goal";
  } catch (const Error& e) {
    p.kind = Proposal::Kind::Failed;
    p.error = e.what();
  }
  return p;
}

Rules rules_from(const RelabelerConfig& c) {
  Rules r;
  r.mode = relabel_mode_from_string(c.mode);
  r.selection = c.selection;
  r.eta = c.eta;
  r.fraction = c.fraction;
  r.seed = c.seed;
  return r;
}

uint64_t group_seed(uint64_t seed, const std::string& group_id, const char* purpose) {
  const std::string k = std::to_string(seed) + "/" + group_id + "/" + purpose;
  return fnv1a64(reinterpret_cast<const uint8_t*>(k.data()), k.size());
}

bool selected(const TrajectoryGroup& g, const Rules& r) {
  if (g.trajectories.empty()) return false;
  if (r.selection == "all") return true;
  if (r.selection == "random") {
    std::mt19937_64 rng(group_seed(r.seed, g.group_id, "select"));
    return std::uniform_real_distribution<double>(0, 1)(rng) < r.fraction;
  }
  double mean = 0;
  for (const auto& t : g.trajectories) mean += t.reward;
  mean /= static_cast<double>(g.trajectories.size());
  return mean < r.eta;
}

int choose_anchor(const TrajectoryGroup& g, uint64_t seed) {
  std::vector<int> failed;
  for (size_t i = 0; i < g.trajectories.size(); ++i)
    if (g.trajectories[i].reward == 0.f) failed.push_back(static_cast<int>(i));
  if (failed.empty()) return -1;
  std::mt19937_64 rng(group_seed(seed, g.group_id, "anchor"));
  return failed[std::uniform_int_distribution<size_t>(0, failed.size() - 1)(rng)];
}

HindsightGroup failed_answer(const TrajectoryGroup& g, const Rules& r, const std::string& backend,
                             const std::string& relabeler_id, const std::string& why) {
  HindsightGroup h = skeleton(g, r, backend, relabeler_id);
  h.status = HindsightStatus::BackendFailed;
  h.error = why;
  return h;
}

std::optional<std::string> grammar_error(const TrajectoryGroup& g, const std::string& instruction) {
  try {
    tasks::parse(instruction, {g.scene_objects, g.fixture_joints});
    return std::nullopt;
  } catch (const Error& e) {
    return std::string(e.what());
  }
}

HindsightGroup relabel(const TrajectoryGroup& g, Backend& backend, const Rules& r, const std::string& relabeler_id) {
  HindsightGroup h = skeleton(g, r, backend.name(), relabeler_id);
  if (!selected(g, r)) {
    h.status = HindsightStatus::NotSelected;
    return h;
  }
  const auto fail = [&](const std::string& why, int queries) {
    h.status = HindsightStatus::BackendFailed;
    h.error = why;
    h.queries += queries;
    return h;
  };
  const auto ungrammatical = [&](const std::string& instruction) -> std::optional<std::string> {
    if (auto e = grammar_error(g, instruction))
      return "the proposal '" + instruction + "' is not an instruction of the task grammar for this scene: " + *e;
    return std::nullopt;
  };
  switch (r.mode) {
    case RelabelMode::RandomReward: {
      std::mt19937_64 rng(group_seed(r.seed, g.group_id, "random-reward"));
      h.instruction = g.instruction;
      for (size_t i = 0; i < g.trajectories.size(); ++i) h.rewards.push_back(0.5f * static_cast<float>(rng() % 3));
      h.status = HindsightStatus::Relabeled;
      return h;
    }
    case RelabelMode::RewardOnly: {
      h.instruction = g.instruction;
      Scores s = backend.score(g, g.instruction);
      if (s.failed) return fail(s.error, s.queries);
      h.rewards = std::move(s.rewards);
      h.reasoning = s.reasoning;
      h.queries += s.queries;
      h.status = HindsightStatus::Relabeled;
      return h;
    }
    case RelabelMode::RephraseOnly: {
      Proposal p = backend.rephrase(g);
      if (p.kind != Proposal::Kind::Instruction) return fail(p.error.empty() ? "no rephrasing" : p.error, p.queries);
      if (auto e = ungrammatical(p.instruction)) return fail(*e, p.queries);
      h.instruction = p.instruction;
      h.reasoning = p.reasoning;
      h.rewards = env_rewards(g);
      h.queries += p.queries;
      h.status = HindsightStatus::Relabeled;
      return h;
    }
    case RelabelMode::Lfh:
      break;
  }
  h.anchor_index = choose_anchor(g, r.seed);
  if (h.anchor_index < 0) {
    h.status = HindsightStatus::NotSelected;
    h.reasoning = "no failed trajectory to anchor on";
    return h;
  }
  Proposal p = backend.propose(g, h.anchor_index);
  h.queries += p.queries;
  h.reasoning = p.reasoning;
  if (p.kind == Proposal::Kind::Failed) return fail(p.error, 0);
  if (p.kind == Proposal::Kind::Nothing) {
    h.status = HindsightStatus::Nothing;
    return h;
  }
  h.instruction = p.instruction;
  if (auto e = ungrammatical(p.instruction)) return fail(*e, 0);
  if (tasks::normalize(p.instruction) == tasks::normalize(g.instruction)) {
    h.status = HindsightStatus::SameInstruction;  // already in the GRPO term: no reward queries
    return h;
  }
  Scores s = backend.score(g, p.instruction);
  h.queries += s.queries;
  if (s.failed) return fail(s.error, 0);
  if (s.rewards.size() != g.trajectories.size())
    return fail("the backend scored " + std::to_string(s.rewards.size()) + " of " +
                    std::to_string(g.trajectories.size()) + " trajectories",
                0);
  if (!s.reasoning.empty()) h.reasoning += "\n" + s.reasoning;
  h.rewards = std::move(s.rewards);
  h.status = HindsightStatus::Relabeled;
  return h;
}

}  // namespace lfh::relabeler
