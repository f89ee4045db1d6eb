#include "myoctl/vision/marker_observer.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

#include "myoctl/core/errors.h"
#include "myoctl/core/timer.h"
#include "myoctl/vision/tag_family.h"

namespace myoctl::vision {

namespace {

constexpr const char* kTagPrefix = "tag:";

Pose site_pose(const mjData& d, int site) {
  Pose pose;
  for (int i = 0; i < 3; ++i) {
    pose.position(i) = d.site_xpos[3 * site + i];
    for (int j = 0; j < 3; ++j) pose.rotation(i, j) = d.site_xmat[9 * site + 3 * i + j];  // row-major
  }
  return pose;
}

}  // namespace

std::vector<MarkerSpec> tagged_markers(const mjModel& m) {
  std::vector<std::pair<int, MarkerSpec>> found;
  for (int i = 0; i < m.nnumeric; ++i) {
    const char* raw = mj_id2name(&m, mjOBJ_NUMERIC, i);
    if (raw == nullptr) continue;
    const std::string name(raw);
    if (name.rfind(kTagPrefix, 0) != 0) continue;
    const std::string site = name.substr(std::char_traits<char>::length(kTagPrefix));
    const int site_id = mj_name2id(&m, mjOBJ_SITE, site.c_str());
    if (site_id < 0) throw_argument_error("model", "numeric '" + name + "' names no site '" + site + "'");
    if (m.numeric_size[i] < 2) {
      throw_argument_error("model", "numeric '" + name + "' must hold \"ID SIZE_M\", has " +
                                        std::to_string(m.numeric_size[i]) + " value(s)");
    }
    const double id = m.numeric_data[m.numeric_adr[i]];
    const double size = m.numeric_data[m.numeric_adr[i] + 1];
    if (!(id >= 0 && id == std::floor(id) && id < 1e6)) {
      throw_argument_error("model", "numeric '" + name + "': tag id must be a whole number >= 0, got " + std::to_string(id));
    }
    if (!(std::isfinite(size) && size > 0)) {
      throw_argument_error("model", "numeric '" + name + "': tag size must be > 0 m, got " + std::to_string(size));
    }
    found.push_back({site_id, MarkerSpec{site, static_cast<int>(id), size}});
  }
  std::sort(found.begin(), found.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<MarkerSpec> markers;
  for (auto& f : found) markers.push_back(std::move(f.second));
  return markers;
}

MarkerObserver::MarkerObserver(sim::Plant& plant, const std::string& camera, int width, int height,
                               std::vector<MarkerSpec> markers, const MarkerObserverConfig& settings)
    : MarkerObserver(plant, [&] {
        const int id = mj_name2id(&plant.model(), mjOBJ_CAMERA, camera.c_str());
        if (id < 0) {
          std::string known;
          for (int i = 0; i < plant.model().ncam; ++i) {
            const char* n = mj_id2name(&plant.model(), mjOBJ_CAMERA, i);
            known += (known.empty() ? "'" : ", '") + std::string(n ? n : "") + "'";
          }
          throw_argument_error("camera", "no camera named '" + camera + "' in the model; cameras: " +
                                             (known.empty() ? std::string("none") : known));
        }
        return id;
      }(), width, height, std::move(markers), settings) {}

MarkerObserver::MarkerObserver(sim::Plant& plant, int camera, int width, int height, std::vector<MarkerSpec> markers,
                               const MarkerObserverConfig& settings)
    : plant_(plant), settings_(settings), markers_(std::move(markers)) {
  const mjModel& m = plant.model();
  if (camera < 0 || camera >= m.ncam) {
    throw_argument_error("camera", m.ncam == 0 ? std::string("the model has no cameras")
                                               : "id must be in [0, " + std::to_string(m.ncam - 1) + "], got " +
                                                     std::to_string(camera));
  }
  if (markers_.empty()) markers_ = tagged_markers(m);
  if (markers_.empty()) {
    throw_argument_error("markers", "none given and the model has no tagged markers (numeric \"tag:<site>\" = \"ID SIZE_M\")");
  }
  const TagFamilyLayout layout = tag_family_layout(settings.family);
  std::set<std::string> names;
  for (std::size_t k = 0; k < markers_.size(); ++k) {
    const MarkerSpec& spec = markers_[k];
    const int site = mj_name2id(&m, mjOBJ_SITE, spec.site.c_str());
    if (site < 0) throw_argument_error("markers", "no site named '" + spec.site + "' in the model");
    if (spec.tag_id < 0 || spec.tag_id >= layout.n_codes) {
      throw_argument_error("markers", "'" + spec.site + "': tag id must be in [0, " + std::to_string(layout.n_codes - 1) +
                                          "] for " + settings.family + ", got " + std::to_string(spec.tag_id));
    }
    if (!(std::isfinite(spec.tag_size) && spec.tag_size > 0)) {
      throw_argument_error("markers", "'" + spec.site + "': tag size must be > 0 m, got " + std::to_string(spec.tag_size));
    }
    if (!names.insert(spec.site).second) throw_argument_error("markers", "site '" + spec.site + "' listed twice");
    if (!by_tag_id_.emplace(spec.tag_id, k).second) {
      throw_argument_error("markers", "tag id " + std::to_string(spec.tag_id) + " used by two markers ('" +
                                          markers_[by_tag_id_[spec.tag_id]].site + "' and '" + spec.site + "')");
    }
    sites_.push_back(site);
  }
  renderer_ = std::make_unique<OffscreenRenderer>(plant, width, height, settings.backend, settings.render);
  camera_ = camera;
  tracker_ = std::make_unique<AprilTagTracker>(settings.family, markers_.front().tag_size, renderer_->intrinsics(camera),
                                               Eigen::VectorXd(), settings.detector);
  for (const MarkerSpec& spec : markers_) tracker_->set_tag_size(spec.tag_id, spec.tag_size);
}

std::map<std::string, Pose> MarkerObserver::ground_truth() const {
  std::map<std::string, Pose> truth;
  for (std::size_t k = 0; k < markers_.size(); ++k) {
    truth[markers_[k].site] = site_pose(plant_.data(), sites_[k]);
  }
  return truth;
}

std::vector<MarkerView> MarkerObserver::predict_views(const std::vector<Pose>& poses,
                                                      const VisibilityConfig& config) const {
  check_size("poses", static_cast<Index>(poses.size()), static_cast<Index>(markers_.size()));
  const Pose camera = renderer_->camera_pose(camera_);
  std::vector<MarkerView> views;
  for (const Pose& p : poses) {
    views.push_back(predict_view(camera, tracker_->camera_matrix(), renderer_->width(), renderer_->height(), p, config));
  }
  return views;
}

MarkerFrame MarkerObserver::observe() {
  MarkerFrame frame;
  frame.time = plant_.data().time;
  frame.camera_pose = renderer_->camera_pose(camera_);
  frame.ground_truth = ground_truth();

  Timer timer;
  renderer_->render_into(camera_, &scratch_, nullptr);
  frame.render_seconds = timer.seconds();

  timer.restart();
  std::map<int, Pose> previous;
  if (settings_.use_previous_pose) previous = previous_;
  frame.detections = tracker_->detect_world(scratch_, frame.camera_pose, previous);
  previous_.clear();
  // A tag id detected twice in one image cannot be told apart: neither is used.
  std::map<int, int> count;
  for (const TagDetection& d : frame.detections) ++count[d.id];
  for (const TagDetection& d : frame.detections) {
    const auto it = by_tag_id_.find(d.id);
    if (it == by_tag_id_.end() || count[d.id] != 1) continue;
    ObservedMarker seen;
    seen.pose = d.pose;
    seen.tag_id = d.id;
    seen.reprojection_error = d.reprojection_error;
    seen.decision_margin = d.decision_margin;
    seen.ambiguous = d.ambiguous;
    frame.poses[markers_[it->second].site] = seen;
    previous_[d.id] = d.pose;
  }
  frame.detect_seconds = timer.seconds();
  if (settings_.keep_image) frame.image = scratch_;
  return frame;
}

}  // namespace myoctl::vision
