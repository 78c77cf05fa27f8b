#include "actor/sim/sim.hpp"

#include <GL/osmesa.h>
#include <mujoco/mujoco.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <cstring>
#include <mutex>

#include "common/error.hpp"

namespace lfh::sim {
namespace {

void on_mujoco_error(const char* msg) { throw Error(std::string("MuJoCo error: ") + msg); }
void on_mujoco_warning(const char* msg) { spdlog::warn("MuJoCo warning: {}", msg); }

int id_of(const mjModel* m, mjtObj type, const char* kind, const std::string& name) {
  const int id = mj_name2id(m, type, name.c_str());
  if (id < 0) throw Error(std::string("sim: the model has no ") + kind + " named '" + name + "'");
  return id;
}

}  // namespace

void install_mujoco_handlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_error = on_mujoco_error;
    mju_user_warning = on_mujoco_warning;
  });
}

Model::Model(const std::string& path) {
  install_mujoco_handlers();
  char error[1000] = "";
  m_ = mj_loadXML(path.c_str(), nullptr, error, sizeof error);
  if (!m_) throw Error("sim: cannot load '" + path + "': " + error);
}

Model::~Model() { mj_deleteModel(m_); }

int Model::body(const std::string& name) const { return id_of(m_, mjOBJ_BODY, "body", name); }
int Model::joint(const std::string& name) const { return id_of(m_, mjOBJ_JOINT, "joint", name); }
int Model::camera(const std::string& name) const { return id_of(m_, mjOBJ_CAMERA, "camera", name); }
int Model::key(const std::string& name) const { return id_of(m_, mjOBJ_KEY, "keyframe", name); }

Sim::Sim(std::shared_ptr<const Model> model) : model_(std::move(model)) {
  d_ = mj_makeData(model_->get());
  if (!d_) throw Error("sim: mj_makeData failed");
}

Sim::~Sim() { mj_deleteData(d_); }

void Sim::reset_to_key(const std::string& key) {
  mj_resetDataKeyframe(model_->get(), d_, model_->key(key));
  mj_forward(model_->get(), d_);
  instability_.clear();
}

bool Sim::step(int n) {
  const mjModel* m = model_->get();
  // MuJoCo resets the state itself when it meets a non-finite qpos, qvel or qacc, and says so
  // only through these warning counters.
  const struct {
    int warning;
    const char* what;
  } checks[] = {{mjWARN_BADQPOS, "position"}, {mjWARN_BADQVEL, "velocity"}, {mjWARN_BADQACC, "acceleration"}};
  for (int i = 0; i < n; ++i) {
    int before[3];
    for (int k = 0; k < 3; ++k) before[k] = d_->warning[checks[k].warning].number;
    const double t = d_->time;
    mj_step(m, d_);
    for (int k = 0; k < 3; ++k)
      if (d_->warning[checks[k].warning].number != before[k]) {
        instability_ = std::string("unstable: non-finite or huge ") + checks[k].what + " at t=" + std::to_string(t) +
                       " (MuJoCo reset the state)";
        return false;
      }
    for (int k = 0; k < m->nq; ++k)
      if (!std::isfinite(d_->qpos[k]) || std::abs(d_->qpos[k]) > 1e3) {
        instability_ =
            "qpos[" + std::to_string(k) + "] = " + std::to_string(d_->qpos[k]) + " at t=" + std::to_string(d_->time);
        return false;
      }
  }
  return true;
}

void Sim::body_pose(int body, double pos[3], double quat[4]) const {
  std::memcpy(pos, d_->xpos + 3 * body, 3 * sizeof(double));
  std::memcpy(quat, d_->xquat + 4 * body, 4 * sizeof(double));
}

struct Renderer::Impl {
  OSMesaContext ctx = nullptr;
  std::vector<unsigned char> osmesa_buffer;
  mjvScene scn;
  mjvCamera cam;
  mjvOption opt;
  mjrContext con;
  std::vector<unsigned char> rows;  // bottom-up as read
};

