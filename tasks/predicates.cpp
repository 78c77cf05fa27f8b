#include "tasks/predicates.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/config_node.hpp"
#include "common/error.hpp"

namespace lfh::tasks {
namespace {

const Vec3& position(const WorldState& s, const std::string& name) {
  auto it = s.objects.find(name);
  if (it == s.objects.end()) throw Error("predicate: no object '" + name + "' in the state");
  return it->second;
}

double fixture(const WorldState& s, const std::string& name) {
  auto it = s.fixtures.find(name);
  if (it == s.fixtures.end()) throw Error("predicate: no fixture '" + name + "' in the state");
  return it->second;
}

double horizontal(const Vec3& a, const Vec3& b) { return std::hypot(a[0] - b[0], a[1] - b[1]); }

// Conjunction of "slack >= 0" conditions: holds when every slack is >= 0; margin is the smallest.
struct All {
  double margin = std::numeric_limits<double>::infinity();
  void need(double slack) { margin = std::min(margin, slack); }
  Judgement result() const { return {margin >= 0, margin}; }
};

Vec3 unit(Direction d) {
  switch (d) {
    case Direction::Left:
      return {0, 1, 0};
    case Direction::Right:
      return {0, -1, 0};
    case Direction::Forward:
      return {1, 0, 0};
    case Direction::Back:
      return {-1, 0, 0};
    case Direction::None:
      break;
  }
  throw Error("predicate: Pushed needs a direction");
}

const Receptacle& receptacle(const std::map<std::string, Receptacle>& m, const std::string& name, const char* rel) {
  auto it = m.find(name);
  if (it == m.end()) throw Error(std::string("predicate: nothing can be put ") + rel + " the " + name);
  return it->second;
}

// The released object rests on/in the receptacle.
Judgement placed(const Goal& g, const WorldState& f, const Receptacle& r) {
  const Vec3& x = position(f, g.object);
  const Vec3& y = position(f, g.target);
  All a;
  a.need(r.radius - horizontal(x, y));
  const double dz = x[2] - y[2];
  a.need(dz);  // above the receptacle's origin
  a.need(r.max_height - dz);
  if (f.touching.count(g.object)) a.need(-1e-3);  // still in the gripper: not placed
  return a.result();
}

}  // namespace

Thresholds load_thresholds(const std::string& path) {
  config::Node root = config::Node::load_file(path);
  Thresholds t;
  t.lifted_height = root.get_double("lifted_height", t.lifted_height, 0.001, 1.0);
  t.near_distance = root.get_double("near_distance", t.near_distance, 0.001, 1.0);
  t.pushed_distance = root.get_double("pushed_distance", t.pushed_distance, 0.001, 1.0);
  t.table_tolerance = root.get_double("table_tolerance", t.table_tolerance, 0.0, 0.5);
  t.open_position = root.get_double("open_position", t.open_position, -10, 10);
  t.closed_position = root.get_double("closed_position", t.closed_position, -10, 10);
  for (const char* rel : {"on", "in"}) {
    config::Node sec = root.section(rel);
    auto& dst = std::string(rel) == "on" ? t.on : t.in;
    for (const auto& name : sec.keys()) {
      config::Node r = sec.section(name);
      Receptacle rc;
      rc.radius = r.get_double("radius", rc.radius, 0.001, 1.0);
      rc.max_height = r.get_double("max_height", rc.max_height, 0.001, 1.0);
      r.finish();
      dst[name] = rc;
    }
    sec.finish();
  }
  root.finish();
  if (t.closed_position >= t.open_position)
    throw config::ConfigError(path + ": 'closed_position' must be below 'open_position'");
  return t;
}

Judgement judge(const Goal& g, const WorldState& i, const WorldState& f, const Thresholds& t) {
  switch (g.pred) {
    case Pred::Lifted: {
      All a;
      a.need(position(f, g.object)[2] - position(i, g.object)[2] - t.lifted_height);
      return a.result();
    }
    case Pred::On:
      return placed(g, f, receptacle(t.on, g.target, "on"));
    case Pred::In:
      return placed(g, f, receptacle(t.in, g.target, "in"));
    case Pred::Near: {
      All a;
      a.need(t.near_distance - horizontal(position(f, g.object), position(f, g.target)));
      for (const auto* name : {&g.object, &g.target})
        a.need(t.table_tolerance - std::abs(position(f, *name)[2] - position(i, *name)[2]));
      return a.result();
    }
    case Pred::Pushed: {
      const Vec3& a0 = position(i, g.object);
      const Vec3& a1 = position(f, g.object);
      const Vec3 u = unit(g.direction);
      All a;
      a.need((a1[0] - a0[0]) * u[0] + (a1[1] - a0[1]) * u[1] - t.pushed_distance);
      a.need(t.table_tolerance - std::abs(a1[2] - a0[2]));
      return a.result();
    }
    case Pred::Open: {
      All a;
      a.need(fixture(f, g.object) - t.open_position);
      return a.result();
    }
    case Pred::Closed: {
      All a;
      a.need(t.closed_position - fixture(f, g.object));
      return a.result();
    }
  }
  throw Error("predicate: unknown goal");
}

double progress(const Goal& g, const WorldState& i, const WorldState& f, const Thresholds& t) {
  const Judgement now = judge(g, i, f, t);
  if (now.holds) return 1.0;
  const double start = judge(g, i, i, t).margin;
  if (!(start < 0)) return 0.0;  // nothing to close (or held already and was undone)
  return std::clamp(1.0 - now.margin / start, 0.0, std::nextafter(1.0, 0.0));
}

}  // namespace lfh::tasks
