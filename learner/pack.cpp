#include "learner/pack.hpp"

#include <torch/torch.h>

#include <algorithm>
#include <cstring>

#include "common/error.hpp"

namespace lfh::learner {

StepTensors StepTensors::allocate(int64_t rows, const policy::Architecture& arch) {
  const int64_t side = arch.image_size;
  StepTensors t;
  t.frames = torch::empty({rows, side, side, 3}, torch::kUInt8);
  t.proprio = torch::empty({rows, arch.proprio_dim});
  t.actions = torch::empty({rows, arch.action_dim});
  t.logprob = torch::empty({rows});
  return t;
}

void check_step(const Step& s, const policy::Architecture& arch, const std::string& where) {
  const int side = arch.image_size;
  if (s.frame.encoding != ImageEncoding::RawRgb8 || s.frame.channels != 3 || s.frame.width != side ||
      s.frame.height != side || s.frame.data.size() != size_t(side) * side * 3)
    throw Error(where + ": the policy frame is not raw RGB " + std::to_string(side) + "x" + std::to_string(side) +
                " (got " + std::to_string(s.frame.width) + "x" + std::to_string(s.frame.height) + "x" +
                std::to_string(s.frame.channels) + ", encoding " + std::to_string(int(s.frame.encoding)) +
                "; an actor's frames are policy.image_size)");
  if (s.action.size() != size_t(arch.action_dim))
    throw Error(where + ": action has " + std::to_string(s.action.size()) + " components, the policy " +
                std::to_string(arch.action_dim));
  if (s.proprio.size() != size_t(arch.proprio_dim))
    throw Error(where + ": proprio has " + std::to_string(s.proprio.size()) + " components, the policy " +
                std::to_string(arch.proprio_dim));
}

std::string step_where(const TrajectoryGroup& g, size_t trajectory, size_t step) {
  return "group " + g.group_id + " trajectory " + std::to_string(trajectory) + " step " + std::to_string(step);
}

void check_group(const TrajectoryGroup& g, const policy::Architecture& arch) {
  for (size_t i = 0; i < g.trajectories.size(); ++i)
    for (size_t s = 0; s < g.trajectories[i].steps.size(); ++s)
      check_step(g.trajectories[i].steps[s], arch, step_where(g, i, s));
}

void StepTensors::put(int64_t row, const Step& s, const policy::Architecture& arch, const std::string& where) {
  check_step(s, arch, where);
  const size_t fb = s.frame.data.size();
  std::memcpy(frames.data_ptr<uint8_t>() + row * fb, s.frame.data.data(), fb);
  std::copy(s.proprio.begin(), s.proprio.end(), proprio.data_ptr<float>() + row * arch.proprio_dim);
  std::copy(s.action.begin(), s.action.end(), actions.data_ptr<float>() + row * arch.action_dim);
  logprob.data_ptr<float>()[row] = s.logprob;
}

}  // namespace lfh::learner
