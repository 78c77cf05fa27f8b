#include "actor/rollout.hpp"

#include <algorithm>
#include <random>

#include <mujoco/mujoco.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "actor/expert.hpp"
#include "common/error.hpp"

namespace lfh::actor {
namespace {

Image raw_frame(const std::vector<uint8_t>& rgb, int size) {
  return {static_cast<uint16_t>(size), static_cast<uint16_t>(size), 3, ImageEncoding::RawRgb8, rgb};
}

Image jpeg_frame(Env& env, int size, int quality) {
  cv::Mat rgb(size, size, CV_8UC3);
  env.render(size, rgb.data);
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  std::vector<uint8_t> jpg;
  if (!cv::imencode(".jpg", bgr, jpg, {cv::IMWRITE_JPEG_QUALITY, quality}))
    throw Error("rollout: JPEG encoding failed");
  return {static_cast<uint16_t>(size), static_cast<uint16_t>(size), 3, ImageEncoding::Jpeg, std::move(jpg)};
}

}  // namespace

PrivilegedState privileged_state(Env& env, const tasks::WorldState& w) {
  PrivilegedState p;
  const mjData* d = env.sim().data();
  for (size_t i = 0; i < env.objects().size(); ++i) {
    const std::string& name = env.objects()[i];
    const int b = env.object_body(i);
    for (int k = 0; k < 3; ++k) p.object_pose.push_back(static_cast<float>(d->xpos[3 * b + k]));
    for (int k = 0; k < 4; ++k) p.object_pose.push_back(static_cast<float>(d->xquat[4 * b + k]));
    p.touching.push_back(w.touching.count(name) ? 1 : 0);
  }
  for (const auto& f : env.fixtures()) p.fixture_qpos.push_back(static_cast<float>(w.fixtures.at(f)));
  return p;
}

EnvPool::EnvPool(std::shared_ptr<const sim::Model> model, const EnvSpec& spec, const tasks::Thresholds& thresholds,
                 int k) {
  if (k < 1) throw Error("env pool: K must be at least 1, got " + std::to_string(k));
  for (int i = 0; i < k; ++i) envs_.push_back(std::make_unique<Env>(model, spec, thresholds));
}

EnvPool::EnvPool(const Tabletop& tabletop, const EnvSpec& spec, int k) {
  if (k < 1) throw Error("env pool: K must be at least 1, got " + std::to_string(k));
  for (int i = 0; i < k; ++i) envs_.push_back(std::make_unique<Env>(tabletop, spec));
}

void EnvPool::rollout(const tasks::Task& task, const InitialState& init, const BatchPolicy& policy,
                      const RolloutOptions& o, TrajectoryGroup& group) {
  const int k = size();
  std::vector<Observation> obs(k);
  std::vector<bool> running(k, true);
  group.trajectories.assign(k, {});
  group.scene_objects = envs_[0]->objects();
  group.fixture_joints = envs_[0]->fixtures();
  for (int i = 0; i < k; ++i) obs[i] = envs_[i]->reset(init, task.goal, task.max_steps);
  int step = 0;
  while (std::count(running.begin(), running.end(), true) > 0) {
    std::vector<int> ids;
    std::vector<const Observation*> batch;
    for (int i = 0; i < k; ++i)
      if (running[i]) {
        ids.push_back(i);
        batch.push_back(&obs[i]);
      }
    std::vector<std::array<float, sim::kActionDim>> actions(ids.size());
    std::vector<float> logprobs(ids.size(), 0.f);
    std::vector<std::array<float, sim::kActionDim>> executed;
    policy(PolicyInput{ids, batch, task.goal, envs_[0]->scene(), step, &executed}, actions, logprobs);
    if (!executed.empty() && executed.size() != ids.size())
      throw Error("rollout: the policy filled " + std::to_string(executed.size()) + " executed actions for " +
                  std::to_string(ids.size()) + " envs");
    for (size_t b = 0; b < ids.size(); ++b) {
      const int i = ids[b];
      Env& env = *envs_[i];
      Trajectory& t = group.trajectories[i];
      if (o.relabel_every > 0 && step % o.relabel_every == 0) {
        t.relabel_frames.push_back(jpeg_frame(env, o.relabel_size, o.jpeg_quality));
        t.relabel_frame_steps.push_back(static_cast<uint32_t>(step));
      }
      Step s;
      s.frame = raw_frame(obs[i].rgb, env.spec().image_size);
      s.proprio.assign(obs[i].proprio.begin(), obs[i].proprio.end());
      s.action.assign(actions[b].begin(), actions[b].end());  // the raw sample, before the env clips it
      s.logprob = logprobs[b];
      s.state = privileged_state(env, obs[i].world);
      t.steps.push_back(std::move(s));
      const StepResult r = env.step(executed.empty() ? actions[b].data() : executed[b].data(), &obs[i]);
      if (r.done) {
        running[i] = false;
        t.reward = r.reward;
        t.success = r.success;
        t.termination = r.termination;
        t.final_state = privileged_state(env, obs[i].world);
        // The final frame, so the relabeler sees how the episode ended.
        if (o.relabel_every > 0) {
          t.relabel_frames.push_back(jpeg_frame(env, o.relabel_size, o.jpeg_quality));
          t.relabel_frame_steps.push_back(static_cast<uint32_t>(step + 1));
        }
      }
    }
    ++step;
  }
}

BatchPolicy expert_policy(int k, const sim::ControllerConfig& controller, double noise, uint64_t seed) {
  auto experts = std::make_shared<std::vector<Expert>>();
  auto rng = std::make_shared<std::mt19937_64>(seed);
  return [experts, k, controller, noise, rng](const PolicyInput& in,
                                              std::vector<std::array<float, sim::kActionDim>>& actions,
                                              std::vector<float>& logprobs) {
    if (in.step == 0) experts->assign(k, Expert(in.goal, in.scene));
    for (size_t b = 0; b < in.obs.size(); ++b) {
      actions[b] = (*experts)[in.env_ids[b]].act(*in.obs[b], controller);
      logprobs[b] = 0.f;  // a scripted expert has no distribution
    }
    if (noise > 0 && in.executed) {
      std::normal_distribution<float> normal(0.f, static_cast<float>(noise));
      *in.executed = actions;
      for (auto& a : *in.executed)
        for (int c = 0; c < 3; ++c) a[c] = std::clamp(a[c] + normal(*rng), -1.f, 1.f);
    }
  };
}

}  // namespace lfh::actor
