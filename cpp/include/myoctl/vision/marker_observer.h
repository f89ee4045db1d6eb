// Camera-in-the-loop marker observation: render the plant from one camera,
// detect its AprilTag markers and report their world poses.
//
// A marker is a model site whose frame is the tag frame (pose.h: origin at
// the tag centre, z = the face's outward normal, x along the tag's x) and
// that carries one tag: in the MJCF a custom numeric "tag:<site name>" =
// "ID SIZE_M" (SIZE_M = edge of the detected square, tag_family.h).
//
// observe() reports only what the camera saw this frame: a marker whose tag
// was not detected (out of view, covered, too oblique) is absent, never
// invented or carried over. ground_truth holds MuJoCo's exact site poses of
// every marker, for evaluation only.
//
// Thread safety: none (observe() and reset_tracking() change the previous
// poses and the scratch image): one thread at a time, and the plant must not
// be stepped during observe() or ground_truth(). Its renderer and tracker are
// thread-safe on their own. The Python binding holds the observer's and the
// plant's locks (bindings.h) for every call.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "myoctl/sim/plant.h"
#include "myoctl/vision/apriltag_tracker.h"
#include "myoctl/vision/offscreen_renderer.h"
#include "myoctl/vision/visibility.h"

namespace myoctl::vision {

struct MarkerSpec {
  std::string site;       // site name (also the marker's name in a frame)
  int tag_id = -1;        // id within the observer's family
  double tag_size = 0.0;  // edge of the detected square, m
};

// The model's tagged markers: every site with a numeric "tag:<site>" holding
// at least "ID SIZE_M", in site order. A numeric naming a missing site, or
// with a bad id or size, -> std::invalid_argument naming it.
std::vector<MarkerSpec> tagged_markers(const mjModel& model);

struct MarkerObserverConfig {
  std::string family = "tag36h11";
  GlBackend backend = GlBackend::kAuto;
  DetectorConfig detector;
  RenderConfig render;
  // Resolve the flip ambiguity of a tag towards its pose in the previous
  // frame where it was seen (the last observe() only).
  bool use_previous_pose = true;
  // Keep the rendered image in the frame (costs a copy of width*height*3 bytes).
  bool keep_image = false;
};

struct ObservedMarker {
  Pose pose;                        // site frame in the world (from the tag)
  int tag_id = -1;
  double reprojection_error = 0.0;  // px
  double decision_margin = 0.0;
  bool ambiguous = false;           // flip ambiguity was plausible
};

struct MarkerFrame {
  double time = 0.0;                                 // plant time, s
  std::map<std::string, ObservedMarker> poses;       // markers seen this frame, world frame
  std::map<std::string, Pose> ground_truth;          // every marker, exact, world frame
  std::vector<TagDetection> detections;              // every detection (world frame), ids of other tags included
  Pose camera_pose;                                  // the camera's OpenCV frame in the world
  double render_seconds = 0.0;                       // wall time of the render
  double detect_seconds = 0.0;                       // wall time of detection + pose
  Image image;                                       // the rendered image if keep_image, else empty
};

class MarkerObserver {
 public:
  // camera: the model camera's id; markers: empty = tagged_markers(model).
  // Throws std::invalid_argument for an unknown camera, duplicate tag ids or
  // site names, no markers at all, and what OffscreenRenderer and
  // AprilTagTracker throw.
  MarkerObserver(sim::Plant& plant, int camera, int width, int height, std::vector<MarkerSpec> markers = {},
                 const MarkerObserverConfig& settings = {});
  // The same with the camera given by name.
  MarkerObserver(sim::Plant& plant, const std::string& camera, int width, int height,
                 std::vector<MarkerSpec> markers = {}, const MarkerObserverConfig& settings = {});

  // Renders the plant's current state, detects and returns the frame.
  MarkerFrame observe();
  // The exact poses of every marker now (no rendering).
  std::map<std::string, Pose> ground_truth() const;
  // Where this camera would see the markers if they were at `poses` (world,
  // one per marker in markers() order; e.g. from sim::ConfigurationCheck):
  // visibility.h, with the camera where it is now. No rendering.
  std::vector<MarkerView> predict_views(const std::vector<Pose>& poses, const VisibilityConfig& config = {}) const;

  // The plant observed (not owned).
  const sim::Plant& plant() const { return plant_; }
  const std::vector<MarkerSpec>& markers() const { return markers_; }
  int camera() const { return camera_; }
  // The settings it was built with.
  const MarkerObserverConfig& settings() const { return settings_; }
  OffscreenRenderer& renderer() { return *renderer_; }
  AprilTagTracker& tracker() { return *tracker_; }
  // Forget the previous poses used against the flip ambiguity.
  void reset_tracking() { previous_.clear(); }

 private:
  sim::Plant& plant_;
  MarkerObserverConfig settings_;
  std::vector<MarkerSpec> markers_;
  std::vector<int> sites_;                // site id per marker
  std::map<int, std::size_t> by_tag_id_;  // tag id -> marker index
  std::unique_ptr<OffscreenRenderer> renderer_;
  int camera_ = -1;
  std::unique_ptr<AprilTagTracker> tracker_;
  std::map<int, Pose> previous_;          // tag id -> world pose in the last frame that saw it
  Image scratch_;
};

}  // namespace myoctl::vision
