// The tabletop scene: it loads, holds still from its home keyframe, reports instability, and
// renders what its camera sees where it should.
#include <catch2/catch.hpp>
#include <mujoco/mujoco.h>

#include <fstream>

#include "actor/sim/sim.hpp"
#include "common/error.hpp"
#include "tests/support/process.hpp"

using namespace lfh;
using Catch::Contains;

namespace {
const std::string kScene = std::string(LFH_SIM_ASSETS) + "/tabletop.xml";

std::shared_ptr<const sim::Model> scene() {
  static auto m = std::make_shared<const sim::Model>(kScene);
  return m;
}

struct Rgb {
  int r, g, b;
};
Rgb pixel(const std::vector<uint8_t>& img, int w, int col, int row) {
  const uint8_t* p = &img[3 * (row * w + col)];
  return {p[0], p[1], p[2]};
}
bool reddish(Rgb p) { return p.r > 110 && p.r > 2 * p.g && p.r > 2 * p.b; }
}  // namespace

TEST_CASE("the tabletop scene loads with the arm, gripper, objects and drawer", "[sim]") {
  const mjModel* m = scene()->get();
  CHECK(m->nu == 8);  // 7 arm joints + the gripper
  for (const char* b : {"link1", "link7", "hand", "finger_left", "finger_right", "red cube", "green cube", "blue cube",
                        "bowl", "plate", "mug", "drawer"})
    CHECK_NOTHROW(scene()->body(b));
  CHECK(scene()->camera("agentview") >= 0);
  // The FR3's joint limits (Franka's datasheet).
  const int j4 = scene()->joint("joint4");
  CHECK(m->jnt_range[2 * j4] == Approx(-3.0770));
  CHECK(m->jnt_range[2 * j4 + 1] == Approx(-0.1169));
  CHECK_THROWS_WITH(scene()->body("toaster"), Contains("no body named 'toaster'"));
}

TEST_CASE("a broken MJCF file is a clear error, not an exit", "[sim]") {
  const std::string path = test::scratch_dir() + "/broken.xml";
  std::ofstream(path) << "<mujoco><worldbody><geom type='box'/></worldbody>";
  CHECK_THROWS_WITH(sim::Model(path), Contains("cannot load") && Contains("broken.xml"));
}

TEST_CASE("from the home keyframe the arm holds and the objects rest on the table", "[sim]") {
  sim::Sim s(scene());
  s.reset_to_key("home");
  const int cube = scene()->body("red cube");
  double p0[3], q[4];
  s.body_pose(cube, p0, q);
  const mjData* d = s.data();
  const double grip0[3] = {d->site_xpos[0], d->site_xpos[1], d->site_xpos[2]};
  REQUIRE(s.step(1000));  // 2 s
  double p1[3];
  s.body_pose(cube, p1, q);
  CHECK(p1[2] == Approx(0.02).margin(0.003));
  CHECK(std::hypot(p1[0] - p0[0], p1[1] - p0[1]) < 0.005);
  const double drift =
      std::hypot(std::hypot(d->site_xpos[0] - grip0[0], d->site_xpos[1] - grip0[1]), d->site_xpos[2] - grip0[2]);
  CHECK(drift < 0.02);
  // The gripper hangs above the table in front of the base.
  CHECK(d->site_xpos[2] > 0.1);
  CHECK(d->site_xpos[0] > -0.4);
}

TEST_CASE("an exploding state ends the step with a reason instead of the process", "[sim]") {
  sim::Sim s(scene());
  s.reset_to_key("home");
  s.data()->qvel[0] = 1e12;
  CHECK_FALSE(s.step(50));
  CHECK_FALSE(s.instability().empty());
}

TEST_CASE("the agentview camera sees the red cube where it projects", "[sim][render]") {
  sim::Sim s(scene());
  s.reset_to_key("home");
  sim::Renderer r(s.model(), 64, 64);
  const int cam = scene()->camera("agentview");
  const int cube = scene()->body("red cube");
  std::vector<uint8_t> img(64 * 64 * 3);
  r.render(s.data(), cam, img.data());

  double pos[3], q[4], col, row;
  s.body_pose(cube, pos, q);
  pos[2] += 0.02;  // the cube's top face, which the camera sees
  REQUIRE(sim::project(scene()->get(), s.data(), cam, pos, 64, 64, &col, &row));
  REQUIRE(col > 2);
  REQUIRE(col < 61);
  INFO("cube at pixel " << col << ", " << row);
  CHECK(reddish(pixel(img, 64, static_cast<int>(col), static_cast<int>(row))));

  // Move the cube away: that pixel is no longer red, and the new place is.
  const int adr = scene()->get()->jnt_qposadr[scene()->joint("red cube")];
  s.data()->qpos[adr + 1] = 0.25;
  mj_forward(scene()->get(), s.data());
  r.render(s.data(), cam, img.data());
  CHECK_FALSE(reddish(pixel(img, 64, static_cast<int>(col), static_cast<int>(row))));
  s.body_pose(cube, pos, q);
  pos[2] += 0.02;
  REQUIRE(sim::project(scene()->get(), s.data(), cam, pos, 64, 64, &col, &row));
  CHECK(reddish(pixel(img, 64, static_cast<int>(col), static_cast<int>(row))));
}

TEST_CASE("a render larger than the offscreen buffer is refused", "[sim][render]") {
  CHECK_THROWS_WITH(sim::Renderer(*scene(), 512, 512), Contains("offwidth"));
}
