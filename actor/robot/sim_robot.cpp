#include "actor/robot/sim_robot.hpp"

#include <mujoco/mujoco.h>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <thread>

#include "common/error.hpp"

namespace lfh::robot {
namespace {

constexpr double kHomeTolerance = 0.01;  // rad per joint: "at home"
constexpr double kHomeSpeed = 0.5;       // rad/s, the largest joint's mean speed while homing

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

cv::Mat to_bgr(const cv::Mat& rgb) {
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  return bgr;
}

}  // namespace

// The live views' camera: its own mjData (the published joint positions, kinematics only) and
// renderers, all made and used on the one thread that calls square().
class LiveSimView : public View {
 public:
  LiveSimView(SimRobot& robot, std::string name, int camera)
      : robot_(robot), name_(std::move(name)), camera_(camera), sim_(robot.model_) {}
  std::string name() const override { return name_; }
  cv::Mat square(int size) override {
    const mjModel* m = robot_.model_->get();
    mjData* d = sim_.data();
    {
      std::lock_guard lock(robot_.shown_mutex_);
      std::copy(robot_.shown_qpos_.begin(), robot_.shown_qpos_.end(), d->qpos);
    }
    mj_kinematics(m, d);
    mj_camlight(m, d);
    auto& r = renderers_[size];
    if (!r) r = std::make_unique<sim::Renderer>(*robot_.model_, size, size);
    cv::Mat rgb(size, size, CV_8UC3);
    r->render(d, camera_, rgb.data);
    return to_bgr(rgb);
  }

 private:
  SimRobot& robot_;
  std::string name_;
  int camera_;
  sim::Sim sim_;
  std::map<int, std::unique_ptr<sim::Renderer>> renderers_;
};

SimRobot::SimRobot(const actor::Tabletop& scene, actor::EnvSpec spec, const tasks::Suite& suite, tasks::Task task,
                   SimRobotOptions options)
    : spec_(std::move(spec)), suite_(suite), task_(std::move(task)), options_(options), model_(scene.model) {
  if (options_.episode_steps < 1) throw Error("sim robot: an episode needs at least one control period");
  spec_.end_on_success = false;  // a lab episode runs its whole length
  task_.max_steps = options_.episode_steps;
  env_ = std::make_unique<actor::Env>(scene, spec_);
  const mjModel* m = model_->get();
  for (int j = 1; j <= 7; ++j) {
    const int id = model_->joint("joint" + std::to_string(j));
    arm_qpos_.push_back(m->jnt_qposadr[id]);
    arm_dof_.push_back(m->jnt_dofadr[id]);
    limits_.lower.push_back(m->jnt_range[2 * id]);
    limits_.upper.push_back(m->jnt_range[2 * id + 1]);
  }
  // The arm starts home in the first initial state's scene, as a lab's arm starts the day.
  // Home is where a reset leaves the arm (the keyframe after the settle, which the controller
  // holds at the grip point and lets drift in the arm's null space), so a begin_episode() after
  // homing moves nothing.
  obs_ = env_->reset(suite_.initial_state(task_, 0), task_.goal, options_.episode_steps);
  home_ = arm_joints();
  publish_pose();
}

SimRobot::~SimRobot() = default;

RobotState SimRobot::state() {
  const mjModel* m = model_->get();
  const mjData* d = env_->sim().data();
  RobotState s;
  const int grip = mj_name2id(m, mjOBJ_SITE, "grip");
  for (int k = 0; k < 3; ++k) s.ee_position[k] = d->site_xpos[3 * grip + k];
  s.gripper_width = 2 * d->qpos[m->jnt_qposadr[model_->joint("finger_left")]];
  s.joints = arm_joints();
  s.moving_allowed = !halted_ && fault().empty();
  return s;
}

std::vector<double> SimRobot::arm_joints() const {
  const mjData* d = env_->sim().data();
  std::vector<double> q;
  for (int a : arm_qpos_) q.push_back(d->qpos[a]);
  return q;
}

std::string SimRobot::begin_episode() {
  if (const std::string f = fault(); !f.empty()) return "the arm has a fault (" + f + "): recover first";
  if (!at_home()) return "the arm is not at its home pose: move it home first";
  const int n = suite_.initial_states;
  // The scene the person arranged: the objects of the group's initial state, the arm at home
  // (where it already is).
  obs_ = env_->reset(suite_.initial_state(task_, ((next_init_ % n) + n) % n), task_.goal, options_.episode_steps);
  halted_ = false;
  in_episode_ = true;
  over_ = verdict_ = false;
  tick_ = std::chrono::steady_clock::now();  // the episode's clock starts now, not at the last reset
  publish_pose();
  return "";
}

std::string SimRobot::command(const Command& c) {
  if (halted_) return "halted";
  if (const std::string f = fault(); !f.empty()) return f;
  if (!in_episode_) return "no episode is running";
  if (over_) return "the episode's time is up";
  // Back to the controller's units: the Safety layer already limited the metres.
  const double scale = spec_.controller.max_delta;
  const float a[4] = {static_cast<float>(c.delta[0] / scale), static_cast<float>(c.delta[1] / scale),
                      static_cast<float>(c.delta[2] / scale), c.close_gripper ? -1.f : 1.f};
  const actor::StepResult r = env_->step(a, &obs_);
  ++moves_;
  publish_pose();
  pace();
  if (!r.done) return "";
  over_ = true;
  verdict_ = r.success;
  // The time being up is the episode's normal end, not a fault; an unstable sim is.
  return r.termination == "success" || r.termination == "timeout" ? "" : r.termination;
}

void SimRobot::pace() {
  if (options_.speed <= 0) return;
  tick_ += std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(1.0 / (control_hz() * options_.speed)));
  std::this_thread::sleep_until(tick_);
}