Renderer::Renderer(const Model& model, int width, int height)
    : impl_(std::make_unique<Impl>()), m_(model.get()), width_(width), height_(height) {
  if (width > m_->vis.global.offwidth || height > m_->vis.global.offheight)
    throw Error("sim: a " + std::to_string(width) + "x" + std::to_string(height) +
                " render does not fit the model's offscreen buffer (" + std::to_string(m_->vis.global.offwidth) + "x" +
                std::to_string(m_->vis.global.offheight) + ", <visual><global offwidth offheight>)");
  impl_->ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 8, nullptr);
  if (!impl_->ctx) throw Error("sim: OSMesaCreateContextExt failed");
  // OSMesa needs a default framebuffer; MuJoCo renders into its own offscreen one.
  impl_->osmesa_buffer.resize(4 * 64 * 64);
  if (!OSMesaMakeCurrent(impl_->ctx, impl_->osmesa_buffer.data(), GL_UNSIGNED_BYTE, 64, 64))
    throw Error("sim: OSMesaMakeCurrent failed");
  mjv_defaultScene(&impl_->scn);
  mjv_defaultCamera(&impl_->cam);
  mjv_defaultOption(&impl_->opt);
  mjr_defaultContext(&impl_->con);
  mjv_makeScene(m_, &impl_->scn, 2000);
  mjr_makeContext(m_, &impl_->con, mjFONTSCALE_100);
  mjr_setBuffer(mjFB_OFFSCREEN, &impl_->con);
  if (impl_->con.currentBuffer != mjFB_OFFSCREEN) throw Error("sim: the offscreen framebuffer is not supported here");
  impl_->rows.resize(static_cast<size_t>(3) * width * height);
}

Renderer::~Renderer() {
  OSMesaMakeCurrent(impl_->ctx, impl_->osmesa_buffer.data(), GL_UNSIGNED_BYTE, 64, 64);
  mjr_freeContext(&impl_->con);
  mjv_freeScene(&impl_->scn);
  OSMesaDestroyContext(impl_->ctx);
}

void Renderer::render(const mjData* d, int camera, uint8_t* rgb) {
  OSMesaMakeCurrent(impl_->ctx, impl_->osmesa_buffer.data(), GL_UNSIGNED_BYTE, 64, 64);
  impl_->cam.type = mjCAMERA_FIXED;
  impl_->cam.fixedcamid = camera;
  mjv_updateScene(m_, const_cast<mjData*>(d), &impl_->opt, nullptr, &impl_->cam, mjCAT_ALL, &impl_->scn);
  const mjrRect viewport{0, 0, width_, height_};
  mjr_render(viewport, &impl_->scn, &impl_->con);
  mjr_readPixels(impl_->rows.data(), nullptr, viewport, &impl_->con);
  const size_t row = static_cast<size_t>(3) * width_;
  for (int r = 0; r < height_; ++r)  // glReadPixels rows are bottom-up
    std::memcpy(rgb + r * row, impl_->rows.data() + (height_ - 1 - r) * row, row);
}

bool project(const mjModel* m, const mjData* d, int camera, const double p[3], int width, int height, double* col,
             double* row) {
  const double* c = d->cam_xpos + 3 * camera;
  const double* R = d->cam_xmat + 9 * camera;  // columns: the camera's x, y, z axes in world
  const double v[3] = {p[0] - c[0], p[1] - c[1], p[2] - c[2]};
  const double x = R[0] * v[0] + R[3] * v[1] + R[6] * v[2];
  const double y = R[1] * v[0] + R[4] * v[1] + R[7] * v[2];
  const double z = R[2] * v[0] + R[5] * v[1] + R[8] * v[2];
  if (z >= 0) return false;  // the camera looks along its -z
  const double f = 0.5 * height / std::tan(m->cam_fovy[camera] * M_PI / 360.0);
  *col = 0.5 * width + f * x / -z;
  *row = 0.5 * height - f * y / -z;
  return true;
}

}  // namespace lfh::sim
