#include "actor/env.hpp"

#include <mujoco/mujoco.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>

#include "common/data_files.hpp"
#include "common/error.hpp"

namespace lfh::actor {
namespace {
const tasks::Scene& tabletop_scene() {
  static const tasks::Scene s = tasks::load_scene("tabletop");
  return s;
}
}  // namespace

const std::map<std::string, double>& Env::footprints() { return tabletop_scene().footprints; }

tasks::SceneVocabulary Env::tabletop_vocabulary() { return tabletop_scene().vocabulary(); }

Tabletop load_tabletop(const std::string& scene_name) {
  tasks::Scene scene = tasks::load_scene(scene_name);
  auto model = std::make_shared<const sim::Model>(data_dir(DataKind::Assets) + "/" + scene.model);
  for (const auto& o : scene.objects)
    if (mj_name2id(model->get(), mjOBJ_BODY, o.c_str()) < 0 || mj_name2id(model->get(), mjOBJ_JOINT, o.c_str()) < 0)
      throw Error(scene.file + ": object '" + o + "' is no body with a joint of that name in " + scene.model);
  for (const auto& f : scene.fixtures)
    if (mj_name2id(model->get(), mjOBJ_JOINT, f.c_str()) < 0)
      throw Error(scene.file + ": fixture '" + f + "' is no joint of " + scene.model);
  return {std::move(model), tasks::load_thresholds(data_dir(DataKind::Tasks) + "/predicates.yaml"), std::move(scene)};
}

Env::Env(std::shared_ptr<const sim::Model> model, EnvSpec spec, tasks::Thresholds thresholds)
    : Env(std::move(model), std::move(spec), std::move(thresholds), tabletop_scene()) {}

Env::Env(std::shared_ptr<const sim::Model> model, EnvSpec spec, tasks::Thresholds thresholds, tasks::Scene scene)
    : model_(std::move(model)),
      scene_(std::move(scene)),
      spec_(std::move(spec)),
      thresholds_(std::move(thresholds)),
      sim_(model_),
      controller_(*model_, spec_.controller),
      camera_(model_->camera(spec_.camera)),
      objects_(scene_.objects),
      fixtures_(scene_.fixtures) {
  renderer_ = std::make_unique<sim::Renderer>(*model_, spec_.image_size, spec_.image_size);
  for (const auto& o : objects_) {
    object_bodies_.push_back(model_->body(o));
    object_joints_.push_back(model_->joint(o));
  }
  for (const auto& f : fixtures_) {
    fixture_joints_.push_back(model_->joint(f));
    fixture_handles_.push_back(mj_name2id(model_->get(), mjOBJ_SITE, (f + " handle").c_str()));  // -1: none
  }
  pad_left_ = mj_name2id(model_->get(), mjOBJ_GEOM, "pad_left");
  pad_right_ = mj_name2id(model_->get(), mjOBJ_GEOM, "pad_right");
  finger_left_joint_ = model_->joint("finger_left");
  grip_site_ = mj_name2id(model_->get(), mjOBJ_SITE, "grip");
  if (pad_left_ < 0 || pad_right_ < 0) throw Error("env: the scene has no finger pad geoms");
  for (const char* b : {"hand", "finger_left", "finger_right"}) gripper_bodies_.push_back(model_->body(b));
  if (grip_site_ < 0) throw Error("env: the scene has no 'grip' site");
}

Observation Env::reset(const InitialState& init, const tasks::Goal& goal, int max_steps) {
  const mjModel* m = model_->get();
  sim_.reset_to_key("home");
  mjData* d = sim_.data();
  for (const auto& [name, xyyaw] : init.objects) {
    const auto it = std::find(objects_.begin(), objects_.end(), name);
    if (it == objects_.end()) throw Error("env: initial state names '" + name + "', which is not in the scene");
    const int j = object_joints_[it - objects_.begin()];
    double* q = d->qpos + m->jnt_qposadr[j];
    q[0] = xyyaw[0];
    q[1] = xyyaw[1];
    q[3] = std::cos(xyyaw[2] / 2);
    q[4] = q[5] = 0;
    q[6] = std::sin(xyyaw[2] / 2);
  }
  for (const auto& [name, pos] : init.fixtures) {
    const auto it = std::find(fixtures_.begin(), fixtures_.end(), name);
    if (it == fixtures_.end())
      throw Error("env: initial state names fixture '" + name + "', which is not in the scene");
    d->qpos[m->jnt_qposadr[fixture_joints_[it - fixtures_.begin()]]] = pos;
  }
  mj_forward(m, d);
  if (init.gripper) {
    const auto& p = *init.gripper;
    const std::string where = "env: the gripper cannot start at [" + std::to_string(p[0]) + ", " +
                              std::to_string(p[1]) + ", " + std::to_string(p[2]) + "]: ";
    const auto& lo = spec_.controller.workspace_min;
    const auto& hi = spec_.controller.workspace_max;
    for (int k = 0; k < 3; ++k)
      if (p[k] < lo[k] || p[k] > hi[k]) throw Error(where + "outside the controller's workspace");
    // Placed before the settle, so the settle also lets the fingers and any contact come to rest.
    const double miss = controller_.place(sim_, p, !init.gripper_closed);
    if (miss > 0.01)  // the damped IK leaves mm near the table; a start pose needs no better
      throw Error(where + "the arm gets within " + std::to_string(miss) + " m of it");
  }
  if (!sim_.step(static_cast<int>(spec_.settle_s / m->opt.timestep)))
    throw Error("env: the initial state is unstable: " + sim_.instability());
  controller_.reset(sim_);
  touched_.clear();
  goal_ = goal;
  steps_ = 0;
  max_steps_ = max_steps > 0 ? max_steps : spec_.max_steps;
  warned_action_ = false;
  initial_ = world();
  return observe(initial_);
}

StepResult Env::step(const float* action, Observation* next) {
  StepResult r;
  float a[sim::kActionDim];
  r.check = controller_.check_action(action, a);
  if ((r.check.refused || r.check.clipped) && !warned_action_) {
    warned_action_ = true;  // once per episode
    // A Gaussian policy's samples leave [-1, 1] routinely: clipping is a debug line, a
    // non-finite action (a broken policy) a warning.
    spdlog::log(r.check.refused ? spdlog::level::warn : spdlog::level::debug,
                "env: action [{}, {}, {}, {}] {} at step {} (further ones this episode not logged)", action[0],
                action[1], action[2], action[3], r.check.refused ? "is not finite: held still" : "clipped to [-1, 1]",
                steps_);
  }
  ++steps_;
  // Contact is sampled after every chunk of physics steps, not only at the observation: a push
  // touches the cube during the control period and may have let go by its end.
  touched_.clear();
  if (!controller_.apply(sim_, a, [this] { add_contacts(touched_); })) {
    r.done = true;
    r.termination = sim_.instability();
    spdlog::warn("env: episode ended at step {}: {}", steps_, r.termination);
    if (next) *next = observe(world());
    return r;
  }
  tasks::WorldState w = world();  // once per step: judged here, then handed to the observation
  const tasks::Judgement j = tasks::judge(goal_, initial_, w, thresholds_);
  const bool time_up = steps_ >= max_steps_;
  if (j.holds && (spec_.end_on_success || time_up)) {
    r.done = r.success = true;
    r.reward = 1.f;
    r.termination = "success";
  } else if (time_up) {
    r.done = true;
    r.termination = "timeout";
    if (spec_.progress_reward) r.reward = static_cast<float>(tasks::progress(goal_, initial_, w, thresholds_));
  }
  if (next) *next = observe(std::move(w));
  return r;
}

int Env::object_body(size_t k) const { return object_bodies_.at(k); }

void Env::add_contacts(std::set<std::string>& out) const {
  const mjModel* m = model_->get();
  const mjData* d = sim_.data();
  for (int c = 0; c < d->ncon; ++c) {
    const mjContact& con = d->contact[c];
    // Any part of the gripper counts (pads, fingers, hand): a push with closed fingers is
    // contact as much as a grasp is.
    int other = -1;
    if (is_gripper(m->geom_bodyid[con.geom1]))
      other = con.geom2;
    else if (is_gripper(m->geom_bodyid[con.geom2]))
      other = con.geom1;
    if (other < 0) continue;
    const int body = m->geom_bodyid[other];
    for (size_t k = 0; k < objects_.size(); ++k)
      if (object_bodies_[k] == body) out.insert(objects_[k]);
  }
}

tasks::WorldState Env::world() const {
  const mjModel* m = model_->get();
  const mjData* d = sim_.data();
  tasks::WorldState w;
  for (size_t k = 0; k < objects_.size(); ++k) {
    const double* p = d->xpos + 3 * object_bodies_[k];
    w.objects[objects_[k]] = {p[0], p[1], p[2]};
  }
  for (size_t k = 0; k < fixtures_.size(); ++k) w.fixtures[fixtures_[k]] = d->qpos[m->jnt_qposadr[fixture_joints_[k]]];
  add_contacts(w.touching);
  w.touching.insert(touched_.begin(), touched_.end());
  return w;
}

Observation Env::observe(tasks::WorldState w) {
  Observation o;
  o.rgb.resize(static_cast<size_t>(3) * spec_.image_size * spec_.image_size);
  renderer_->render(sim_.data(), camera_, o.rgb.data());
  const mjData* d = sim_.data();
  for (int k = 0; k < 3; ++k) o.proprio[k] = static_cast<float>(d->site_xpos[3 * grip_site_ + k]);
  o.proprio[3] = static_cast<float>(2 * d->qpos[model_->get()->jnt_qposadr[finger_left_joint_]]);
  for (size_t k = 0; k < fixtures_.size(); ++k)
    if (fixture_handles_[k] >= 0) {
      const double* h = d->site_xpos + 3 * fixture_handles_[k];
      o.handles[fixtures_[k]] = {h[0], h[1], h[2]};
    }
  o.world = std::move(w);
  return o;
}

void Env::render(int size, uint8_t* rgb) {
  if (!big_renderer_ || big_renderer_->width() != size)
    big_renderer_ = std::make_unique<sim::Renderer>(*model_, size, size);
  big_renderer_->render(sim_.data(), camera_, rgb);
}

}  // namespace lfh::actor
