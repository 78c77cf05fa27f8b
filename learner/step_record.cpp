#include "learner/step_record.hpp"

#include <cmath>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "common/error.hpp"

namespace lfh::learner {
namespace {

// What the relabeler named for each group it relabeled: the commanded instruction, the hindsight
// one, how many of the K rollouts achieved the latter (R~ >= 0.5) and how many the backend was
// unsure of (R~ = 0.5), so that a run shows which goals hindsight taught and how often it abstained.
nlohmann::ordered_json named_goals(const std::vector<TrajectoryGroup>& groups,
                                   const std::map<std::string, HindsightGroup>& answers) {
  auto out = nlohmann::ordered_json::array();
  for (const auto& g : groups) {
    const auto a = answers.find(g.group_id);
    if (a == answers.end() || a->second.status != HindsightStatus::Relabeled) continue;
    const auto achieved =
        std::count_if(a->second.rewards.begin(), a->second.rewards.end(), [](float r) { return r >= 0.5f; });
    const auto unsure = std::count(a->second.rewards.begin(), a->second.rewards.end(), 0.5f);
    out.push_back({{"instruction", g.instruction},
                   {"hindsight", a->second.instruction},
                   {"achieved", achieved},
                   {"unsure", unsure}});
  }
  return out;
}

}  // namespace

int cut_jsonl(const std::string& path, const char* field, int64_t limit) {
  std::ifstream in(path);
  if (!in) return 0;
  std::vector<std::string> kept;
  int dropped = 0, n = 0;
  for (std::string line; std::getline(in, line);) {
    ++n;
    if (line.empty()) continue;
    int64_t v = 0;
    try {
      v = nlohmann::json::parse(line).at(field).get<int64_t>();
    } catch (const nlohmann::json::exception& e) {
      throw Error(path + ":" + std::to_string(n) + ": not a JSON line with an integer '" + field + "': " + e.what());
    }
    if (v > limit)
      ++dropped;
    else
      kept.push_back(std::move(line));
  }
  in.close();
  if (dropped == 0) return 0;
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    for (const auto& l : kept) out << l << "\n";
    if (!out.flush()) throw Error("cannot write " + tmp);
  }
  std::filesystem::rename(tmp, path);
  return dropped;
}

StepRecord describe_step(const std::vector<TrajectoryGroup>& groups, const StepBatch& batch,
                         const std::map<std::string, HindsightGroup>& answers, bool hindsight_run) {
  StepRecord r;
  r.groups = groups.size();
  r.hindsight_run = hindsight_run;
  for (const auto& g : groups)
    for (const auto& t : g.trajectories) {
      ++r.trajectories;
      r.successes += t.success;
      auto& [n, ok] = r.success_by_actor[g.actor_id];
      ++n;
      ok += t.success;
    }
  for (const auto& u : batch.groups) {
    r.groups_grpo += u.grpo;
    r.groups_hindsight += u.hindsight;
    // "missing": no answer came within the timeout (NOT_SELECTED is the relabeler's answer).
    if (hindsight_run) ++r.relabel[answers.count(u.group_id) ? to_string(u.status) : "missing"];
  }
  r.groups_kept = batch.groups_kept();
  if (hindsight_run) r.named = named_goals(groups, answers);
  r.samples_grpo = batch.orig_samples;
  r.samples_hindsight = batch.hind_samples;
  return r;
}

nlohmann::ordered_json StepRecord::to_json() const {
  const UpdateStats& us = update;
  nlohmann::ordered_json j;
  j["run_id"] = run_id;
  j["step"] = step;
  j["version"] = version;
  j["algorithm"] = algorithm;
  j["rollouts"] = rollouts;
  j["groups"] = groups;
  j["train_success"] = train_success();
  j["groups_kept"] = groups ? double(groups_kept) / groups : 0.0;
  j["groups_grpo"] = groups_grpo;
  j["groups_hindsight"] = groups_hindsight;
  j["relabel"] = relabel;
  if (hindsight_run) j["hindsight"] = named;
  j["samples_grpo"] = samples_grpo;
  j["samples_hindsight"] = samples_hindsight;
  j["dropped_stale"] = dropped_stale;
  j["refused"] = refused;
  j["foreign"] = foreign;
  j["malformed"] = malformed;
  j["refused_settings"] = refused_settings;
  j["collisions"] = collisions;
  j["answers_mismatched"] = answers_mismatched;
  j["lag_mean"] = lag_mean;
  j["lag_max"] = lag_max;
  j["groups_by_actor"] = groups_by_actor;
  nlohmann::ordered_json by_actor = nlohmann::ordered_json::object();
  for (const auto& [actor, tally] : success_by_actor) by_actor[actor] = double(tally.second) / tally.first;
  j["train_success_by_actor"] = by_actor;
  if (on_demand) {
    j["work_unwanted"] = work_unwanted;
    j["work_reassigned"] = work_reassigned;
    j["work_open"] = work_open;
  }
  j["loss"] = us.loss;
  j["loss_grpo"] = us.loss_grpo;
  j["loss_hindsight"] = us.loss_hindsight;
  j["loss_hindsight_capped"] = us.loss_hindsight_capped;
  j["kl"] = us.kl;
  if (critic) {
    j["loss_value"] = us.loss_value;
    j["value_explained_variance"] = us.value_explained_variance;
  }
  j["clip_frac_grpo"] = us.clip_frac_grpo;
  j["clip_frac_hindsight"] = us.clip_frac_hindsight;
  j["dual_clip_frac"] = us.dual_clip_frac;
  j["cap"] = cap;
  j["lambda"] = lambda;
  j["cap_bind_frac"] = us.cap_bind_frac;
  j["ratio_grpo_max_dev_first"] = us.ratio_grpo_max_dev_first;
  j["ratio_hindsight_q"] = {us.ratio_hindsight_q10, us.ratio_hindsight_q50, us.ratio_hindsight_q90};
  j["weight_hindsight_q"] = {us.weight_hindsight_q10, us.weight_hindsight_q50, us.weight_hindsight_q90};
  j["weight_cap_frac"] = us.weight_cap_frac;
  j["grad_norm"] = us.grad_norm;
  j["grad_norm_grpo"] = us.grad_norm_grpo;
  j["grad_norm_hindsight"] = us.grad_norm_hindsight;
  if (std::isfinite(us.grad_cosine))
    j["grad_cosine"] = us.grad_cosine;
  else
    j["grad_cosine"] = nullptr;  // a term without samples this step
  j["optimizer_steps"] = us.optimizer_steps;
  j["time_wait_s"] = wait_s;
  j["time_compute_s"] = compute_s;
  j["time_publish_s"] = publish_s;
  j["wall_s"] = wall_s;
  return j;
}

}  // namespace lfh::learner