std::string SimRobot::fault() {
  std::lock_guard lock(fault_mutex_);
  return fault_;
}

void SimRobot::inject_fault(const std::string& why) {
  {
    std::lock_guard lock(fault_mutex_);
    fault_ = why;
  }
  halted_ = true;
}

std::string SimRobot::recover() {
  std::lock_guard lock(fault_mutex_);
  fault_.clear();  // the arm stays where it is, and halted until the person's next action
  return "";
}

std::string SimRobot::home(const std::function<void()>& tick) {
  if (const std::string f = fault(); !f.empty()) return "the arm has a fault (" + f + "): recover first";
  in_episode_ = false;
  halted_ = false;  // the person asked for this motion
  const std::vector<double> q0 = arm_joints();
  double longest = 0;
  for (size_t j = 0; j < q0.size(); ++j) longest = std::max(longest, std::abs(home_[j] - q0[j]));
  const int periods = std::max(1, static_cast<int>(std::ceil(longest / kHomeSpeed * control_hz())));
  const mjModel* m = model_->get();
  mjData* d = env_->sim().data();
  tick_ = std::chrono::steady_clock::now();
  for (int p = 1; p <= periods; ++p) {
    if (halted_) return "halted";
    if (const std::string f = fault(); !f.empty()) return f;
    const double a = 0.5 * (1 - std::cos(M_PI * p / periods));  // a cosine profile, as the FR3's
    for (size_t j = 0; j < q0.size(); ++j) {
      d->qpos[arm_qpos_[j]] = q0[j] + a * (home_[j] - q0[j]);
      d->qvel[arm_dof_[j]] = 0;
    }
    mj_forward(m, d);
    ++moves_;
    publish_pose();
    tick();
    pace();
  }
  return "";
}

bool SimRobot::at_home() {
  const std::vector<double> q = arm_joints();
  for (size_t j = 0; j < q.size(); ++j)
    if (std::abs(q[j] - home_[j]) > kHomeTolerance) return false;
  return true;
}

void SimRobot::publish_pose() {
  const mjData* d = env_->sim().data();
  std::lock_guard lock(shown_mutex_);
  shown_qpos_.assign(d->qpos, d->qpos + model_->get()->nq);
}

std::unique_ptr<View> SimRobot::view(const std::string& camera) {
  const char* id = camera == "third_person" ? "agentview" : camera == "wrist" ? "wrist" : nullptr;
  if (!id) throw Error("sim robot: no simulated camera '" + camera + "' (third_person, wrist)");
  return std::make_unique<SimView>(*this, camera, model_->camera(id));
}

std::unique_ptr<View> SimRobot::live_view(const std::string& camera) {
  const char* id = camera == "third_person" ? "agentview" : camera == "wrist" ? "wrist" : nullptr;
  if (!id) throw Error("sim robot: no simulated camera '" + camera + "' (third_person, wrist)");
  return std::make_unique<LiveSimView>(*this, camera, model_->camera(id));
}

cv::Mat SimRobot::render(int camera_id, int size) {
  auto& r = renderers_[size];
  if (!r) r = std::make_unique<sim::Renderer>(*model_, size, size);
  cv::Mat rgb(size, size, CV_8UC3);
  r->render(env_->sim().data(), camera_id, rgb.data);
  return to_bgr(rgb);
}

}  // namespace lfh::robot
