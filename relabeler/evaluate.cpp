#include "relabeler/evaluate.hpp"

#include <spdlog/spdlog.h>

#include <cstdio>

#include "common/error.hpp"
#include "relabeler/rules.hpp"
#include "tasks/grammar.hpp"

namespace lfh::relabeler {
namespace {

int reward_row(float r) { return r >= 0.75f ? 2 : r >= 0.25f ? 1 : 0; }

double ratio(int a, int b) { return b ? double(a) / b : 0.0; }

}  // namespace

EvalReport evaluate(const std::vector<TrajectoryGroup>& groups, Backend& backend, Backend& truth, uint64_t seed) {
  EvalReport r;
  for (const auto& g : groups) {
    const int anchor = choose_anchor(g, seed);
    if (anchor < 0) continue;
    ++r.groups;
    const Proposal p = backend.propose(g, anchor);
    const Proposal t = truth.propose(g, anchor);
    if (p.kind == Proposal::Kind::Failed) {
      ++r.failed;
      continue;
    }
    const bool said_nothing = p.kind == Proposal::Kind::Nothing;
    const bool was_nothing = t.kind == Proposal::Kind::Nothing;
    r.nothing_tp += said_nothing && was_nothing;
    r.nothing_fp += said_nothing && !was_nothing;
    r.nothing_fn += !said_nothing && was_nothing;
    r.nothing_tn += !said_nothing && !was_nothing;
    if (said_nothing) continue;
    ++r.instructions;
    if (grammar_error(g, p.instruction)) continue;  // the relabeler's rule: invalid, not judged
    ++r.valid_instructions;
    const Scores truth_scores = truth.score(g, p.instruction);
    const Scores scores = backend.score(g, p.instruction);
    if (truth_scores.failed || scores.failed) {
      ++r.failed;
      continue;
    }
    r.true_instructions += truth_scores.rewards[anchor] >= 0.75f;
    for (size_t i = 0; i < scores.rewards.size() && i < truth_scores.rewards.size(); ++i)
      ++r.confusion[reward_row(scores.rewards[i])][truth_scores.rewards[i] >= 0.75f ? 1 : 0];
  }
  return r;
}

nlohmann::ordered_json to_json(const EvalReport& r) {
  nlohmann::ordered_json j;
  j["groups"] = r.groups;
  j["backend_failed"] = r.failed;
  j["nothing"] = {{"precision", ratio(r.nothing_tp, r.nothing_tp + r.nothing_fp)},
                  {"recall", ratio(r.nothing_tp, r.nothing_tp + r.nothing_fn)},
                  {"tp", r.nothing_tp},
                  {"fp", r.nothing_fp},
                  {"fn", r.nothing_fn},
                  {"tn", r.nothing_tn}};
  j["instructions"] = r.instructions;
  j["instruction_validity"] = ratio(r.valid_instructions, r.instructions);
  j["instruction_truth"] = ratio(r.true_instructions, r.valid_instructions);
  j["reward_confusion"] = {{"backend_no", {r.confusion[0][0], r.confusion[0][1]}},
                           {"backend_unsure", {r.confusion[1][0], r.confusion[1][1]}},
                           {"backend_yes", {r.confusion[2][0], r.confusion[2][1]}}};
  const int total = r.confusion[0][0] + r.confusion[0][1] + r.confusion[1][0] + r.confusion[1][1] + r.confusion[2][0] +
                    r.confusion[2][1];
  j["unsure_rate"] = ratio(r.confusion[1][0] + r.confusion[1][1], total);
  j["reward_agreement"] = ratio(r.confusion[0][0] + r.confusion[2][1], total);
  return j;
}

std::string to_text(const EvalReport& r) {
  const auto j = to_json(r);
  char buf[1024];
  std::snprintf(buf, sizeof buf,
                "groups with a failed anchor  %d (backend failed on %d)\n"
                "\"nothing\"   precision %.3f  recall %.3f  (tp %d fp %d fn %d tn %d)\n"
                "instructions %d: valid %.3f, true of the anchor %.3f\n"
                "rewards     truth:   no    yes\n"
                "  backend no       %5d  %5d\n"
                "  backend unsure   %5d  %5d\n"
                "  backend yes      %5d  %5d\n"
                "agreement %.3f, unsure rate %.3f\n",
                r.groups, r.failed, j["nothing"]["precision"].get<double>(), j["nothing"]["recall"].get<double>(),
                r.nothing_tp, r.nothing_fp, r.nothing_fn, r.nothing_tn, r.instructions,
                j["instruction_validity"].get<double>(), j["instruction_truth"].get<double>(), r.confusion[0][0],
                r.confusion[0][1], r.confusion[1][0], r.confusion[1][1], r.confusion[2][0], r.confusion[2][1],
                j["reward_agreement"].get<double>(), j["unsure_rate"].get<double>());
  return buf;
}

}  // namespace lfh::relabeler
