// myoctl._core.sim: the MuJoCo plants (C++ myoctl::sim).
//
// A Plant's readings are overwritten by its next step, so step(), observe(),
// ground_truth() return copies owned by Python; the arrays of such a copy are
// read-only views into it (kept alive by it). The robot's description
// (Plant.description and the Plant properties that report it) is immutable:
// its arrays are read-only views that keep the plant alive.
#include <limits>

#include "bindings.h"
#include "myoctl/core/errors.h"
#include "myoctl/sim/configuration_check.h"
#include "myoctl/sim/site_kinematics.h"
#include "myoctl/sim/model_files.h"
#include "myoctl/sim/mujoco_handles.h"
#include "myoctl/sim/pam.h"
#include "myoctl/sim/plant.h"
#include "myoctl/sim/plant_description.h"

namespace myoctl::bindings {
namespace {

using namespace myoctl::sim;

// Model lookup and the MuJoCo version (model_files.h, mujoco_handles.h).
void bind_model_files(py::module_& m) {
  m.def("models", &bundled_models, "Names of the bundled MJCF models (sorted).");
  m.def("find_model", &find_model, py::arg("name_or_path"), "Path of a bundled model, or the given file.");
  m.def("model_search_path", &model_search_path, "Directories searched for bundled models, in order.");
  m.def("add_model_dir", &add_model_dir, py::arg("dir"), "Search `dir` for models too.");
  m.def("mujoco_version", &mujoco_version, "Version of the MuJoCo library in use.");
}

// GeomShape (plant.h): a geom's shape as the model states it.
void bind_geom_shape(py::module_& m) {
  py::class_<GeomShape>(m, "GeomShape", "A geom's shape as the model states it (Plant.geom_shape).")
      .def_readonly("type", &GeomShape::type, "'plane', 'sphere', 'capsule', 'ellipsoid', 'cylinder', 'box', 'mesh', ...")
      .def_readonly("size", &GeomShape::size,
                    "(3,) MuJoCo's size: box half-extents; sphere radius; capsule and cylinder radius, half-length "
                    "(along the geom's z)")
      .def_readonly("pos", &GeomShape::pos, "(3,) position in its body's frame, m")
      .def_readonly("quat", &GeomShape::quat, "(4,) orientation in its body's frame, w x y z")
      .def_readonly("body", &GeomShape::body, "the body it is on ('world' for the world's own geoms)")
      .def("__repr__", [](const GeomShape& g) { return "GeomShape(" + g.type + " on " + g.body + ")"; });
}

// PamConfig and the static PAM force law (pam.h).
void bind_pam_params(py::module_& m) {
  py::class_<PamConfig>(m, "PamConfig", R"doc(
Parameters of one McKibben pneumatic artificial muscle (see ``pam_static_force``).

Attributes are in SI units except pressures (bar, gauge) and the braid angle
(rad here; degrees in the MJCF text ``braid_angle_deg``).
)doc")
      .def(py::init<>())
      .def_readwrite("radius", &PamConfig::radius, "bladder radius r0 at rest length, m")
      .def_readwrite("braid_angle", &PamConfig::braid_angle, "braid angle theta0 at rest length, rad")
      .def_readwrite("rest_length", &PamConfig::rest_length, "rest length L0, m")
      .def_readwrite("tondu_k", &PamConfig::tondu_k, "Tondu & Lopez end-effect factor k (>= 1)")
      .def_readwrite("home_contraction", &PamConfig::home_contraction, "contraction at the home posture")
      .def_readwrite("damping", &PamConfig::damping, "viscous term, N s/m")
      .def_readwrite("friction", &PamConfig::friction, "Coulomb friction at zero pressure, N")
      .def_readwrite("friction_per_bar", &PamConfig::friction_per_bar, "growth of the friction, N/bar")
      .def_readwrite("presliding", &PamConfig::presliding, "Dahl pre-sliding displacement, m")
      .def_readwrite("passive_stiffness", &PamConfig::passive_stiffness, "stretch below rest length, N per unit strain")
      .def_readwrite("p_max", &PamConfig::p_max, "pressure limit, bar")
      .def_readwrite("lag_inflate", &PamConfig::lag_inflate, "pressure time constant while filling, s")
      .def_readwrite("lag_deflate", &PamConfig::lag_deflate, "pressure time constant while venting, s")
      .def_readwrite("valve_dead_time", &PamConfig::valve_dead_time, "valve and tube dead time, s");
  m.def(
      "pam_static_force",
      [](const PamConfig& params, double pressure_bar, double contraction) {
        check_in_range("pressure_bar", pressure_bar, -std::numeric_limits<double>::max(),
                       std::numeric_limits<double>::max());
        check_in_range("contraction", contraction, -std::numeric_limits<double>::max(),
                       std::numeric_limits<double>::max());
        return pam_static_force(params, pressure_bar, contraction);
      },
      py::arg("params"), py::arg("pressure_bar"), py::arg("contraction"),
        R"doc(
Static McKibben force (Chou & Hannaford 1996 with Tondu & Lopez's factor k).

Parameters
----------
params : PamConfig
pressure_bar : float
    Gauge pressure, bar (negative counts as 0).
contraction : float
    (L0 - L) / L0.

Returns
-------
float
    pi r0^2 P [a (1 - k eps)^2 - b] in N, >= 0; 0 at or beyond the maximal contraction.
)doc");
  m.def("pam_max_contraction", &pam_max_contraction, py::arg("params"),
        "Maximal contraction (1 - sqrt(b/a)) / k, where the static force reaches zero.");
}

// Marker (plant_description.h).
void bind_marker(py::module_& m) {
  py::class_<Marker>(m, "Marker", "A marker site of a model and the AprilTag it carries (if any).")
      .def_readonly("name", &Marker::name, "site name")
      .def_readonly("site", &Marker::site, "MuJoCo site id")
      .def_readonly("body", &Marker::body, "name of the body carrying it")
      .def_readonly("tag_id", &Marker::tag_id, "tag36h11 id, -1 without a tag")
      .def_readonly("tag_size", &Marker::tag_size, "edge of the tag's black square, m (0 without a tag)")
      .def("__repr__", [](const Marker& k) {
        return "Marker(" + k.name + ", body=" + k.body + ", tag_id=" + std::to_string(k.tag_id) + ")";
      });
}

// SensorNoise (sensor_noise.h).
void bind_sensor_noise(py::module_& m) {
  py::class_<SensorNoise>(m, "SensorNoise", R"doc(
Sensor noise (std of white Gaussian noise) and quantisation (step; 0 =
continuous) per channel. A Plant's is its model's, or the one given as
Plant(..., noise=SensorNoise(length_std=5e-4, marker_position_std=5e-3)).
)doc")
      .def(py::init([](const py::kwargs& kw) {
             SensorNoise n;
             py::object o = py::cast(&n, py::return_value_policy::reference);
             for (const auto& item : kw) {
               const std::string key = py::str(item.first);
               if (!py::hasattr(o, key.c_str()) || key.rfind("_", 0) == 0 || key == "exact") {
                 throw std::invalid_argument("SensorNoise: unknown field '" + key + "'");
               }
               const double v = item.second.cast<double>();
               o.attr(key.c_str()) = v;
             }
             validate(n, "SensorNoise");
             return n;
           }),
           "Keyword arguments: any field below (default 0).")
      .def_readwrite("joint_position_std", &SensorNoise::joint_position_std, "rad (or m)")
      .def_readwrite("joint_position_step", &SensorNoise::joint_position_step, "rad (or m)")
      .def_readwrite("joint_velocity_std", &SensorNoise::joint_velocity_std, "rad/s")
      .def_readwrite("joint_velocity_step", &SensorNoise::joint_velocity_step, "rad/s")
      .def_readwrite("length_std", &SensorNoise::length_std, "m")
      .def_readwrite("length_step", &SensorNoise::length_step, "m")
      .def_readwrite("pressure_std", &SensorNoise::pressure_std, "bar")
      .def_readwrite("pressure_step", &SensorNoise::pressure_step, "bar")
      .def_readwrite("marker_position_std", &SensorNoise::marker_position_std, "m per axis")
      .def_readwrite("marker_rotation_std", &SensorNoise::marker_rotation_std, "rad per axis")
      .def_property_readonly("exact", &SensorNoise::exact, "True when no channel has noise or quantisation");
}

// Observation (plant.h): a Python-owned copy of a reading.
void bind_observation(py::module_& m) {
  py::class_<Observation>(m, "Observation", R"doc(
What the plant's sensors report at the end of a control period: noisy and
quantised as the model configures. A copy owned by Python: the plant's next
step does not change it. Its arrays are read-only views into it (``.copy()``
one to modify it).
)doc")
      .def_readonly("time", &Observation::time, "simulated time since reset, s")
      .def_readonly("marker_positions", &Observation::marker_positions, "(n_markers, 3) world positions, m")
      .def_readonly("marker_orientations", &Observation::marker_orientations,
                    "(n_markers, 4) unit quaternions (w, x, y, z) of the marker frames in the world")
      .def_readonly("actuator_lengths", &Observation::actuator_lengths,
                    "(n_commands,) tendon lengths in m (muscles, PAMs); joint angles in rad (joint actuators)")
      .def_readonly("pressures", &Observation::pressures, "(n_pams,) PAM gauge pressures, bar")
      .def_readonly("joint_positions", &Observation::joint_positions, "(n_joints,) rad or m")
      .def_readonly("joint_velocities", &Observation::joint_velocities, "(n_joints,) rad/s or m/s");
}

// DynamicsSample (plant.h).
void bind_dynamics_sample(py::module_& m) {
  py::class_<DynamicsSample>(m, "DynamicsSample", R"doc(
One consistent inverse-dynamics sample: the state at the start of the last
physics step of a control period, its acceleration and the actuator torques.
)doc")
      .def_readonly("time", &DynamicsSample::time, "s")
      .def_readonly("joint_positions", &DynamicsSample::joint_positions, "(n_joints,)")
      .def_readonly("joint_velocities", &DynamicsSample::joint_velocities, "(n_joints,)")
      .def_readonly("joint_accelerations", &DynamicsSample::joint_accelerations, "(n_joints,)")
      .def_readonly("joint_torques", &DynamicsSample::joint_torques,
                    "(n_joints,) generalised actuator force on each joint, N m or N");
}

// GroundTruth (plant.h).
void bind_ground_truth(py::module_& m) {
  py::class_<GroundTruth>(m, "GroundTruth",
                          "The exact state, for evaluation only (a copy; read-only arrays as in Observation).")
      .def_readonly("time", &GroundTruth::time, "s")
      .def_readonly("marker_positions", &GroundTruth::marker_positions, "(n_markers, 3) m")
      .def_readonly("marker_orientations", &GroundTruth::marker_orientations, "(n_markers, 4) (w, x, y, z)")
      .def_readonly("actuator_lengths", &GroundTruth::actuator_lengths, "(n_commands,) m or rad")
      .def_readonly("actuator_velocities", &GroundTruth::actuator_velocities, "(n_commands,) m/s or rad/s")
      .def_readonly("actuator_forces", &GroundTruth::actuator_forces,
                    "(n_commands,) N or N m, MuJoCo's sign (a pulling muscle or PAM is negative)")
      .def_readonly("applied_commands", &GroundTruth::applied_commands,
                    "(n_commands,) the commands acting now, after the dead time")
      .def_readonly("pressures", &GroundTruth::pressures, "(n_pams,) bar")
      .def_readonly("pam_tensions", &GroundTruth::pam_tensions, "(n_pams,) N, >= 0")
      .def_readonly("pam_contractions", &GroundTruth::pam_contractions, "(n_pams,) (L0 - L) / L0")
      .def_readonly("joint_positions", &GroundTruth::joint_positions, "(n_joints,)")
      .def_readonly("joint_velocities", &GroundTruth::joint_velocities, "(n_joints,)")
      .def_readonly("dynamics", &GroundTruth::dynamics, "DynamicsSample of the last physics step");
}

// The read-only properties a Plant and its PlantDescription share (the same
// names, values and docstrings on both): what the model says about the robot.
template <typename T>
void def_description_properties(py::class_<T>& c) {
  c.def_property_readonly("n_commands", &T::n_commands)
      .def_property_readonly("command_min", &T::command_min, "(n_commands,) lower bounds")
      .def_property_readonly("command_max", &T::command_max, "(n_commands,) upper bounds")
      .def_property_readonly("physics_dt", &T::physics_dt, "physics step, s")
      .def_property_readonly("clamps_commands", &T::clamps_commands,
                             "True when out-of-range commands are clamped instead of rejected")
      .def_property_readonly("command_names", &T::command_names)
      .def_property_readonly("command_kinds",
                             [](const T& p) {
                               std::vector<std::string> k;
                               for (auto kind : p.command_kinds()) k.emplace_back(to_string(kind));
                               return k;
                             },
                             "'muscle', 'pam', 'position', 'pid', 'motor' or 'other' per command")
      .def_property_readonly("markers", &T::markers, "list of Marker")
      .def_property_readonly("marker_names", &T::marker_names)
      .def_property_readonly("joint_names", &T::joint_names, "hinge/slide joints, in qpos order")
      .def_property_readonly("camera_names", &T::camera_names)
      .def_property_readonly("model_path", &T::model_path)
      .def_property_readonly("sensor_noise", &T::sensor_noise, "SensorNoise of the model")
      .def_property_readonly("n_markers", &T::n_markers)
      .def_property_readonly("n_joints", &T::n_joints)
      .def_property_readonly("n_pams", &T::n_pams)
      .def_property_readonly("pam_commands", &T::pam_commands, "command index of each PAM")
      .def("pam_params", &T::pam_params, py::arg("i"), "PamConfig of PAM i (0 <= i < n_pams).")
      .def_property_readonly("n_pid_servos", &T::n_pid_servos)
      .def_property_readonly("pid_commands", &T::pid_commands, "command index of each PID servo")
      .def_property_readonly("pid_gains",
                             [](const T& p) {
                               py::list out;
                               for (const JointPidGains& g : p.pid_gains()) {
                                 py::dict d;
                                 d["kp"] = g.kp;
                                 d["ki"] = g.ki;
                                 d["kd"] = g.kd;
                                 d["torque_limit"] = g.torque_limit;
                                 out.append(d);
                               }
                               return out;
                             },
                             "per PID servo: dict of kp (N m/rad), ki (N m/(rad s)), kd (N m s/rad), "
                             "torque_limit (N m)")
      .def_property_readonly("stated_workspace", &T::stated_workspace,
                             "(3,) workspace extent the model states for its workspace marker, m")
      .def_property_readonly("workspace_marker", &T::workspace_marker, "index of that marker")
      .def_property_readonly("home_command", &T::home_command, "(n_commands,) the command that rests at home")
      .def_property_readonly("has_payload", &T::has_payload);
}

void bind_plant_description(py::module_& m) {
  py::class_<PlantDescription> c(m, "PlantDescription", R"doc(
What a Plant read once from its model: actuator kinds, ranges and names, PAM
parameters, markers and their tags, joints, cameras, sensor noise, the home
command, the stated workspace, the payload and the model's settings.

Immutable and read-only; reached through ``Plant.description`` (a view that
keeps its plant alive). Its arrays are read-only views. It never changes, not
through faults either (``set_payload``, ``set_body_offset`` and
``block_joint`` change the plant, not its description).
)doc");
  def_description_properties(c);
  c.def_property_readonly("default_control_dt", &PlantDescription::default_control_dt,
                          "the model's control period (myoctl_control_dt, else 10 physics steps), s")
      .def_property_readonly("default_dead_time", &PlantDescription::default_dead_time,
                             "the model's command dead time (myoctl_dead_time, else 0), s")
      .def_property_readonly("home_actuator_lengths", &PlantDescription::home_actuator_lengths,
                             "(n_commands,) transmission lengths at the home posture, m or rad")
      .def_property_readonly("payload_nominal_mass", &PlantDescription::payload_nominal_mass,
                             "payload mass as loaded, kg (0 without a payload)")
      .def_property_readonly("payload_radius", &PlantDescription::payload_radius,
                             "radius of the payload sphere, m (0 without a payload)")
      .def("__repr__", [](const PlantDescription& d) {
        return "PlantDescription('" + d.model_path() + "', n_commands=" + std::to_string(d.n_commands()) +
               ", n_markers=" + std::to_string(d.n_markers()) + ", n_joints=" + std::to_string(d.n_joints()) + ")";
      });
}

void bind_plant(py::module_& m) {
  py::class_<Plant> c(m, "Plant", R"doc(
A simulated robot stepped at a fixed control period.

Parameters
----------
name_or_path : str
    A bundled model name (see ``models()``) or a path to an MJCF file.
control_dt : float, optional
    Control period in s, rounded to whole physics steps (default: the model's).
dead_time : float, optional
    Command dead time in s, rounded to whole physics steps (default: the model's).
dead_time_jitter : float
    A varying dead time, s: each control period the dead time is ``dead_time``
    plus a uniform draw of 0 .. ``dead_time_jitter`` (whole physics steps);
    commands never come out of order. 0: fixed.
seed : int
    Seed of the sensor noise.

Notes
-----
Commands: muscle activations in [0, 1], PAM desired pressures in bar
[0, p_max], servo target angles in rad (position servos and PID servos, whose
joint PID myoctl runs at every physics step), motor torques in N m (see
``command_kinds``). A command of the wrong length, NaN or out of range raises
ValueError (models with ``clamps_commands`` clamp out-of-range values).
Command ranges never exceed MuJoCo's +-1e10 (mjMAXVAL; MuJoCo zeroes every
control when one is beyond it), so ``applied_commands`` is what acts.

Threading: not thread-safe in C++ (one call at a time). From Python, calls on
one plant from several threads are serialised by a per-plant lock (``step``
releases the GIL, so distinct plants step in parallel); a renderer or marker
observer of the plant takes the same lock while it reads the plant.
)doc");
  c.def(py::init([](const std::string& name_or_path, std::optional<double> control_dt,
                       std::optional<double> dead_time, double dead_time_jitter, std::uint64_t seed,
                       std::optional<SensorNoise> noise) {
             PlantConfig c;
             c.control_dt = control_dt;
             c.dead_time = dead_time;
             c.dead_time_jitter = dead_time_jitter;
             c.seed = seed;
             c.noise = noise;
             return std::make_unique<Plant>(name_or_path, c);
           }),
           py::arg("name_or_path"), py::arg("control_dt") = py::none(), py::arg("dead_time") = py::none(),
           py::arg("dead_time_jitter") = PlantConfig{}.dead_time_jitter, py::arg("seed") = 0, py::arg("noise") = py::none(),
           "noise: a SensorNoise replacing the model's (None: the model's noise:* numerics).")
      .def_static("models", &Plant::models, "Names of the bundled models.")
      .def_property_readonly("control_dt", &Plant::control_dt, "control period, s")
      .def_property_readonly("physics_steps_per_control", &Plant::physics_steps_per_control)
      .def_property_readonly("dead_time", &Plant::dead_time, "command dead time, s")
      .def_property_readonly("dead_time_steps", &Plant::dead_time_steps, "command dead time, physics steps")
      .def_property_readonly("dead_time_jitter", &Plant::dead_time_jitter,
                             "largest extra dead time of a control period, s (0: fixed)")
      .def_property_readonly("dead_time_jitter_steps", &Plant::dead_time_jitter_steps,
                             "largest extra dead time of a control period, physics steps")
      .def_property_readonly("seed", &Plant::seed)
      .def("step", locked(&Plant::step), py::arg("command"), R"doc(
Apply a command for one control period.

Parameters
----------
command : ndarray, shape (n_commands,)

Returns
-------
Observation
    The sensors' reading at the end of the period (a copy).
)doc")
      .def("observe", locked(&Plant::observe), "The last reading (a copy).")
      .def("ground_truth", locked(&Plant::ground_truth),
           "The exact state now (GroundTruth, a copy); for evaluation only.")
      .def("reset", locked(&Plant::reset), py::arg("seed") = py::none(),
           "Back to time 0 at home, noise restarted from `seed` (default: the present seed). Faults are kept.")
      .def("home", locked(&Plant::home),
           "Teleport to the home posture at rest (time and noise go on); returns the new reading.")
      .def("set_joint_positions", locked(&Plant::set_joint_positions), py::arg("positions"),
           "Place the joints at `positions` (n_joints,) at rest; returns the new reading.")
      .def("block_joint", locked(&Plant::block_joint), py::arg("name"), "Hold joint `name` where it is now.")
      .def("release_joint", locked(&Plant::release_joint), py::arg("name"), "Undo block_joint.")
      .def_property_readonly("blocked_joints", locked(&Plant::blocked_joints))
      .def("set_equality_active", locked(&Plant::set_equality_active), py::arg("name"), py::arg("active"),
           "Turn the model's equality constraint `name` on or off (e.g. the weld that holds an object in the hand: "
           "off releases it). ValueError naming the model's constraints for an unknown name. clear_faults() "
           "restores the model's own activity.")
      .def("equality_active", locked(&Plant::equality_active), py::arg("name"),
           "Whether the equality constraint `name` is on.")
      .def("site_position", locked(&Plant::site_position), py::arg("site"),
           "World position (3,) of the model's site `site`, m, now (ground truth, for evaluation). ValueError "
           "listing the model's sites for an unknown name.")
      .def("body_pose", locked(&Plant::body_pose), py::arg("body"),
           "World pose of body `body` now: (position (3,), m; quaternion (4,), w x y z, w >= 0) (ground truth, "
           "for evaluation).")
      .def("contact_pairs", locked(&Plant::contact_pairs),
           "The (geom, geom) name pairs in contact now, each once (ground truth, for evaluation).")
      .def("geom_shape", locked(&Plant::geom_shape), py::arg("geom"),
           "The model's GeomShape of geom `geom` (its shape in its body's frame, as the model states it). "
           "ValueError listing the model's geoms for an unknown name.")
      .def("set_body_offset", locked(&Plant::set_body_offset), py::arg("body"), py::arg("pos"), py::arg("quat"), R"doc(
Move a body (and everything on it) relative to its nominal place in its parent.

Parameters
----------
body : str
pos : ndarray, shape (3,)
    Offset in the nominal body frame, m.
quat : ndarray, shape (4,)
    Rotation (w, x, y, z), normalised here. Zero ``pos`` and the identity restore the body.
)doc")
      .def("set_payload", locked(&Plant::set_payload), py::arg("mass"), "Payload mass in kg (models with a 'payload' body).")
      .def_property_readonly("payload_mass", locked(&Plant::payload_mass), "kg")
      .def("clear_faults", locked(&Plant::clear_faults), "Release all joints, remove body offsets, restore the payload.");
  def_description_properties(c);
  c.def_property_readonly("description", &Plant::description, py::return_value_policy::reference_internal,
                          "PlantDescription: what the plant read from its model (read-only; keeps the plant alive)");
}

void bind_configuration_check(py::module_& m) {
  py::class_<ConfigurationReport>(m, "ConfigurationReport", "What ConfigurationCheck.check found (a copy).")
      .def_readonly("contacts", &ConfigurationReport::contacts, "list of (geom, geom) name pairs in contact")
      .def_readonly("marker_positions", &ConfigurationReport::marker_positions, "(n_markers, 3) world, m")
      .def_readonly("marker_orientations", &ConfigurationReport::marker_orientations, "(n_markers, 4) (w, x, y, z)")
      .def_property_readonly("collides", &ConfigurationReport::collides, "any contact not present at home");
  py::class_<ConfigurationCheck>(m, "ConfigurationCheck", R"doc(
The robot's nominal model at a joint configuration, without touching the
plant: (self-)collisions and marker poses there (configuration_check.h), the
check motor babbling makes before it sends an action. Every geom may
collide; pairs MuJoCo filters (parent-child, welded to the world) and pairs
touching at home are not reported. Faults of the plant are not known to it.

Notes
-----
Threading: not thread-safe; calls on one object are serialised by its lock.
)doc")
      .def(py::init([](const Plant& plant) {
             ObjectLock<Gil::kKeep> lock(plant);
             return std::make_unique<ConfigurationCheck>(plant);
           }),
           py::arg("plant"))
      .def("check", locked(&ConfigurationCheck::check), py::arg("joint_positions"),
           "A ConfigurationReport at joint_positions ((n_joints,), rad, within the joints' ranges).")
      .def_property_readonly("n_joints", &ConfigurationCheck::n_joints);
}

void bind_site_kinematics(py::module_& m) {
  py::class_<SiteKinematics>(m, "SiteKinematics", R"doc(
The robot's kinematic model of one site (site_kinematics.h): its world
position and translational Jacobian at any joint configuration, from a copy
of the plant's nominal model (the plant's state and faults are untouched and
unknown to it). The ds_reaching controller's J and the demonstrations'
forward kinematics.

Notes
-----
Threading: not thread-safe; calls on one object are serialised by its lock.
)doc")
      .def(py::init([](const Plant& plant, const std::string& site) {
             ObjectLock<Gil::kKeep> lock(plant);
             return std::make_unique<SiteKinematics>(plant, site);
           }),
           py::arg("plant"), py::arg("site"))
      .def_property_readonly("n_joints", &SiteKinematics::n_joints)
      .def_property_readonly("site", &SiteKinematics::site)
      .def(
          "position",
          [](SiteKinematics& k, const Vector& joint_positions) {
            ObjectLock<Gil::kKeep> lock(k);
            Vector out(3);
            k.position(joint_positions, out);
            return out;
          },
          py::arg("joint_positions"), "The site's world position (3,), m, at joint_positions ((n_joints,), rad).")
      .def(
          "jacobian",
          [](SiteKinematics& k, const Vector& joint_positions) {
            ObjectLock<Gil::kKeep> lock(k);
            Vector position(3);
            Matrix jac(3, k.n_joints());
            k.jacobian(joint_positions, position, jac);
            return py::make_tuple(position, jac);
          },
          py::arg("joint_positions"),
          "(position (3,), J (3, n_joints) = d position / d joint_positions) at joint_positions.");
}

}  // namespace

void bind_sim(py::module_& m) {
  bind_model_files(m);
  bind_pam_params(m);
  bind_geom_shape(m);
  bind_marker(m);
  bind_sensor_noise(m);
  bind_observation(m);
  bind_dynamics_sample(m);
  bind_ground_truth(m);
  bind_plant_description(m);
  bind_plant(m);
  bind_configuration_check(m);
  bind_site_kinematics(m);
}

}  // namespace myoctl::bindings
