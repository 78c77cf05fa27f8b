// What a relabeling backend does for one group: look at the anchor trajectory and name what
// it achieved (or say it did nothing), then score every trajectory of the group under that one
// instruction. The oracle reads the sim's privileged state; the openai backend asks a VLM.
// Backends are called from several worker threads at once and must be thread-safe.
#pragma once

#include <string>
#include <vector>

#include "common/messages.hpp"

namespace lfh::relabeler {

struct Proposal {
  enum class Kind { Instruction, Nothing, Failed };
  Kind kind = Kind::Failed;
  std::string instruction;  // Kind::Instruction
  std::string reasoning;    // the backend's explanation (audit)
  std::string error;        // Kind::Failed: what went wrong, with the raw answer where there is one
  int queries = 1;
};

struct Scores {
  bool failed = false;
  std::vector<float> rewards;  // 1 yes, 0.5 unsure, 0 no; one per trajectory
  std::string reasoning;
  std::string error;
  int queries = 0;
};

class Backend {
 public:
  virtual ~Backend() = default;
  virtual std::string name() const = 0;
  virtual Proposal propose(const TrajectoryGroup& group, int anchor) = 0;
  virtual Scores score(const TrajectoryGroup& group, const std::string& instruction) = 0;
  // Another wording of the group's own instruction (the rephrase-only ablation).
  virtual Proposal rephrase(const TrajectoryGroup& group) = 0;
};

}  // namespace lfh::relabeler
