#include "actor/expert.hpp"

#include <algorithm>
#include <cmath>

#include "actor/env.hpp"
#include "common/error.hpp"

namespace lfh::actor {
namespace {

using tasks::Pred;
using tasks::Vec3;

constexpr double kHover = 0.10;           // above the object before descending, m
constexpr double kCarry = 0.16;           // carrying height, m
constexpr double kReached = 0.012;        // a waypoint counts as reached within this, m
constexpr double kAligned = 0.006;        // horizontal error allowed before going down, m
constexpr double kPushHeight = 0.022;     // grip site height while pushing, m (fingertips ~1.7 cm up)
constexpr double kPushClearance = 0.026;  // fingers go down this far beyond the object's footprint, m
constexpr int kGripSteps = 4;             // control steps to close or open the gripper
// Drawers (this scene's open toward the robot, along -x): the closed fingers go down into the gap
// between the bar handle and the panel and pull, or push the bar from the front.
constexpr double kPull = 0.13;         // pull this far past the handle's start, m
constexpr double kBarOffset = 0.027;   // the bar's centre, -x of the handle site, m
constexpr double kFingerHalf = 0.008;  // the fingers' half thickness along x, m

Vec3 grip(const Observation& o) { return {o.proprio[0], o.proprio[1], o.proprio[2]}; }

double dist(const Vec3& a, const Vec3& b) { return std::hypot(std::hypot(a[0] - b[0], a[1] - b[1]), a[2] - b[2]); }

// Height of a held object's centre that places it on / in a receptacle, above that receptacle's origin.
double place_height(Pred p) { return p == Pred::In ? 0.045 : 0.045; }

}  // namespace

Expert::Expert(const tasks::Goal& goal, const tasks::Scene& scene) : goal_(goal) {
  if (goal.pred != Pred::Open && goal.pred != Pred::Closed) footprint_ = scene.footprint(goal.object);
  switch (goal.pred) {
    case Pred::Lifted:
    case Pred::On:
    case Pred::In:
    case Pred::Pushed:
    case Pred::Near:
    case Pred::Open:
    case Pred::Closed:
      break;
    default:
      throw Error(std::string("expert: no scripted plan for ") + tasks::to_string(goal.pred) + " yet");
  }
}

std::array<float, sim::kActionDim> Expert::act(const Observation& o, const sim::ControllerConfig& c) {
  const Vec3 g = grip(o);
  const bool on_fixture = goal_.pred == Pred::Open || goal_.pred == Pred::Closed;
  const Vec3 x = on_fixture ? g : o.world.objects.at(goal_.object);  // the object moved (not for fixtures)
  Vec3 aim = g;
  bool open = true;
  bool advance = false;

  auto toward = [&](const Vec3& w, bool gripper_open) {
    aim = w;
    open = gripper_open;
    advance = dist(g, w) < kReached;
  };
  // Going down onto something: first line up above it, so the fingers do not land on it.
  auto descend = [&](const Vec3& w, bool gripper_open) {
    const double off = std::hypot(w[0] - g[0], w[1] - g[1]);
    toward(off > kAligned ? Vec3{w[0], w[1], g[2]} : w, gripper_open);
    if (off > kAligned) advance = false;
  };
  auto hold = [&](bool gripper_open) {
    aim = g;
    open = gripper_open;
    advance = ++wait_ >= kGripSteps;
  };

  // Going over to a hover point from low down (a suite's gripper start beside an object): rise
  // in place first, so the fingers do not drag what they start next to.
  auto hover_at = [&](const Vec3& w, bool gripper_open) {
    if (g[2] < w[2] - 0.03) {
      toward({g[0], g[1], w[2]}, gripper_open);
      advance = false;
    } else {
      toward(w, gripper_open);
    }
  };

  const bool pick_family = goal_.pred == Pred::Lifted || goal_.pred == Pred::On || goal_.pred == Pred::In;
  if (on_fixture) {
    const auto it = o.handles.find(goal_.object);
    if (it == o.handles.end()) throw Error("expert: fixture '" + goal_.object + "' has no handle site");
    const Vec3 h = it->second;
    if (!anchored_) {  // where the pull or push ends, fixed when the plan starts
      const double opening = o.world.fixtures.at(goal_.object);
      const double front = h[0] - kBarOffset - 0.005 - kFingerHalf;  // fingers just in front of the bar
      anchor_ = goal_.pred == Pred::Open ? Vec3{h[0] - kPull, h[1], h[2]}
                                         : Vec3{front + opening + 0.01, h[1], h[2]};  // bar back to closed, +1 cm
      start_ = goal_.pred == Pred::Open ? Vec3{h[0], h[1], h[2]} : Vec3{front - 0.01, h[1], h[2]};
      anchored_ = true;
    }
    switch (phase_) {
      case 0:
        hover_at({start_[0], start_[1], start_[2] + kHover}, false);
        break;
      case 1:
        descend(start_, false);
        break;
      case 2:
        toward(anchor_, false);
        break;
      case 3:  // open: centre in the gap before rising, so the fingers touch neither bar nor panel
        if (goal_.pred == Pred::Open)
          toward({h[0], h[1], h[2]}, false);
        else
          toward({g[0] - 0.03, g[1], g[2]}, false);
        break;
      default:
        toward({g[0], g[1], h[2] + kHover}, false);
    }
  } else if (pick_family) {
    switch (phase_) {
      case 0:
        hover_at({x[0], x[1], x[2] + kHover}, true);
        break;
      case 1:
        descend({x[0], x[1], x[2]}, true);
        break;
      case 2:
        hold(false);
        break;
      case 3:
        toward({g[0], g[1], kCarry}, false);
        break;
      default:
        if (goal_.pred == Pred::Lifted) {
          toward({g[0], g[1], kCarry}, false);
          break;
        }
        const Vec3 y = o.world.objects.at(goal_.target);
        if (phase_ == 4)
          toward({y[0], y[1], kCarry}, false);
        else if (phase_ == 5)
          descend({y[0], y[1], y[2] + place_height(goal_.pred)}, false);
        else if (phase_ == 6)
          hold(true);
        else
          toward({y[0], y[1], kCarry}, true);
    }
  } else {
    // Push along a direction (Pushed) or toward a target (Near), fingers closed, at the
    // object's height, starting behind it.
    if (!anchored_) {
      Vec3 u{0, 0, 0};
      double travel = 0.11;
      if (goal_.pred == Pred::Pushed) {
        if (goal_.direction == tasks::Direction::Left) u = {0, 1, 0};
        if (goal_.direction == tasks::Direction::Right) u = {0, -1, 0};
        if (goal_.direction == tasks::Direction::Forward) u = {1, 0, 0};
        if (goal_.direction == tasks::Direction::Back) u = {-1, 0, 0};
      } else {
        const Vec3 y = o.world.objects.at(goal_.target);
        const double d = std::hypot(y[0] - x[0], y[1] - x[1]);
        u = {(y[0] - x[0]) / d, (y[1] - x[1]) / d, 0};
        travel = std::max(0.0, d - 0.075) + 0.03;  // stop with ~7.5 cm between centres, short of the target
      }
      // Down beside the footprint, not onto it: a bowl or a plate is wider than a cube.
      const double standoff = footprint_ + kPushClearance;
      anchor_ = {x[0] - standoff * u[0], x[1] - standoff * u[1], x[2]};
      push_dir_ = u;
      push_travel_ = travel;
      anchored_ = true;
    }
    const Vec3& u = push_dir_;
    switch (phase_) {
      case 0:
        hover_at({anchor_[0], anchor_[1], x[2] + kHover}, false);
        break;
      case 1:
        descend({anchor_[0], anchor_[1], kPushHeight}, false);
        break;
      case 2:
        toward({anchor_[0] + push_travel_ * u[0], anchor_[1] + push_travel_ * u[1], kPushHeight}, false);
        break;
      case 3: {  // back off along the push before rising, so the fingers do not drag the object up
        const double back = push_travel_ - 0.04;
        toward({anchor_[0] + back * u[0], anchor_[1] + back * u[1], kPushHeight}, false);
        break;
      }
      default:
        toward({g[0], g[1], kHover}, false);
    }
  }
  if (advance) {
    ++phase_;
    wait_ = 0;
  }
  std::array<float, sim::kActionDim> a{};
  for (int k = 0; k < 3; ++k) a[k] = static_cast<float>(std::clamp((aim[k] - g[k]) / c.max_delta, -1.0, 1.0));
  a[3] = open ? 1.f : -1.f;
  return a;
}

}  // namespace lfh::actor
