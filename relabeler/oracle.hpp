// The oracle backend (sim only): names what the anchor achieved from its privileged state, in
// the task grammar's words, and scores by judging that goal on each trajectory's final state.
// "Nothing" when the gripper touched no object and no fixture changed state. Optional seeded noise (a rate of wrong
// descriptions, a rate of flipped rewards, a judge whose errors grow near thresholds, an unsure
// band there) stands in for an imperfect VLM.
#pragma once

#include "common/config.hpp"
#include "relabeler/backend.hpp"
#include "tasks/grammar.hpp"
#include "tasks/predicates.hpp"

namespace lfh::relabeler {

class OracleBackend : public Backend {
 public:
  OracleBackend(tasks::Thresholds thresholds, OracleConfig config, uint64_t seed, PromptParts parts = {});
  std::string name() const override { return "oracle"; }
  Proposal propose(const TrajectoryGroup& group, int anchor) override;
  Scores score(const TrajectoryGroup& group, const std::string& instruction) override;
  Proposal rephrase(const TrajectoryGroup& group) override;

 private:
  tasks::Thresholds thresholds_;
  OracleConfig config_;
  uint64_t seed_;
  PromptParts parts_;
  Proposal guess(const TrajectoryGroup& group, const std::string& why);
};

// The VLM-like judge's chance of answering a 1/0 reward wrongly at this margin from the
// threshold: 0.5 * exp(-|margin| / scale), 0 with scale 0. A judge that sees the final frame
// cannot tell an outcome a few pixels from the threshold from one just across it.
double judge_error(double margin, double scale);

// Every goal the grammar can state about the scene's objects that the trajectory achieved
// (judged on its final state) and that did not already hold at its start, most salient first:
// In, On, Open/Closed, Lifted, Pushed, Near; among equals the larger margin. Goals on objects
// count only if the gripper touched the object; a fixture's whenever it changed state.
std::vector<tasks::Goal> achieved_goals(const TrajectoryGroup& group, size_t trajectory, const tasks::Thresholds& t);

}  // namespace lfh::relabeler
