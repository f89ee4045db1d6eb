#include "myoctl/vision/offscreen_renderer.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "myoctl/core/errors.h"
#include "myoctl/sim/mujoco_handles.h"

namespace myoctl::vision {

// MuJoCo's rendering state. mjr_freeContext / mjv_freeScene need the GL
// context current, so the destructor binds it first.
struct OffscreenRenderer::GlState {
  GlContext* gl = nullptr;
  mjrContext context;
  mjvScene scene;
  mjvOption option;
  mjvPerturb perturb;
  mjvCamera camera;
  bool context_made = false;
  bool scene_made = false;

  explicit GlState(GlContext* gl_) : gl(gl_) {
    mjr_defaultContext(&context);
    mjv_defaultScene(&scene);
    mjv_defaultOption(&option);
    mjv_defaultPerturb(&perturb);
    mjv_defaultCamera(&camera);
  }
  ~GlState() {
    try {
      gl->make_current();
    } catch (const std::exception&) {
      // Cannot bind the context: leak the GL objects rather than free them
      // in a context that is not current. The scene is plain memory.
      if (scene_made) mjv_freeScene(&scene);
      return;
    }
    if (context_made) mjr_freeContext(&context);
    if (scene_made) mjv_freeScene(&scene);
    gl->release();
  }
  GlState(const GlState&) = delete;
  GlState& operator=(const GlState&) = delete;
};

namespace {

// Binds the GL context for the lifetime of the guard.
class CurrentGuard {
 public:
  explicit CurrentGuard(GlContext& gl) : gl_(gl) { gl_.make_current(); }
  ~CurrentGuard() { gl_.release(); }
  CurrentGuard(const CurrentGuard&) = delete;
  CurrentGuard& operator=(const CurrentGuard&) = delete;

