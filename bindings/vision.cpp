// myoctl._core.vision: off-screen rendering, AprilTag textures, detection
// and marker observation.
//
// At the numpy boundary: images passed in are read in place (a view built
// from the array's real strides) when they are uint8 with contiguous pixels
// and channels; other strides (a column slice, a flipped view) are copied to
// a C-contiguous array first; any other dtype or shape is a ValueError.
// Everything returned is a new array (a copy). The GIL is released around
// rendering and detection.
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <pybind11/eigen.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "bindings.h"
#include "myoctl/core/errors.h"
#include "myoctl/sim/configuration_check.h"
#include "myoctl/sim/plant.h"
#include "myoctl/vision/apriltag_tracker.h"
#include "myoctl/vision/marker_observer.h"
#include "myoctl/vision/offscreen_renderer.h"
#include "myoctl/vision/pose.h"
#include "myoctl/vision/tag_family.h"
#include "myoctl/vision/tag_texture.h"
#include "myoctl/vision/visibility.h"

namespace myoctl::bindings {

namespace {

using vision::Pose;

// A copy of `image` as a new numpy array: (H, W) for gray, (H, W, 3) for RGB.
py::array_t<std::uint8_t> to_numpy(const vision::Image& image) {
  std::vector<py::ssize_t> shape = {image.height, image.width};
  if (image.channels != 1) shape.push_back(image.channels);
  py::array_t<std::uint8_t> out(shape);
  if (!image.data.empty()) std::memcpy(out.mutable_data(), image.data.data(), image.data.size());
  return out;
}

py::array_t<float> to_numpy(const vision::DepthImage& depth) {
  py::array_t<float> out({depth.height, depth.width});
  if (!depth.data.empty()) std::memcpy(out.mutable_data(), depth.data.data(), depth.data.size() * sizeof(float));
  return out;
}

// An image argument: a (H, W) or (H, W, 3) uint8 array (or (H, W, 1)). The
// returned array is either `obj` itself (pixels read in place) or a
// C-contiguous copy; `view` points into it and is valid while it lives.
py::array image_arg(const py::handle& obj, vision::ImageView* view) {
  if (!py::isinstance<py::array>(obj)) {
    throw std::invalid_argument("image: expected a numpy array of uint8, got " +
                                std::string(py::str(py::type::handle_of(obj).attr("__name__"))));
  }
  py::array array = py::reinterpret_borrow<py::array>(obj);
  if (!array.dtype().is(py::dtype::of<std::uint8_t>())) {
    throw std::invalid_argument("image: expected dtype uint8, got " + std::string(py::str(array.dtype())));
  }
  const py::ssize_t ndim = array.ndim();
  if (ndim != 2 && ndim != 3) {
    throw std::invalid_argument("image: expected shape (H, W) gray or (H, W, 3) RGB, got ndim " + std::to_string(ndim));
  }
  const int channels = ndim == 2 ? 1 : static_cast<int>(array.shape(2));
  if (channels != 1 && channels != 3) {
    throw std::invalid_argument("image: expected 1 or 3 channels, got shape (..., " + std::to_string(channels) + ")");
  }
  // Pixels and channels must be contiguous and rows forward; otherwise copy.
  const bool in_place = array.strides(1) == channels && (ndim == 2 || array.strides(2) == 1) && array.strides(0) > 0 &&
                        array.strides(0) >= static_cast<py::ssize_t>(array.shape(1)) * channels;
  if (!in_place) {
    array = py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>::ensure(array);
    if (!array) throw py::error_already_set();
  }
  *view = vision::ImageView(static_cast<const std::uint8_t*>(array.data()), static_cast<int>(array.shape(1)),
                            static_cast<int>(array.shape(0)), channels, array.strides(0));
  return array;
}

// A camera given as an id (int) or a name (str); ids are checked by the callee.
int camera_arg(const sim::Plant& plant, const py::handle& camera) {
  if (py::isinstance<py::str>(camera)) {
    const std::string name = camera.cast<std::string>();
    const int id = mj_name2id(&plant.model(), mjOBJ_CAMERA, name.c_str());
    if (id < 0) {
      std::string known;
      for (int i = 0; i < plant.model().ncam; ++i) {
        const char* n = mj_id2name(&plant.model(), mjOBJ_CAMERA, i);
        known += (known.empty() ? "'" : ", '") + std::string(n ? n : "") + "'";
      }
      throw std::invalid_argument("camera: no camera named '" + name + "' in the model; cameras: " +
                                  (known.empty() ? std::string("none") : known));
    }
    return id;
  }
  if (py::isinstance<py::int_>(camera) && !py::isinstance<py::bool_>(camera)) return camera.cast<int>();
  throw std::invalid_argument("camera: expected a camera name (str) or id (int), got " +
                              std::string(py::str(py::type::handle_of(camera).attr("__name__"))));
}

void check_rotation(const std::string& name, const Eigen::Matrix3d& r) {
  if (!r.allFinite() || (r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-6 ||
      r.determinant() < 0.0) {
    throw std::invalid_argument(name + ": must be a rotation matrix (orthonormal, det +1, to 1e-6)");
  }
}

Pose make_pose(const Eigen::Matrix3d& rotation, const Eigen::Vector3d& position, const std::string& name) {
  check_rotation(name + ".rotation", rotation);
  if (!position.allFinite()) throw std::invalid_argument(name + ".position: must be finite");
  Pose p;
  p.rotation = rotation;
  p.position = position;
  return p;
}

// A pose from a quaternion (w, x, y, z), MuJoCo's order, normalised here, and
// a position; ValueError naming `name` for a non-finite or far from unit one.
Pose pose_from_quaternion(const Eigen::Vector4d& quaternion, const Eigen::Vector3d& position, const std::string& name) {
  const double n = quaternion.norm();
  if (!quaternion.allFinite() || !(n > 0.5 && n < 2.0)) {
    throw std::invalid_argument(name + ": expected a finite (w, x, y, z) of norm about 1");
  }
  const Eigen::Quaterniond q(quaternion[0] / n, quaternion[1] / n, quaternion[2] / n, quaternion[3] / n);
  return make_pose(q.toRotationMatrix(), position, name);
}

}  // namespace

Pose pose_arg(const py::handle& obj, const std::string& name) {
  if (py::isinstance<Pose>(obj)) return obj.cast<Pose>();
  try {
    if (py::isinstance<py::dict>(obj)) {
      py::dict d = py::reinterpret_borrow<py::dict>(obj);
      return make_pose(d["rotation"].cast<Eigen::Matrix3d>(), d["position"].cast<Eigen::Vector3d>(), name);
    }
    if (py::isinstance<py::tuple>(obj) && py::len(obj) == 2) {
      py::tuple t = py::reinterpret_borrow<py::tuple>(obj);
      return make_pose(t[0].cast<Eigen::Matrix3d>(), t[1].cast<Eigen::Vector3d>(), name);
    }
  } catch (const py::cast_error&) {
  } catch (const py::error_already_set&) {
  }
  throw std::invalid_argument(name + ": expected a Pose, a dict with 'rotation' (3, 3) and 'position' (3,), "
                                     "or a tuple (rotation, position)");
}

namespace {

std::map<int, Pose> previous_arg(const py::object& previous) {
  std::map<int, Pose> out;
  if (previous.is_none()) return out;
  if (!py::isinstance<py::dict>(previous)) throw std::invalid_argument("previous: expected a dict tag id -> pose");
  for (auto item : py::reinterpret_borrow<py::dict>(previous)) {
    const int id = item.first.cast<int>();
    out[id] = pose_arg(item.second, "previous[" + std::to_string(id) + "]");
  }
  return out;
}

py::dict pose_dict(const Pose& p) {
  py::dict d;
  d["position"] = Eigen::Vector3d(p.position);
  d["rotation"] = Eigen::Matrix3d(p.rotation);
  return d;
}

py::dict observed_dict(const vision::ObservedMarker& o) {
  py::dict d = pose_dict(o.pose);
  d["tag_id"] = o.tag_id;
  d["reprojection_error"] = o.reprojection_error;
  d["decision_margin"] = o.decision_margin;
  d["ambiguous"] = o.ambiguous;
  return d;
}

vision::DetectorConfig detector_settings(double decimate, double sigma, int threads, bool refine_edges,
                                           double decode_sharpening, int max_hamming, bool refine_corners,
                                           double min_decision_margin, double ambiguity_ratio,
                                           double ambiguity_pixels) {
  vision::DetectorConfig s;
  s.refine_corners = refine_corners;
  s.decimate = decimate;
  s.sigma = sigma;
  s.threads = threads;
  s.refine_edges = refine_edges;
  s.decode_sharpening = decode_sharpening;
  s.max_hamming = max_hamming;
  s.min_decision_margin = min_decision_margin;
  s.ambiguity_ratio = ambiguity_ratio;
  s.ambiguity_pixels = ambiguity_pixels;
  return s;
}

// markers: None (the model's tagged markers), a list of site names (id and
// size from the model's numerics), or a dict site -> (id, size).
std::vector<vision::MarkerSpec> markers_arg(const sim::Plant& plant, const py::object& markers) {
  std::vector<vision::MarkerSpec> out;
  if (markers.is_none()) return out;
  if (py::isinstance<py::dict>(markers)) {
    for (auto item : py::reinterpret_borrow<py::dict>(markers)) {
      vision::MarkerSpec spec;
      spec.site = item.first.cast<std::string>();
      try {
        py::tuple t = item.second.cast<py::tuple>();
        if (t.size() != 2) throw py::cast_error();
        spec.tag_id = t[0].cast<int>();
        spec.tag_size = t[1].cast<double>();
      } catch (const py::cast_error&) {
        throw std::invalid_argument("markers['" + spec.site + "']: expected a tuple (tag_id, tag_size_m)");
      }
      out.push_back(spec);
    }
    if (out.empty()) throw std::invalid_argument("markers: empty dict (pass None for the model's tagged markers)");
    return out;
  }
  if (py::isinstance<py::str>(markers) || !py::isinstance<py::sequence>(markers)) {
    throw std::invalid_argument("markers: expected None, a list of site names or a dict site -> (tag_id, tag_size)");
  }
  const std::vector<vision::MarkerSpec> tagged = vision::tagged_markers(plant.model());
  for (auto item : markers) {
    const std::string site = item.cast<std::string>();
    auto it = std::find_if(tagged.begin(), tagged.end(), [&](const vision::MarkerSpec& s) { return s.site == site; });
    if (it == tagged.end()) {
      throw std::invalid_argument("markers: site '" + site +
                                  "' has no numeric \"tag:" + site + "\" in the model; give (tag_id, tag_size) in a dict");
    }
    out.push_back(*it);
  }
  if (out.empty()) throw std::invalid_argument("markers: empty list (pass None for the model's tagged markers)");
  return out;
}

// The same for a renderer (its camera names).
int camera_arg(const vision::OffscreenRenderer& r, const py::handle& camera) {
  if (py::isinstance<py::str>(camera)) return r.camera_id(camera.cast<std::string>());
  if (py::isinstance<py::int_>(camera) && !py::isinstance<py::bool_>(camera)) return camera.cast<int>();
  throw std::invalid_argument("camera: expected a camera name (str) or id (int), got " +
                              std::string(py::str(py::type::handle_of(camera).attr("__name__"))));
}

// One binding function per bound class (with the free functions that belong
// to it), called in registration order by bind_vision.
using namespace myoctl::vision;

// The keyword defaults of the constructors: the config structs' own (never
// retyped here).
const DetectorConfig kDetector{};
const RenderConfig kRender{};
const MarkerObserverConfig kObserver{};

// Pose and rotation_angle (pose.h).
void bind_pose(py::module_& m) {
  py::class_<Pose>(m, "Pose", R"doc(
A rigid pose of a frame B in a frame A: ``p_A = rotation @ p_B + position``.

Parameters
----------
rotation : (3, 3) array_like
    A proper rotation (orthonormal, det +1, to 1e-6), default identity.
position : (3,) array_like
    Metres, default zero.

Notes
-----
``pose["rotation"]`` and ``pose["position"]`` work as for the dicts of a
MarkerFrame. Camera frames are OpenCV's (x right, y down, z forward); tag
frames have x to the tag's right edge, y to its top edge, z out of its face.
)doc")
      .def(py::init([](const Eigen::Matrix3d& rotation, const Eigen::Vector3d& position) {
             return make_pose(rotation, position, "pose");
           }),
           py::arg("rotation") = Eigen::Matrix3d::Identity(), py::arg("position") = Eigen::Vector3d::Zero())
      .def_property_readonly("rotation", [](const Pose& p) { return Eigen::Matrix3d(p.rotation); },
                             "(3, 3) rotation (a copy)")
      .def_property_readonly("position", [](const Pose& p) { return Eigen::Vector3d(p.position); },
                             "(3,) position in metres (a copy)")
      .def_static(
          "from_quaternion",
          [](const Eigen::Vector4d& quaternion, const Eigen::Vector3d& position) {
            return pose_from_quaternion(quaternion, position, "quaternion");
          },
          py::arg("quaternion"), py::arg("position"),
          "A Pose from a unit quaternion (w, x, y, z), MuJoCo's order (normalised here), and a position.")
      .def("inverse", &Pose::inverse, "The pose of A in B.")
      .def("apply", [](const Pose& p, const Eigen::Vector3d& x) { return Eigen::Vector3d(p.apply(x)); }, py::arg("point"),
           "A point (3,) given in B, expressed in A.")
      .def("__mul__", [](const Pose& a, const Pose& b) { return a * b; }, "Composition: (B in A) * (C in B) = C in A.")
      .def("__getitem__",
           [](const Pose& p, const std::string& key) -> py::object {
             if (key == "rotation") return py::cast(Eigen::Matrix3d(p.rotation));
             if (key == "position") return py::cast(Eigen::Vector3d(p.position));
             throw py::key_error(key);
           })
      .def("as_dict", &pose_dict, "{'position': (3,), 'rotation': (3, 3)} (copies).")
      .def("__repr__", [](const Pose& p) {
        return "Pose(position=[" + std::to_string(p.position.x()) + ", " + std::to_string(p.position.y()) + ", " +
               std::to_string(p.position.z()) + "])";
      });
  m.def(
      "rotation_angle",
      [](const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
        check_finite("a", a);
        check_finite("b", b);
        return rotation_angle(a, b);
      },
      py::arg("a"), py::arg("b"),
        "Angle in radians, in [0, pi], of the rotation taking rotation matrix a to b.");
}

// TagFamilyLayout and the family look-ups (tag_family.h).
void bind_tag_families(py::module_& m) {
  py::class_<TagFamilyLayout>(m, "TagFamilyLayout", R"doc(
Layout of the tags of one AprilTag family.

Attributes
----------
name : str
n_codes : int
    Valid ids are ``0 .. n_codes-1``.
total_width : int
    Cells across the whole tag, white border included (10 for tag36h11).
width_at_border : int
    Cells across the square the detector finds (8 for tag36h11). The tag size
    used everywhere in myoctl is the edge of this square, in metres.
reversed_border : bool
min_hamming : int
)doc")
      .def_readonly("name", &TagFamilyLayout::name)
      .def_readonly("n_codes", &TagFamilyLayout::n_codes)
      .def_readonly("total_width", &TagFamilyLayout::total_width)
      .def_readonly("width_at_border", &TagFamilyLayout::width_at_border)
      .def_readonly("reversed_border", &TagFamilyLayout::reversed_border)
      .def_readonly("min_hamming", &TagFamilyLayout::min_hamming)
      .def(
          "printed_size",
          [](const TagFamilyLayout& l, double tag_size) {
            check_in_range("tag_size", tag_size, 0.0, std::numeric_limits<double>::max());
            return l.printed_size(tag_size);
          },
          py::arg("tag_size"),
           "Edge in metres of the whole printed tag (white border included) for a tag size in metres.")
      .def("__repr__", [](const TagFamilyLayout& l) {
        return "TagFamilyLayout('" + l.name + "', n_codes=" + std::to_string(l.n_codes) +
               ", total_width=" + std::to_string(l.total_width) +
               ", width_at_border=" + std::to_string(l.width_at_border) + ")";
      });

  m.def("tag_families", &tag_families, "Names of the AprilTag families libapriltag provides, sorted.");
  m.def("tag_family_layout", &tag_family_layout, py::arg("family"), R"doc(
Layout of an AprilTag family.

Raises
------
ValueError
    Unknown family (the message lists the known ones).
)doc");
}

// Tag images and MJCF textures (tag_texture.h).
void bind_tag_textures(py::module_& m) {
  m.def(
      "make_tag_image",
      [](const std::string& family, int id, int pixels) { return to_numpy(make_tag_image(family, id, pixels)); },
      py::arg("family"), py::arg("id"), py::arg("pixels"), R"doc(
The tag ``id`` of ``family`` as a gray image, white border included.

Parameters
----------
family : str
    e.g. ``"tag36h11"``.
id : int
    In ``[0, n_codes)``.
pixels : int
    Side of the image in pixels, a positive multiple of the family's
    ``total_width`` so every cell is an exact square.

Returns
-------
numpy.ndarray
    (pixels, pixels) uint8, 0 = black, 255 = white, row 0 = the tag's top
    edge (a new array).
)doc");

  m.def("make_tag_texture", &make_tag_texture, py::arg("family"), py::arg("id"), py::arg("pixels"), py::arg("path"),
        R"doc(
Write a tag (white border included) as an 8-bit gray PNG for an MJCF texture.

Parameters
----------
family : str
id : int
pixels : int
    Side of the PNG, a positive multiple of the family's ``total_width``.
path : str
    Output file, must end in ``.png``.

Raises
------
ValueError
    Unknown family, id out of range, bad ``pixels`` or path.
RuntimeError
    The file cannot be written.
)doc");
  m.def("tag_texture_name", &tag_texture_name, py::arg("family"), py::arg("id"),
        "File name the bundled models use for a tag texture, e.g. 'tag36h11_00003.png'.");
}

// OffscreenRenderer and the process GL backend (offscreen_renderer.h).
void bind_offscreen_renderer(py::module_& m) {
  m.def("process_gl_backend", [] { return to_string(process_gl_backend()); },
        "The GL backend this process renders with ('egl' or 'osmesa'), or 'auto' before any renderer opened.\n\n"
        "MuJoCo 2.2 loads its OpenGL entry points from one library per process, so the first renderer fixes it.");

  py::class_<OffscreenRenderer>(m, "OffscreenRenderer", R"doc(
Off-screen rendering of a Plant's scene from its model cameras (no display).

Parameters
----------
plant : myoctl.sim.Plant
    Kept alive by the renderer; must not be stepped during a render call.
width, height : int
    Image size in pixels, each in [1, 8192].
backend : {"auto", "egl", "osmesa"}
    "auto" takes the environment's ``MUJOCO_GL`` ("egl" or "osmesa"; any
    other value is a ValueError naming it), and when that is unset tries EGL
    surfaceless, then OSMesa; ``backend`` tells which opened. "egl" and
    "osmesa" are used as given. OSMesa needs ``GALLIUM_DRIVER`` unset,
    "llvmpipe" or "softpipe" (another value raises RuntimeError; Mesa would
    crash).
    One backend serves a whole process (MuJoCo 2.2 loads its OpenGL entry
    points from one library): asking for the other one later is an error.
show_sites : bool
    Draw the model's sites (off: a site would cover a marker's tag).
samples : int
    Multisamples of the off-screen buffer in [0, 16]; -1 = the model's
    (MuJoCo: 4). Default 0: tag edges are filtered texture edges anyway, and
    4x multisampling costs 2-3x the render time on CPU-only Mesa.
shadows : bool
    Shadow maps of the model's lights; off by default (on CPU-only Mesa
    llvmpipe they cost about 20x a plain frame).
reflections : bool
    Planar reflections of reflective materials.
config : RenderConfig
    The second form, ``OffscreenRenderer(plant, width, height, config=...,
    backend="auto")``: every render setting from one RenderConfig (whose
    defaults are the keywords' defaults above).

Raises
------
ValueError
    Bad size or backend name, or a ``MUJOCO_GL`` other than egl / osmesa.
RuntimeError
    No GL backend could be opened (the message names each one tried and why),
    or MuJoCo failed to create its rendering context.

Notes
-----
Camera frame: OpenCV convention (x right, y down, z forward); MuJoCo cameras
look along -z with y up, so ``R_cv = R_mujoco @ diag(1, -1, -1)``.

Threading: thread-safe, one call at a time (an internal lock); rendering
releases the GIL and holds the plant's lock, so a ``Plant.step`` from another
thread waits for the frame instead of changing the scene under it.
)doc")
      .def(py::init([](sim::Plant& plant, int width, int height, const std::string& backend, bool show_sites,
                       int samples, bool shadows, bool reflections) {
             RenderConfig settings;
             settings.show_sites = show_sites;
             settings.samples = samples;
             settings.shadows = shadows;
             settings.reflections = reflections;
             const GlBackend b = parse_gl_backend(backend);
             ObjectLock lock(plant);
             return std::make_unique<OffscreenRenderer>(plant, width, height, b, settings);
           }),
           py::arg("plant"), py::arg("width"), py::arg("height"), py::arg("backend") = to_string(GlBackend::kAuto),
           py::arg("show_sites") = kRender.show_sites, py::arg("samples") = kRender.samples,
           py::arg("shadows") = kRender.shadows, py::arg("reflections") = kRender.reflections, py::keep_alive<1, 2>())
      .def(py::init([](sim::Plant& plant, int width, int height, const RenderConfig& config, const std::string& backend) {
             const GlBackend b = parse_gl_backend(backend);
             ObjectLock lock(plant);
             return std::make_unique<OffscreenRenderer>(plant, width, height, b, config);
           }),
           py::arg("plant"), py::arg("width"), py::arg("height"), py::kw_only(), py::arg("config"),
           py::arg("backend") = to_string(GlBackend::kAuto), py::keep_alive<1, 2>(), "From a RenderConfig.")
      .def_property_readonly("settings", [](const OffscreenRenderer& r) { return r.settings(); },
                             "The RenderConfig in use (a copy).")
      .def_property_readonly("width", &OffscreenRenderer::width)
      .def_property_readonly("height", &OffscreenRenderer::height)
      .def_property_readonly("backend", [](const OffscreenRenderer& r) { return to_string(r.backend()); },
                             "'egl' or 'osmesa': the backend in use.")
      .def_property_readonly("backend_description", &OffscreenRenderer::backend_description,
                             "Backend with GL vendor, renderer and version.")
      .def_property_readonly("camera_names", &OffscreenRenderer::camera_names, "Model camera names, by id.")
      .def("camera_id", &OffscreenRenderer::camera_id, py::arg("name"), "Id of a named camera (ValueError if none).")
      .def_property_readonly("znear", &OffscreenRenderer::znear, "Near clipping distance, m.")
      .def_property_readonly("zfar", &OffscreenRenderer::zfar, "Far clipping distance, m.")
      .def(
          "render",
          [](OffscreenRenderer& r, const py::handle& camera) {
            const int id = camera_arg(r, camera);
            Image image;
            {
              ObjectLock lock(r.plant());
              r.render_into(id, &image, nullptr);
            }
            return to_numpy(image);
          },
          py::arg("camera"), R"doc(
Render the scene from a model camera.

Parameters
----------
camera : str or int
    Camera name or id.

Returns
-------
numpy.ndarray
    (height, width, 3) uint8 RGB, rows top to bottom (a new array).
)doc")
      .def(
          "render_depth",
          [](OffscreenRenderer& r, const py::handle& camera) {
            const int id = camera_arg(r, camera);
            DepthImage depth;
            {
              ObjectLock lock(r.plant());
              r.render_into(id, nullptr, &depth);
            }
            return to_numpy(depth);
          },
          py::arg("camera"), R"doc(
Depth image from a model camera.

Parameters
----------
camera : str or int

Returns
-------
numpy.ndarray
    (height, width) float32, metres along the optical axis (camera z), rows
    top to bottom; pixels that see nothing read as ``zfar``.
)doc")
      .def(
          "intrinsics",
          [](const OffscreenRenderer& r, const py::handle& camera) {
            return Eigen::Matrix3d(r.intrinsics(camera_arg(r, camera)));
          },
          py::arg("camera"), R"doc(
Pinhole intrinsics of a camera at this image size.

Returns
-------
numpy.ndarray
    (3, 3) K with fx = fy = (height / 2) / tan(fovy / 2), cx = (width - 1) / 2,
    cy = (height - 1) / 2 (pixel centres at integer coordinates).
)doc")
      .def(
          "camera_pose", [](const OffscreenRenderer& r, const py::handle& camera) {
            const int id = camera_arg(r, camera);
            ObjectLock lock(r.plant());
            return r.camera_pose(id);
          },
          py::arg("camera"), R"doc(
World pose of a camera's OpenCV-convention frame (x right, y down, z forward),
from the plant's current state.

Returns
-------
Pose
    ``p_world = rotation @ p_camera + position``.
)doc");
}

// PoseCandidate (apriltag_tracker.h).
void bind_pose_candidate(py::module_& m) {
  py::class_<PoseCandidate>(m, "PoseCandidate", "One pose hypothesis of a detected tag.")
      .def_property_readonly("pose", [](const PoseCandidate& c) { return c.pose; })
      .def_readonly("reprojection_error", &PoseCandidate::reprojection_error, "RMS over the 4 corners, px");
}

// TagDetection (apriltag_tracker.h).
void bind_tag_detection(py::module_& m) {
  py::class_<TagDetection>(m, "TagDetection", R"doc(
One detected tag.

Attributes
----------
id : int
hamming : int
    Bits corrected by the decoder.
decision_margin : float
corners : (4, 2) ndarray
    Pixels (u = column, v = row; top-left pixel centre at (0, 0)) of the tag
    corners top-left, top-right, bottom-right, bottom-left as printed.
center : (2,) ndarray
tag_size : float
    Edge of the detected square used for the pose, m.
pose : Pose
    The chosen candidate: tag in the camera frame (or the world, from
    ``detect_world``).
rotation, position : ndarray
    ``pose.rotation`` (3, 3) and ``pose.position`` (3,).
reprojection_error : float
    Of the chosen candidate, RMS px.
candidates : list of PoseCandidate
    Both flip-ambiguity candidates (1 if the other is impossible), sorted by
    reprojection error.
chosen : int
    Index of ``pose`` in ``candidates``.
ambiguous : bool
    A second candidate reprojects plausibly well.
)doc")
      .def_readonly("id", &TagDetection::id)
      .def_readonly("hamming", &TagDetection::hamming)
      .def_readonly("decision_margin", &TagDetection::decision_margin)
      .def_property_readonly("corners", [](const TagDetection& d) { return Eigen::Matrix<double, 4, 2>(d.corners); })
      .def_property_readonly("center", [](const TagDetection& d) { return Eigen::Vector2d(d.center); })
      .def_readonly("tag_size", &TagDetection::tag_size)
      .def_property_readonly("pose", [](const TagDetection& d) { return d.pose; })
      .def_property_readonly("rotation", [](const TagDetection& d) { return Eigen::Matrix3d(d.pose.rotation); })
      .def_property_readonly("position", [](const TagDetection& d) { return Eigen::Vector3d(d.pose.position); })
      .def_readonly("reprojection_error", &TagDetection::reprojection_error)
      .def_readonly("candidates", &TagDetection::candidates)
      .def_readonly("chosen", &TagDetection::chosen)
      .def_readonly("ambiguous", &TagDetection::ambiguous)
      .def("__repr__", [](const TagDetection& d) {
        return "TagDetection(id=" + std::to_string(d.id) + ", margin=" + std::to_string(d.decision_margin) +
               ", reprojection_error=" + std::to_string(d.reprojection_error) + ")";
      });
}

// DetectorConfig (apriltag_tracker.h).
void bind_detector_config(py::module_& m) {
  py::class_<DetectorConfig>(m, "DetectorConfig",
                             "libapriltag's detector parameters (apriltag_tracker.h); defaults as the C++ struct. "
                             "AprilTagTracker(config=...) takes one; its .settings is a copy.")
      .def(py::init<>())
      .def_readwrite("decimate", &DetectorConfig::decimate,
                     "quad_decimate, in [1, 64]; the decimated image must be under 32768 px a side")
      .def_readwrite("sigma", &DetectorConfig::sigma, "quad_sigma, px, >= 0: blur before quad detection (0 = none)")
      .def_readwrite("threads", &DetectorConfig::threads, "detector threads, in [1, 64]")
      .def_readwrite("refine_edges", &DetectorConfig::refine_edges, "snap quad edges to strong gradients")
      .def_readwrite("decode_sharpening", &DetectorConfig::decode_sharpening, ">= 0, sharpening of the code bits")
      .def_readwrite("max_hamming", &DetectorConfig::max_hamming, "bits the decoder may correct, in [0, 2]")
      .def_readwrite("refine_corners", &DetectorConfig::refine_corners, "sub-pixel corners from the edges' gradients")
      .def_readwrite("min_decision_margin", &DetectorConfig::min_decision_margin,
                     ">= 0: detections with a lower decision margin are dropped")
      .def_readwrite("ambiguity_ratio", &DetectorConfig::ambiguity_ratio,
                     ">= 1: the second flip candidate is plausible within max(ratio * best, best + pixels) px")
      .def_readwrite("ambiguity_pixels", &DetectorConfig::ambiguity_pixels, "px, >= 0 (see ambiguity_ratio)");
}

// RenderConfig (offscreen_renderer.h) and MarkerObserverConfig
// (marker_observer.h), each bound once with the structs' defaults; the
// constructors take them as config=..., and their keywords default to them.
void bind_render_config(py::module_& m) {
  py::class_<RenderConfig>(m, "RenderConfig",
                           "Settings of an OffscreenRenderer (offscreen_renderer.h); defaults as the C++ struct.")
      .def(py::init<>())
      .def_readwrite("show_sites", &RenderConfig::show_sites,
                     "draw the model's sites (off: a site at a tag's centre would cover its code)")
      .def_readwrite("shadows", &RenderConfig::shadows,
                     "shadow maps of the lights (off: about 20x a plain frame on CPU-only Mesa llvmpipe)")
      .def_readwrite("reflections", &RenderConfig::reflections, "planar reflections (one extra pass per mirror)")
      .def_readwrite("samples", &RenderConfig::samples,
                     "multisamples of the off-screen buffer, in [0, 16]; -1 = the model's offsamples");
}

void bind_marker_observer_config(py::module_& m) {
  py::class_<MarkerObserverConfig>(m, "MarkerObserverConfig",
                                   "Settings of a MarkerObserver (marker_observer.h); defaults as the C++ struct.")
      .def(py::init<>())
      .def_readwrite("family", &MarkerObserverConfig::family, "AprilTag family of the markers")
      .def_property(
          "backend", [](const MarkerObserverConfig& c) { return to_string(c.backend); },
          [](MarkerObserverConfig& c, const std::string& v) { c.backend = parse_gl_backend(v); },
          "GL backend: 'auto' (EGL, then OSMesa; MUJOCO_GL=egl|osmesa chooses), 'egl' or 'osmesa'")
      .def_readwrite("detector", &MarkerObserverConfig::detector,
                     "DetectorConfig of the tracker (a reference: c.detector.decimate = 2 changes c)")
      .def_readwrite("render", &MarkerObserverConfig::render,
                     "RenderConfig of the renderer (a reference: c.render.samples = 4 changes c)")
      .def_readwrite("use_previous_pose", &MarkerObserverConfig::use_previous_pose,
                     "resolve a tag's flip ambiguity towards its pose in the last frame that saw it")
      .def_readwrite("keep_image", &MarkerObserverConfig::keep_image,
                     "keep the rendered image in each MarkerFrame (a copy of width*height*3 bytes)");
}

// AprilTagTracker (apriltag_tracker.h).
void bind_apriltag_tracker(py::module_& m) {
  py::class_<AprilTagTracker>(m, "AprilTagTracker", R"doc(
AprilTag detection with 6-D pose (libapriltag + OpenCV solvePnP IPPE_SQUARE).

Parameters
----------
family : str
    AprilTag family, default ``"tag36h11"``.
tag_size : float
    Edge of the detected (black) square in metres, > 0; per-id sizes with
    ``set_tag_size``.
K : (3, 3) array_like
    Camera intrinsics (fx, fy > 0, last row [0, 0, 1]).
dist : array_like or None
    OpenCV distortion coefficients (4, 5, 8, 12 or 14), None = none.
decimate : float
    quad_decimate >= 1 (faster, coarser quads).
sigma : float
    quad_sigma >= 0 px, blur before quad detection.
threads : int
    Detector threads, in [1, 64].
refine_edges : bool
decode_sharpening : float
max_hamming : int
    Bits the decoder may correct, in [0, 2].
refine_corners : bool
    Refine the corners by fitting lines to the square's edges (sub-pixel).
min_decision_margin : float
    Drop detections with a lower decision margin.
ambiguity_ratio, ambiguity_pixels : float
    The second flip candidate is plausible when its reprojection error is at
    most ``max(ratio * best, best + pixels)``.
config : DetectorConfig
    The second form, ``AprilTagTracker(family, tag_size=..., K=..., dist=None,
    config=...)``: every detector setting from one DetectorConfig (whose
    defaults are the keywords' defaults above).

Raises
------
ValueError
    Unknown family, non-positive tag size, bad K, dist or settings.

Notes
-----
Poses: tag in the camera frame (OpenCV: x right, y down, z forward), tag frame
with x to the tag's right edge, y to its top edge, z out of the printed face;
always a proper rotation (det +1).

Threading: thread-safe, one detection at a time (an internal lock; the
detector keeps scratch state); ``detect`` releases the GIL.
)doc")
      .def(py::init([](const std::string& family, double tag_size, const Eigen::Matrix3d& K,
                       const std::optional<Eigen::VectorXd>& dist, double decimate, double sigma, int threads,
                       bool refine_edges, double decode_sharpening, int max_hamming, bool refine_corners, double min_decision_margin,
                       double ambiguity_ratio, double ambiguity_pixels) {
             return std::make_unique<AprilTagTracker>(
                 family, tag_size, K, dist.value_or(Eigen::VectorXd()),
                 detector_settings(decimate, sigma, threads, refine_edges, decode_sharpening, max_hamming,
                                   refine_corners, min_decision_margin, ambiguity_ratio, ambiguity_pixels));
           }),
           py::arg("family") = "tag36h11", py::kw_only(), py::arg("tag_size"), py::arg("K"),
           py::arg("dist") = py::none(), py::arg("decimate") = kDetector.decimate, py::arg("sigma") = kDetector.sigma,
           py::arg("threads") = kDetector.threads, py::arg("refine_edges") = kDetector.refine_edges,
           py::arg("decode_sharpening") = kDetector.decode_sharpening, py::arg("max_hamming") = kDetector.max_hamming,
           py::arg("refine_corners") = kDetector.refine_corners,
           py::arg("min_decision_margin") = kDetector.min_decision_margin,
           py::arg("ambiguity_ratio") = kDetector.ambiguity_ratio, py::arg("ambiguity_pixels") = kDetector.ambiguity_pixels)
      .def(py::init([](const std::string& family, double tag_size, const Eigen::Matrix3d& K,
                       const std::optional<Eigen::VectorXd>& dist, const DetectorConfig& config) {
             return std::make_unique<AprilTagTracker>(family, tag_size, K, dist.value_or(Eigen::VectorXd()), config);
           }),
           py::arg("family") = "tag36h11", py::kw_only(), py::arg("tag_size"), py::arg("K"),
           py::arg("dist") = py::none(), py::arg("config"), "From a DetectorConfig.")
      .def_property_readonly("family", &AprilTagTracker::family)
      .def_property_readonly("tag_size", &AprilTagTracker::tag_size, "default tag size, m")
      .def_property_readonly("K", [](const AprilTagTracker& t) { return Eigen::Matrix3d(t.camera_matrix()); })
      .def_property_readonly("dist", [](const AprilTagTracker& t) { return Eigen::VectorXd(t.distortion()); })
      .def_property_readonly("settings", [](const AprilTagTracker& t) { return t.settings(); },
                             "The DetectorConfig in use (a copy).")
      .def("set_tag_size", &AprilTagTracker::set_tag_size, py::arg("id"), py::arg("tag_size"),
           "Tag size in metres for one id, overriding the default.")
      .def("tag_size_for", &AprilTagTracker::tag_size_for, py::arg("id"))
      .def(
          "detect",
          [](AprilTagTracker& t, const py::handle& image, const py::object& previous) {
            ImageView view;
            py::array keep = image_arg(image, &view);
            const std::map<int, Pose> prev = previous_arg(previous);
            py::gil_scoped_release release;
            return t.detect(view, prev);
          },
          py::arg("image"), py::arg("previous") = py::none(), R"doc(
Detect tags and estimate their poses in the camera frame.

Parameters
----------
image : numpy.ndarray
    (H, W) gray or (H, W, 3) RGB uint8; read in place when its pixels are
    contiguous, else copied.
previous : dict or None
    Tag id -> previous pose (Pose, dict or (R, t)) in the camera frame; an
    ambiguous tag then takes the plausible candidate nearer it.

Returns
-------
list of TagDetection
    Sorted by id.

Raises
------
ValueError
    An image of the wrong dtype, shape or size.
)doc")
      .def(
          "detect_world",
          [](AprilTagTracker& t, const py::handle& image, const py::handle& camera_pose, const py::object& previous) {
            ImageView view;
            py::array keep = image_arg(image, &view);
            const Pose camera = pose_arg(camera_pose, "camera_pose");
            const std::map<int, Pose> prev = previous_arg(previous);
            py::gil_scoped_release release;
            return t.detect_world(view, camera, prev);
          },
          py::arg("image"), py::arg("camera_pose"), py::arg("previous") = py::none(), R"doc(
``detect`` with every pose mapped to the world frame.

Parameters
----------
image : numpy.ndarray
camera_pose : Pose or dict
    The camera's OpenCV frame in the world (``OffscreenRenderer.camera_pose``).
previous : dict or None
    Tag id -> previous world pose.

Returns
-------
list of TagDetection
    Poses and candidates in the world frame.
)doc");
}

// MarkerSpec and tagged_markers (marker_observer.h).
void bind_marker_spec(py::module_& m) {
  py::class_<MarkerSpec>(m, "MarkerSpec", "A marker: site name, tag id and tag size (m).")
      .def_readonly("site", &MarkerSpec::site)
      .def_readonly("tag_id", &MarkerSpec::tag_id)
      .def_readonly("tag_size", &MarkerSpec::tag_size)
      .def("__repr__", [](const MarkerSpec& s) {
        return "MarkerSpec('" + s.site + "', tag_id=" + std::to_string(s.tag_id) + ", tag_size=" +
               std::to_string(s.tag_size) + ")";
      });
  m.def(
      "tagged_markers", [](const sim::Plant& plant) { return tagged_markers(plant.model()); }, py::arg("plant"),
      "The model's markers that carry a tag (numeric \"tag:<site>\" = \"ID SIZE_M\"), in site order.");
}

// MarkerFrame (marker_observer.h).
void bind_marker_frame(py::module_& m) {
  py::class_<MarkerFrame>(m, "MarkerFrame", R"doc(
One observation by a MarkerObserver.

Attributes
----------
time : float
    Plant time, s.
poses : dict
    Marker (site) name -> dict with ``position`` (3,), ``rotation`` (3, 3)
    (world frame, site frame = tag frame), ``tag_id``, ``reprojection_error``
    (px), ``decision_margin``, ``ambiguous``; only the markers seen in this
    frame.
ground_truth : dict
    Every marker name -> dict with ``position`` and ``rotation`` from MuJoCo.
detections : list of TagDetection
    Every detection (world frame), tags of other ids included.
camera_pose : Pose
render_seconds, detect_seconds : float
    Wall time of rendering and of detection + pose.
image : numpy.ndarray or None
    The rendered image when the observer keeps images.
)doc")
      .def_readonly("time", &MarkerFrame::time)
      .def_property_readonly("poses",
                             [](const MarkerFrame& f) {
                               py::dict d;
                               for (const auto& e : f.poses) d[py::str(e.first)] = observed_dict(e.second);
                               return d;
                             })
      .def_property_readonly("ground_truth",
                             [](const MarkerFrame& f) {
                               py::dict d;
                               for (const auto& e : f.ground_truth) d[py::str(e.first)] = pose_dict(e.second);
                               return d;
                             })
      .def_readonly("detections", &MarkerFrame::detections)
      .def_property_readonly("camera_pose", [](const MarkerFrame& f) { return f.camera_pose; })
      .def_readonly("render_seconds", &MarkerFrame::render_seconds)
      .def_readonly("detect_seconds", &MarkerFrame::detect_seconds)
      .def_property_readonly("image", [](const MarkerFrame& f) -> py::object {
        if (f.image.data.empty()) return py::none();
        return to_numpy(f.image);
      });
}

// MarkerObserver (marker_observer.h).
void bind_marker_observer(py::module_& m) {
  py::class_<MarkerObserver>(m, "MarkerObserver", R"doc(
Render a plant from one camera, detect its AprilTag markers, report world poses.

Parameters
----------
plant : myoctl.sim.Plant
    Kept alive by the observer.
camera : str or int
    Model camera name or id.
width, height : int
    Image size in pixels.
markers : None, list of str, or dict
    None: the model's sites with a numeric ``tag:<site>`` = ``"ID SIZE_M"``;
    a list of such site names; or a dict site -> (tag_id, tag_size_m).
family : str
backend : {"auto", "egl", "osmesa"}
use_previous_pose : bool
    Resolve a tag's flip ambiguity towards its pose in the previous frame.
keep_image : bool
    Keep the rendered image in each frame.
show_sites, samples, shadows, reflections
    As for OffscreenRenderer.
decimate, sigma, threads, refine_edges, decode_sharpening, max_hamming, refine_corners, min_decision_margin, ambiguity_ratio, ambiguity_pixels
    As for AprilTagTracker.
config : MarkerObserverConfig
    The second form, ``MarkerObserver(plant, camera, width, height, markers,
    config=...)``: every setting from one MarkerObserverConfig (its nested
    ``detector`` and ``render`` included; its defaults are the keywords').

Raises
------
ValueError
    Unknown camera or site, no markers, duplicate tag ids, bad sizes or settings.

Notes
-----
Threading: not thread-safe in C++; from Python, calls on one observer are
serialised by its lock, and ``observe`` (which releases the GIL) also holds
the plant's lock, so the plant is not stepped while it is rendered.
)doc")
      .def(py::init([](sim::Plant& plant, const py::handle& camera, int width, int height, const py::object& markers,
                       const std::string& family, const std::string& backend, bool use_previous_pose,
                       bool keep_image, bool show_sites, int samples, bool shadows, bool reflections, double decimate,
                       double sigma, int threads,
                       bool refine_edges, double decode_sharpening, int max_hamming, bool refine_corners, double min_decision_margin,
                       double ambiguity_ratio, double ambiguity_pixels) {
             MarkerObserverConfig s;
             s.family = family;
             s.backend = parse_gl_backend(backend);
             s.use_previous_pose = use_previous_pose;
             s.keep_image = keep_image;
             s.render.show_sites = show_sites;
             s.render.samples = samples;
             s.render.shadows = shadows;
             s.render.reflections = reflections;
             s.detector = detector_settings(decimate, sigma, threads, refine_edges, decode_sharpening, max_hamming,
                                            refine_corners, min_decision_margin, ambiguity_ratio, ambiguity_pixels);
             const int cam = camera_arg(plant, camera);
             std::vector<MarkerSpec> specs = markers_arg(plant, markers);
             ObjectLock lock(plant);
             return std::make_unique<MarkerObserver>(plant, cam, width, height, std::move(specs), s);
           }),
           py::arg("plant"), py::arg("camera"), py::arg("width"), py::arg("height"), py::arg("markers") = py::none(),
           py::kw_only(), py::arg("family") = kObserver.family, py::arg("backend") = to_string(kObserver.backend),
           py::arg("use_previous_pose") = kObserver.use_previous_pose, py::arg("keep_image") = kObserver.keep_image,
           py::arg("show_sites") = kRender.show_sites, py::arg("samples") = kRender.samples,
           py::arg("shadows") = kRender.shadows, py::arg("reflections") = kRender.reflections,
           py::arg("decimate") = kDetector.decimate, py::arg("sigma") = kDetector.sigma,
           py::arg("threads") = kDetector.threads, py::arg("refine_edges") = kDetector.refine_edges,
           py::arg("decode_sharpening") = kDetector.decode_sharpening, py::arg("max_hamming") = kDetector.max_hamming,
           py::arg("refine_corners") = kDetector.refine_corners,
           py::arg("min_decision_margin") = kDetector.min_decision_margin,
           py::arg("ambiguity_ratio") = kDetector.ambiguity_ratio, py::arg("ambiguity_pixels") = kDetector.ambiguity_pixels,
           py::keep_alive<1, 2>())
      .def(py::init([](sim::Plant& plant, const py::handle& camera, int width, int height, const py::object& markers,
                       const MarkerObserverConfig& config) {
             const int cam = camera_arg(plant, camera);
             std::vector<MarkerSpec> specs = markers_arg(plant, markers);
             ObjectLock lock(plant);
             return std::make_unique<MarkerObserver>(plant, cam, width, height, std::move(specs), config);
           }),
           py::arg("plant"), py::arg("camera"), py::arg("width"), py::arg("height"), py::arg("markers") = py::none(),
           py::kw_only(), py::arg("config"), py::keep_alive<1, 2>(), "From a MarkerObserverConfig.")
      .def_property_readonly("settings", [](const MarkerObserver& o) { return o.settings(); },
                             "The MarkerObserverConfig in use (a copy).")
      .def(
          "observe",
          [](MarkerObserver& o) {
            ObjectLock lock(o, o.plant());
            return o.observe();
          },
          "Render the plant's current state, detect the markers, return a MarkerFrame.")
      .def(
          "ground_truth",
          [](const MarkerObserver& o) {
            std::map<std::string, Pose> truth;
            {
              ObjectLock lock(o.plant());
              truth = o.ground_truth();
            }
            py::dict d;
            for (const auto& e : truth) d[py::str(e.first)] = pose_dict(e.second);
            return d;
          },
          "Exact world poses of every marker now (dict name -> {'position', 'rotation'}).")
      .def(
          "predict_views",
          [](const MarkerObserver& o, const py::object& poses, double margin, double min_depth, double max_angle) {
            std::vector<Pose> world;
            if (py::isinstance<sim::ConfigurationReport>(poses)) {
              const auto& r = poses.cast<const sim::ConfigurationReport&>();
              for (Index i = 0; i < r.marker_positions.rows(); ++i) {
                world.push_back(pose_from_quaternion(r.marker_orientations.row(i).transpose(),
                                                     r.marker_positions.row(i).transpose(),
                                                     "poses.marker_orientations[" + std::to_string(i) + "]"));
              }
            } else if (py::isinstance<py::sequence>(poses) && !py::isinstance<py::str>(poses)) {
              const py::sequence seq = py::reinterpret_borrow<py::sequence>(poses);
              for (std::size_t i = 0; i < seq.size(); ++i) world.push_back(pose_arg(seq[i], "poses[" + std::to_string(i) + "]"));
            } else {
              throw std::invalid_argument("poses: expected a sim.ConfigurationReport or a sequence of poses");
            }
            VisibilityConfig config;
            config.margin = margin;
            config.min_depth = min_depth;
            config.max_angle = max_angle;
            ObjectLock lock(o.plant());
            return o.predict_views(world, config);
          },
          py::arg("poses"), py::arg("margin") = VisibilityConfig{}.margin,
          py::arg("min_depth") = VisibilityConfig{}.min_depth, py::arg("max_angle") = VisibilityConfig{}.max_angle,
          R"doc(
Where the camera would see the markers at `poses` (a sim.ConfigurationReport,
or one world pose per marker in `markers` order): a list of MarkerView. A
marker is visible when it projects inside the image with `margin` px to
spare, at least `min_depth` m in front, and its tag faces the camera within
`max_angle` rad. Occlusion is not modelled. No rendering.)doc")
      .def_property_readonly("markers", &MarkerObserver::markers)
      .def_property_readonly("camera", &MarkerObserver::camera, "camera id")
      .def_property_readonly("renderer", &MarkerObserver::renderer, py::return_value_policy::reference_internal)
      .def_property_readonly("tracker", &MarkerObserver::tracker, py::return_value_policy::reference_internal)
      .def("reset_tracking", locked(&MarkerObserver::reset_tracking), "Forget the previous poses used against the flip ambiguity.");
}

}  // namespace

void bind_vision(py::module_& m) {
  bind_pose(m);
  py::class_<MarkerView>(m, "MarkerView", "Where a camera would see a marker (visibility.h).")
      .def_readonly("u", &MarkerView::u, "px, column")
      .def_readonly("v", &MarkerView::v, "px, row")
      .def_readonly("depth", &MarkerView::depth, "m along the optical axis")
      .def_readonly("angle", &MarkerView::angle, "rad between the tag normal and the direction to the camera")
      .def_readonly("visible", &MarkerView::visible);
  bind_tag_families(m);
  bind_tag_textures(m);
  bind_render_config(m);
  bind_offscreen_renderer(m);
  bind_pose_candidate(m);
  bind_tag_detection(m);
  bind_detector_config(m);
  bind_apriltag_tracker(m);
  bind_marker_observer_config(m);
  bind_marker_spec(m);
  bind_marker_frame(m);
  bind_marker_observer(m);
}

}  // namespace myoctl::bindings
