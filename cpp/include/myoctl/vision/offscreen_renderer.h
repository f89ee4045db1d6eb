// Off-screen rendering of a Plant's MuJoCo scene from its model cameras.
//
// One OffscreenRenderer owns one GL context (EGL surfaceless or OSMesa, see
// gl_context.h), one mjrContext and one mjvScene, all created once in the
// constructor; a frame allocates nothing but its output image. It draws the
// plant's current state (mjData positions as of the last mj_forward/mj_step)
// and never changes the simulation.
//
// The plant must outlive the renderer. Calls are serialised by an internal
// mutex and the GL context is bound only for the duration of a call, so a
// renderer can be used from any thread, one call at a time; the caller must
// not step the plant during a render call (the Python binding holds the
// plant's lock, bindings.h, for every call that reads the plant).
#pragma once

#include <Eigen/Core>

#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "myoctl/sim/plant.h"
#include "myoctl/vision/gl_context.h"
#include "myoctl/vision/image.h"
#include "myoctl/vision/pose.h"

namespace myoctl::vision {

struct RenderConfig {
  // Draw the model's sites. Off by default: a marker site drawn at the centre
  // of its tag would cover the tag's code.
  bool show_sites = false;
  // Shadow maps of the model's lights. Off by default: on this CPU-only
  // machine (Mesa llvmpipe) MuJoCo's shadow passes cost about 20x a plain
  // frame (manipulator6_markers at 640x480: ~200 ms with, ~10 ms without).
  bool shadows = false;
  // Planar reflections of reflective materials (an extra pass per mirror).
  bool reflections = false;
  // Multisamples of the off-screen buffer (anti-aliasing), in [0, 16]; -1 =
  // the model's <visual><quality offsamples> (MuJoCo's default 4). Default 0:
  // a tag's code edges are texture edges, already filtered by the texture
  // sampler, so multisampling only smooths silhouettes, and on llvmpipe 4x
  // multisampling costs 2-3x the render time for no pose accuracy (measured
  // on manipulator6_markers: same median errors with 0 and 4).
  int samples = 0;
};

class OffscreenRenderer {
 public:
  // width, height: image size in pixels, each in [1, 8192]. backend: kAuto
  // tries EGL, then OSMesa. Throws std::invalid_argument for a bad size and
  // std::runtime_error naming every backend tried when no GL context opens,
  // or with MuJoCo's message when mjr_makeContext fails.
  OffscreenRenderer(sim::Plant& plant, int width, int height, GlBackend backend = GlBackend::kAuto,
                    const RenderConfig& settings = {});
  ~OffscreenRenderer();
  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

  // The plant drawn (not owned).
  const sim::Plant& plant() const { return plant_; }
  int width() const { return width_; }
  int height() const { return height_; }
  // The render settings it was built with.
  const RenderConfig& settings() const { return settings_; }
  // The backend in use (kEgl or kOsMesa) and a description with the GL
  // vendor, renderer and version.
  GlBackend backend() const;
  std::string backend_description() const;

  // Names of the model's cameras, by id ("" for an unnamed camera).
  std::vector<std::string> camera_names() const;
  // Id of the named camera; unknown name -> std::invalid_argument listing them.
  int camera_id(const std::string& name) const;

  // RGB image seen by model camera `camera` (id in [0, ncam)), height ×
  // width × 3, rows top to bottom.
  Image render(int camera);
  // Depth along the optical axis (camera z, OpenCV frame) in metres, per
  // pixel, rows top to bottom; pixels that see no geometry read as the far
  // clipping distance zfar().
  DepthImage render_depth(int camera);
  // Both from one draw into caller-owned buffers (either may be nullptr);
  // buffers already of the right size are reused without allocating.
  void render_into(int camera, Image* rgb, DepthImage* depth);

  // Pinhole intrinsics K (3×3) of `camera` at this image size, from MuJoCo's
  // vertical field of view fovy (square pixels, principal point at the image
  // centre): fy = fx = (height / 2) / tan(fovy / 2), cx = (width - 1) / 2,
  // cy = (height - 1) / 2, in the pixel convention of pose.h.
  Eigen::Matrix3d intrinsics(int camera) const;
  // World pose of `camera`'s OpenCV-convention frame (pose.h), from the
  // plant's current mjData.
  Pose camera_pose(int camera) const;

  // Clipping distances in metres: vis.map.znear / zfar times stat.extent.
  double znear() const;
  double zfar() const;

 private:
  struct GlState;  // mjrContext + mjvScene + options, behind the GL headers
  void check_camera(int camera) const;
  void draw(int camera, unsigned char* rgb, float* depth);

  sim::Plant& plant_;
  int width_ = 0;
  int height_ = 0;
  RenderConfig settings_;
  std::unique_ptr<GlContext> gl_;
  std::unique_ptr<GlState> state_;  // destroyed before gl_ (declared after it)
  std::vector<unsigned char> rgb_flipped_;  // scratch: bottom-to-top rows from GL
  std::vector<float> depth_flipped_;
  mutable std::mutex mutex_;
};

}  // namespace myoctl::vision