 private:
  GlContext& gl_;
};

}  // namespace

OffscreenRenderer::OffscreenRenderer(sim::Plant& plant, int width, int height, GlBackend backend,
                                     const RenderConfig& settings)
    : plant_(plant), width_(width), height_(height), settings_(settings) {
  check_in_range("width", width, 1, 8192);
  check_in_range("height", height, 1, 8192);
  if (settings.samples < -1 || settings.samples > 16) {
    throw_argument_error("settings.samples", "must be -1 (model default) or in [0, 16], got " +
                                                 std::to_string(settings.samples));
  }
  gl_ = make_gl_context(backend);
  state_ = std::make_unique<GlState>(gl_.get());
  CurrentGuard current(*gl_);

  mjModel& m = plant_.mutable_model();
  GlState& s = *state_;
  // mjr_makeContext sizes the off-screen buffer from vis.global.offwidth /
  // offheight and vis.quality.offsamples (MuJoCo 2.2 cannot resize it later):
  // set them for this renderer only and restore the model right after.
  const int saved_width = m.vis.global.offwidth, saved_height = m.vis.global.offheight;
  const int saved_samples = m.vis.quality.offsamples;
  m.vis.global.offwidth = std::max(saved_width, width);
  m.vis.global.offheight = std::max(saved_height, height);
  if (settings.samples >= 0) m.vis.quality.offsamples = settings.samples;
  // Room for every geom and site of the model plus decorations.
  const int max_geom = std::max(1000, 2 * (m.ngeom + m.nsite) + 100);
  mjrContext* con = &s.context;
  mjvScene* scn = &s.scene;
  const mjModel* cm = &m;
  try {
    sim::mujoco_call("OffscreenRenderer: mjv_makeScene", [scn, cm, max_geom] { mjv_makeScene(cm, scn, max_geom); });
    s.scene_made = true;
    sim::mujoco_call("OffscreenRenderer: mjr_makeContext",
                     [cm, con] { mjr_makeContext(cm, con, mjFONTSCALE_100); });
    s.context_made = true;
  } catch (...) {
    m.vis.global.offwidth = saved_width;
    m.vis.global.offheight = saved_height;
    m.vis.quality.offsamples = saved_samples;
    throw;
  }
  m.vis.global.offwidth = saved_width;
  m.vis.global.offheight = saved_height;
  m.vis.quality.offsamples = saved_samples;
  sim::mujoco_call("OffscreenRenderer: mjr_setBuffer", [con] { mjr_setBuffer(mjFB_OFFSCREEN, con); });
  if (con->currentBuffer != mjFB_OFFSCREEN || con->offWidth < width || con->offHeight < height) {
    throw std::runtime_error("OffscreenRenderer: MuJoCo could not create a " + std::to_string(width) + "x" +
                             std::to_string(height) + " off-screen buffer (got " + std::to_string(con->offWidth) +
                             "x" + std::to_string(con->offHeight) + ") with " + gl_->description());
  }
  s.scene.flags[mjRND_SHADOW] = settings.shadows ? 1 : 0;
  s.scene.flags[mjRND_REFLECTION] = settings.reflections ? 1 : 0;
  if (!settings.show_sites) {
    for (int g = 0; g < mjNGROUP; ++g) s.option.sitegroup[g] = 0;
  }
  s.camera.type = mjCAMERA_FIXED;
  rgb_flipped_.resize(static_cast<std::size_t>(width) * height * 3);
  depth_flipped_.resize(static_cast<std::size_t>(width) * height);
}

OffscreenRenderer::~OffscreenRenderer() = default;

GlBackend OffscreenRenderer::backend() const { return gl_->backend(); }
std::string OffscreenRenderer::backend_description() const { return gl_->description(); }

std::vector<std::string> OffscreenRenderer::camera_names() const {
  const mjModel& m = plant_.model();
  std::vector<std::string> names;
  for (int i = 0; i < m.ncam; ++i) {
    const char* name = mj_id2name(&m, mjOBJ_CAMERA, i);
    names.emplace_back(name ? name : "");
  }
  return names;
}

int OffscreenRenderer::camera_id(const std::string& name) const {
  const mjModel& m = plant_.model();
  const int id = mj_name2id(&m, mjOBJ_CAMERA, name.c_str());
  if (id < 0) {
    std::string known;
    for (const auto& n : camera_names()) known += (known.empty() ? "" : ", ") + ("'" + n + "'");
    throw_argument_error("camera", "no camera named '" + name + "' in the model; cameras: " +
                                       (known.empty() ? std::string("none") : known));
  }
  return id;
}

void OffscreenRenderer::check_camera(int camera) const {
  const int ncam = plant_.model().ncam;
  if (ncam == 0) throw_argument_error("camera", "the model has no cameras");
  if (camera < 0 || camera >= ncam) {
    throw_argument_error("camera", "id must be in [0, " + std::to_string(ncam - 1) + "], got " + std::to_string(camera));
  }
}

double OffscreenRenderer::znear() const {
  const mjModel& m = plant_.model();
  return m.vis.map.znear * m.stat.extent;
}

double OffscreenRenderer::zfar() const {
  const mjModel& m = plant_.model();
  return m.vis.map.zfar * m.stat.extent;
}

void OffscreenRenderer::draw(int camera, unsigned char* rgb, float* depth) {
  GlState& s = *state_;
  s.camera.fixedcamid = camera;
  const mjModel* m = &plant_.model();
  mjData* d = &plant_.mutable_data();
  GlState* sp = &s;
  const mjrRect viewport = {0, 0, width_, height_};
  CurrentGuard current(*gl_);
  sim::mujoco_call("OffscreenRenderer::render", [m, d, sp, viewport, rgb, depth] {
    mjv_updateScene(m, d, &sp->option, &sp->perturb, &sp->camera, mjCAT_ALL, &sp->scene);
    mjr_setBuffer(mjFB_OFFSCREEN, &sp->context);
    mjr_render(viewport, &sp->scene, &sp->context);
    mjr_readPixels(rgb, depth, viewport, &sp->context);
  });
}

void OffscreenRenderer::render_into(int camera, Image* rgb, DepthImage* depth) {
  check_camera(camera);
  std::lock_guard<std::mutex> lock(mutex_);
  draw(camera, rgb ? rgb_flipped_.data() : nullptr, depth ? depth_flipped_.data() : nullptr);
  // OpenGL reads rows bottom to top; flip to top to bottom.
  if (rgb != nullptr) {
    if (rgb->width != width_ || rgb->height != height_ || rgb->channels != 3) *rgb = Image(width_, height_, 3);
    const std::size_t row = static_cast<std::size_t>(width_) * 3;
    for (int r = 0; r < height_; ++r) {
      std::memcpy(rgb->data.data() + r * row, rgb_flipped_.data() + (height_ - 1 - r) * row, row);
    }
  }
  if (depth != nullptr) {
    if (depth->width != width_ || depth->height != height_) *depth = DepthImage(width_, height_);
    // Window depth d in [0, 1] of MuJoCo's perspective projection with
    // near n and far f: z = n f / (f - d (f - n)), z along the optical axis.
    const double n = znear(), f = zfar();
    for (int r = 0; r < height_; ++r) {
      const float* src = depth_flipped_.data() + static_cast<std::size_t>(height_ - 1 - r) * width_;
      float* dst = depth->data.data() + static_cast<std::size_t>(r) * width_;
      for (int c = 0; c < width_; ++c) dst[c] = static_cast<float>(n * f / (f - src[c] * (f - n)));
    }
  }
}

Image OffscreenRenderer::render(int camera) {
  Image rgb;
  render_into(camera, &rgb, nullptr);
  return rgb;
}

DepthImage OffscreenRenderer::render_depth(int camera) {
  DepthImage depth;
  render_into(camera, nullptr, &depth);
  return depth;
}

Eigen::Matrix3d OffscreenRenderer::intrinsics(int camera) const {
  check_camera(camera);
  constexpr double kDegree = 3.14159265358979323846 / 180.0;
  const double fovy = plant_.model().cam_fovy[camera] * kDegree;  // degrees in MJCF
  const double f = 0.5 * height_ / std::tan(0.5 * fovy);
  Eigen::Matrix3d k;
  k << f, 0.0, 0.5 * (width_ - 1), 0.0, f, 0.5 * (height_ - 1), 0.0, 0.0, 1.0;
  return k;
}

Pose OffscreenRenderer::camera_pose(int camera) const {
  check_camera(camera);
  const mjData& d = plant_.data();
  Pose pose;
  for (int i = 0; i < 3; ++i) {
    pose.position(i) = d.cam_xpos[3 * camera + i];
    for (int j = 0; j < 3; ++j) pose.rotation(i, j) = d.cam_xmat[9 * camera + 3 * i + j];  // row-major
  }
  // MuJoCo camera: x right, y up, looking along -z. OpenCV: y down, z forward.
  pose.rotation.col(1) *= -1.0;
  pose.rotation.col(2) *= -1.0;
  return pose;
}

}  // namespace myoctl::vision
