#include "actor/robot/sim_robot.hpp"

#include <mujoco/mujoco.h>
#include <opencv2/imgproc.hpp>

#include <thread>

#include "common/error.hpp"

namespace lfh::robot {
namespace {

class SimView : public View {
 public:
  SimView(SimRobot& robot, std::string name, int camera) : robot_(robot), name_(std::move(name)), camera_(camera) {}
  std::string name() const override { return name_; }
  cv::Mat square(int size) override { return robot_.render(camera_, size); }

 private:
  SimRobot& robot_;
  std::string name_;
  int camera_;
};

}  // namespace

SimRobot::SimRobot(const actor::Tabletop& scene, actor::EnvSpec spec, const tasks::Suite& suite, tasks::Task task,
                   SimRobotOptions options)
    : spec_(std::move(spec)), suite_(suite), task_(std::move(task)), options_(options), model_(scene.model) {
  if (options_.episode_steps < 1) throw Error("sim robot: an episode needs at least one control period");
  spec_.end_on_success = false;  // a lab episode runs its whole length
  task_.max_steps = options_.episode_steps;
  env_ = std::make_unique<actor::Env>(model_, spec_, scene.thresholds);
  const mjModel* m = model_->get();
  for (int j = 1; j <= 7; ++j) {
    const int id = model_->joint("joint" + std::to_string(j));
    arm_qpos_.push_back(m->jnt_qposadr[id]);
    limits_.lower.push_back(m->jnt_range[2 * id]);
    limits_.upper.push_back(m->jnt_range[2 * id + 1]);
  }
}

SimRobot::~SimRobot() = default;

RobotState SimRobot::state() {
  RobotState s;
  for (int k = 0; k < 3; ++k) s.ee_position[k] = obs_.proprio[k];
  s.gripper_width = obs_.proprio[3];
  const mjData* d = env_->sim().data();
  for (int a : arm_qpos_) s.joints.push_back(d->qpos[a]);
  s.moving_allowed = !halted_;
  return s;
}

std::string SimRobot::command(const Command& c) {
  if (halted_) return "halted";
  if (over_) return "the episode's time is up";
  // Back to the controller's units: the Safety layer already limited the metres.
  const double scale = spec_.controller.max_delta;
  const float a[4] = {static_cast<float>(c.delta[0] / scale), static_cast<float>(c.delta[1] / scale),
                      static_cast<float>(c.delta[2] / scale), c.close_gripper ? -1.f : 1.f};
  const actor::StepResult r = env_->step(a, &obs_);
  if (options_.speed > 0) {
    tick_ += std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(1.0 / (control_hz() * options_.speed)));
    std::this_thread::sleep_until(tick_);
  }
  if (!r.done) return "";
  over_ = true;
  verdict_ = r.success;
  // The time being up is the episode's normal end, not a fault; an unstable sim is.
  return r.termination == "success" || r.termination == "timeout" ? "" : r.termination;
}

void SimRobot::reset() {
  const int n = suite_.initial_states;
  obs_ = env_->reset(suite_.initial_state(task_, ((next_init_ % n) + n) % n), task_.goal, options_.episode_steps);
  halted_ = false;
  over_ = verdict_ = false;
  tick_ = std::chrono::steady_clock::now();
}

std::unique_ptr<View> SimRobot::view(const std::string& camera) {
  const char* id = camera == "third_person" ? "agentview" : camera == "wrist" ? "wrist" : nullptr;
  if (!id) throw Error("sim robot: no simulated camera '" + camera + "' (third_person, wrist)");
  return std::make_unique<SimView>(*this, camera, model_->camera(id));
}

cv::Mat SimRobot::render(int camera_id, int size) {
  auto& r = renderers_[size];
  if (!r) r = std::make_unique<sim::Renderer>(*model_, size, size);
  cv::Mat rgb(size, size, CV_8UC3), bgr;
  r->render(env_->sim().data(), camera_id, rgb.data);
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  return bgr;
}

}  // namespace lfh::robot
