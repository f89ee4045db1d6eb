"""Property-based checks of every bound entry point of ``myoctl._core``.

Run by test_properties.py in child processes (one per area, restarted after
a crash), so that a segfault or a sanitizer abort is a test failure naming
the entry point and the example instead of a dead pytest. Also runnable by
hand to reproduce one entry point:

    python tests/python/property_driver.py --examples 200 gp.SEKernel.cross

The property of every entry point: called with arguments of random shapes,
dtypes, memory layouts and values (NaN, Inf, 1e300, -0.0, subnormals, sizes
0 and huge, ints beyond int64, wrong types), it either returns values that
are finite, or raises one of ALLOWED_ERRORS. Anything else (another exception
type, a non-finite result, a crash, a hang) is a finding.

The entry points are enumerated from the module (entry_points()), the
arguments derived from pybind11's signatures (parse_signature()), and the
objects the methods are called on come from FACTORIES, one list of small
valid instances per bound class. A class or parameter type this file cannot
build is reported by test_properties.py as uncovered.
"""
from __future__ import annotations

import argparse
import faulthandler
import json
import os
import re
import sys
import tempfile
import types
import warnings

import numpy as np
from hypothesis import HealthCheck, Phase, given, settings
from hypothesis import strategies as st

import myoctl  # noqa: F401  (adds the bundled model directory)
from myoctl import _core

# The errors a hostile caller may get: a bad argument, a bad file, too much
# memory asked for, a wrong type, and a call the object is not ready for
# (StateError: a model used before fit; a RuntimeError of its own, so any
# other RuntimeError is still a finding).
ALLOWED_ERRORS = (ValueError, OSError, MemoryError, TypeError, _core.StateError)

# Seconds one call may take before the child dumps its stack and exits: a
# hang is a finding too (reported with the call that hung).
CALL_TIMEOUT = 30.0

# Dunder methods that are Python protocol, not a myoctl entry point.
PROTOCOL = {"__init_subclass__", "__subclasshook__", "__new__", "__dir__", "__format__",
            "__reduce__", "__reduce_ex__", "__sizeof__", "__getattribute__", "__setattr__",
            "__delattr__"}

MODEL = "arm2_muscle4"          # a small muscle arm (2 joints, 4 muscles)
CAMERA_MODEL = "manipulator6_markers"  # the model with cameras and tags


# --- the entry points ---------------------------------------------------------

def _areas():
    yield "", _core
    for name in sorted(dir(_core)):
        obj = getattr(_core, name)
        if isinstance(obj, types.ModuleType) and obj.__name__.startswith("myoctl._core"):
            yield name + ".", obj


def entry_points():
    """Every bound callable: {qualified name: (kind, owner class or None, attribute)}.

    kind is "function", "method" (instance methods, constructors, static
    methods, __call__ ...), "getter" or "setter" (a property).
    """
    out = {}
    for prefix, mod in _areas():
        for name in sorted(dir(mod)):
            if name.startswith("_"):
                continue
            obj = getattr(mod, name)
            if isinstance(obj, types.ModuleType):
                continue
            if isinstance(obj, type):
                for attr, value in sorted(vars(obj).items()):
                    if attr.startswith("_") and not attr.startswith("__"):
                        continue  # pybind11's own hooks (_pybind11_conduit_v1_)
                    q = f"{prefix}{name}.{attr}"
                    if isinstance(value, property):
                        out[q] = ("getter", obj, attr)
                        if value.fset is not None:
                            out[q + ".set"] = ("setter", obj, attr)
                    elif isinstance(value, staticmethod) or (
                            callable(value) and type(value).__name__ in ("instancemethod", "builtin_function_or_method")):
                        if attr in PROTOCOL or (attr.startswith("__") and not _signatures(getattr(obj, attr))):
                            continue
                        out[q] = ("method", obj, attr)
            elif callable(obj):
                out[prefix + name] = ("function", None, name)
    return out


def area_of(entry):
    return entry.split(".")[0] if "." in entry else "core"


# --- pybind11 signatures ------------------------------------------------------

def _signatures(fn):
    doc = getattr(fn, "__doc__", None) or ""
    name = getattr(fn, "__name__", "")
    sigs = []
    for line in doc.splitlines():
        line = re.sub(r"^\d+\. ", "", line.strip())
        if line.startswith(name + "(") and ") -> " in line:
            sigs.append(line)
    return sigs


def _split_top(s):
    parts, depth, cur, quote = [], 0, "", None
    for ch in s:
        if quote:
            cur += ch
            if ch == quote:
                quote = None
            continue
        if ch in "'\"":
            quote = ch
        elif ch in "[(":
            depth += 1
        elif ch in "])":
            depth -= 1
        elif ch == "," and depth == 0:
            parts.append(cur.strip())
            cur = ""
            continue
        cur += ch
    if cur.strip():
        parts.append(cur.strip())
    return parts


def parse_signature(sig):
    """[(name, type string, has default, keyword only)] of one signature line."""
    inner = sig[sig.index("(") + 1: sig.rindex(") -> ")]
    params, kw_only = [], False
    for p in _split_top(inner):
        if p == "*":
            kw_only = True
            continue
        if p == "/":
            continue
        if p.startswith("**"):
            params.append((p[2:], "**kwargs", True, True))
            continue
        name, _, rest = p.partition(": ")
        typ, eq, _default = rest.partition(" = ")
        if name == "self":
            continue
        params.append((name, typ, bool(eq), kw_only))
    return params


# --- values -------------------------------------------------------------------

SPECIAL_FLOATS = [0.0, -0.0, 1.0, -1.0, 0.5, 2.0, 1e-3, 1e300, -1e300, 5e-324, -5e-324, 2.2e-308,
                  float("nan"), float("inf"), float("-inf"), 1e154, 2.0**31, 2.0**63, 1e30]
SPECIAL_INTS = [0, 1, 2, 3, -1, -2, 2**31 - 1, 2**31, 2**32, 2**63 - 1, -2**63, 2**64, 10**6, 10**9]
HUGE = 10**6  # rows of a "huge" input: a zero-stride view, so it costs no memory to make

floats = st.one_of(st.sampled_from(SPECIAL_FLOATS), st.floats(-10.0, 10.0), st.floats())
ints = st.one_of(st.sampled_from(SPECIAL_INTS), st.integers(-3, 40))


def _vocabulary():
    words = set(_core.sim.models()) | set(_core.vision.tag_families()) | set(_core.registered_regressors())
    words |= {"oldest", "least_close", "inverse", "cholesky", "kmeans", "random", "equidistant", "auto",
              "egl", "osmesa", "glfw", "tanh", "fermi", "linear", "oja", "sanger", "arnoldi", "power",
              "dense", "spectra", "se", "SE", "LINEAR"}
    return sorted(words)


def strings(ctx):
    names = _vocabulary() + ctx.names
    paths = ["", ".", "saved.bin", "missing/dir/file.bin", "a" * 300, "bad\x00name", ctx.saved_path]
    return st.one_of(st.sampled_from(names), st.sampled_from(paths),
                     st.text(st.characters(blacklist_characters="/"), max_size=12))


def _fill(draw, shape, dtype):
    n = int(np.prod(shape)) if len(shape) else 1
    values = draw(st.lists(floats, min_size=min(n, 1), max_size=min(n, 8)))
    flat = np.resize(np.array(values if values else [0.0]), n)
    if np.issubdtype(dtype, np.integer) or dtype == np.bool_:
        flat = np.nan_to_num(flat, nan=0.0, posinf=0.0, neginf=0.0)
        flat = np.clip(flat, -2**40, 2**40)
    with np.errstate(all="ignore"):
        return flat.astype(dtype).reshape(shape)


@st.composite
def arrays(draw, ctx, fixed=None):
    """An array argument: mostly float64 of a plausible size, often not."""
    sizes = ctx.sizes
    dim = st.one_of(st.sampled_from(sizes), st.integers(0, 6))
    kind = draw(st.sampled_from(["vec", "vec", "mat", "mat", "col", "row", "3d", "huge", "scalar", "list", "none"]))
    if fixed is not None and draw(st.booleans()):
        shape = fixed
    elif kind == "vec":
        shape = (draw(dim),)
    elif kind in ("mat", "col", "row"):
        r, c = draw(dim), draw(dim)
        shape = {"mat": (r, c), "col": (r, 1), "row": (1, c)}[kind]
    elif kind == "3d":
        shape = (draw(dim), draw(dim), draw(st.integers(0, 3)))
    elif kind == "huge":
        if draw(st.booleans()):
            return np.broadcast_to(np.float64(draw(floats)), (HUGE,))
        return np.broadcast_to(np.float64(draw(floats)), (HUGE, draw(dim)))
    elif kind == "scalar":
        return draw(st.one_of(floats, ints))
    elif kind == "list":
        return draw(st.lists(st.one_of(floats, st.text(max_size=2)), max_size=4))
    else:
        return None
    dtype = draw(st.sampled_from([np.float64] * 4 + [np.float32, np.int64, np.int32, np.bool_, np.uint8,
                                                      object, np.complex128]))
    a = _fill(draw, shape, np.float64 if dtype is object else dtype)
    if dtype is object:
        a = a.astype(object)
    layout = draw(st.sampled_from(["C", "C", "F", "strided", "readonly"]))
    if layout == "F":
        a = np.asfortranarray(a)
    elif layout == "strided" and a.ndim >= 1 and a.size:
        big = np.repeat(a, 2, axis=0)
        a = big[::2]
    elif layout == "readonly":
        a = a.copy()
        a.setflags(write=False)
    return a


def _fixed_shape(typ):
    m = re.search(r'"\[(\d+), (\d+)\]"', typ)
    if m:
        r, c = int(m.group(1)), int(m.group(2))
        return (r,) if c == 1 else (r, c)
    return None


def strategy_for(typ, ctx):
    """A strategy for one parameter's pybind11 type, or None when unknown."""
    optional = typ.endswith("| None")
    base = typ[: -len("| None")].strip() if optional else typ
    s = None
    if "NDArray" in base or "ArrayLike" in base:
        s = arrays(ctx, _fixed_shape(base))
    elif base.startswith("typing.SupportsInt"):
        s = st.one_of(ints, st.sampled_from([1.5, "2", None]))
    elif base.startswith("typing.SupportsFloat"):
        s = st.one_of(floats, st.sampled_from([2**64, "1.0", None]))
    elif base == "bool":
        s = st.one_of(st.booleans(), st.sampled_from([0, 2, None, "yes"]))
    elif base == "str":
        s = st.one_of(strings(ctx), st.sampled_from([None, 3]))
    elif base == "object":
        # A valid Pose too: many `object` parameters take one, and only a
        # valid argument reaches the code after the checks.
        s = st.one_of(arrays(ctx), strings(ctx), ints, st.dictionaries(st.integers(0, 3), arrays(ctx), max_size=2),
                      st.sampled_from(range(len(FACTORIES[vis.Pose]))).map(lambda i: make(vis.Pose, i)),
                      st.sampled_from(ctx.objects()) if ctx.objects() else st.none())
    elif base == "**kwargs":
        s = st.dictionaries(st.one_of(st.sampled_from(ctx.kwarg_names), st.text(max_size=6)),
                            st.one_of(floats, ints, st.booleans(), strings(ctx)), max_size=3)
    elif base.startswith(("collections.abc.Sequence[", "list[")) and base.endswith("]"):
        inner = strategy_for(base[base.index("[") + 1:-1], ctx)
        if inner is None:
            return None
        s = st.one_of(st.lists(inner, max_size=3), st.sampled_from([None, 1, "x"]))
    elif base.startswith("myoctl._core."):
        cls = resolve(base)
        if cls is None or not FACTORIES.get(cls):
            return None
        s = st.one_of(st.sampled_from(range(len(FACTORIES[cls]))).map(lambda i, c=cls: make(c, i)),
                      st.sampled_from([None, 1]))
    if s is None:
        return None
    return st.one_of(s, st.none()) if optional else s


def resolve(dotted):
    obj = myoctl
    for part in dotted.split(".")[1:]:
        obj = getattr(obj, part, None)
        if obj is None:
            return None
    return obj if isinstance(obj, type) else None


# --- instances to call methods on ----------------------------------------------

_plants = {}


def plant(name=MODEL):
    # One plant per model per child: loading a model is the slowest step.
    if name not in _plants:
        _plants[name] = _core.sim.Plant(name)
    _plants[name].reset(0)
    return _plants[name]


def _data(n, d, m, seed=0):
    rng = np.random.default_rng(seed)
    X = rng.uniform(-1, 1, (n, d))
    return X, np.sin(X[:, :1]) + 0.1 * np.arange(m)[None, :] * X[:, -1:]


def _fitted(model, n=12):
    X, Y = _data(n, model.n_inputs, model.n_outputs)
    for x, y in zip(X, Y):
        model.update(x, y)
    return model


def _gp_fitted():
    g = _core.gp.GaussianProcess(_core.gp.SEKernel(np.ones(2)))
    g.fit(*_data(10, 2, 1))
    return g


def _vrc():
    g = _core.gp.GaussianProcess(_core.gp.SEKernel(np.ones(3)))
    g.fit(*_data(10, 3, 1))
    return _core.control.VarianceRegularizedController([g])


def _hyper_fit():
    X, Y = _data(15, 2, 1)
    return _core.gp.fit_hyperparameters(X, Y, _core.gp.SEKernel(np.ones(2)), restarts=0, max_evaluations=20)


def _babbling():
    p = plant()
    goals = np.array([[0.1, 0.2, 0.0], [0.15, 0.1, 0.0]])
    cfg = _core.control.GoalBabblingConfig()
    return _core.control.GoalBabbling(p.n_joints * 2, 3, np.asarray(p.command_min), np.asarray(p.command_max),
                                      goals, cfg)


_gl = {}


def _observer():
    # One renderer and one observer per child (each holds a GL context, the
    # slowest thing to make); their constructors are exercised on their own.
    if "observer" not in _gl:
        _gl["observer"] = _core.vision.MarkerObserver(plant(CAMERA_MODEL), 0, 64, 48)
    return _gl["observer"]


def _renderer():
    if "renderer" not in _gl:
        _gl["renderer"] = _core.vision.OffscreenRenderer(plant(CAMERA_MODEL), 64, 48)
    return _gl["renderer"]


def _tracker():
    return _core.vision.AprilTagTracker(tag_size=0.05, K=np.array([[200.0, 0, 80], [0, 200.0, 80], [0, 0, 1]]))


def _detections():
    img = np.full((160, 160), 255, np.uint8)
    img[30:130, 30:130] = _core.vision.make_tag_image("tag36h11", 3, 100)
    d = _tracker().detect(img)
    assert d, "the tag test image must be detected"
    return d[0]


gp, rs, sim, vis, ctl = _core.gp, _core.reservoir, _core.sim, _core.vision, _core.control
bs = _core.bodyscheme
dsm = _core.ds


def _gmm():
    X = np.random.default_rng(0).normal(size=(40, 3))
    X[20:] += 4.0
    return dsm.fit_gaussian_mixture(X, dsm.GaussianMixtureConfig(n_components=2))


def _bs_config():
    c = bs.BodySchemeConfig()
    c.n_parts, c.n_actions = 3, 2
    c.local.sigma_translation, c.local.sigma_rotation = 0.005, 0.03
    return c


def _bs_trained():
    import planar_chain  # noqa: PLC0415  (beside this file)
    scheme = bs.BodyScheme(_bs_config())
    rng = np.random.default_rng(0)
    for _ in range(25):
        q = rng.uniform(-1.2, 1.2, 2)
        scheme.observe(q, planar_chain.observe(q, rng))
    return scheme


def _local_trained():
    scheme = _bs_trained()
    return scheme.model(scheme.structure()[0].model)

_SMALL_REGRESSOR = {"esn": {"n_units": 40}, "pcesn": {"n_units": 40}}

FACTORIES = {
    # The reservoirs at 40 units, not the default 600: the interface is the
    # same, and a 600-unit reservoir's spectral radius took 5 s per example
    # under clang's sanitizers (354 s of the sanitized property run's 494 s).
    _core.OnlineRegressor: [lambda n=n: _fitted(_core.make_regressor(n, 2, 1, **_SMALL_REGRESSOR.get(n, {})))
                            for n in _core.registered_regressors()]
                           + [lambda: _core.make_regressor("incremental_gp", 3, 2)],
    _core.Prediction: [lambda: _fitted(_core.make_regressor("incremental_gp", 2, 1)).predict(np.zeros(2))],
    # Warming up, tuning (a lag still to run) and tuned.
    _core.WarmupTunedRegressor: [lambda: _core.make_regressor("incremental_gp", 2, 1),
                                 lambda: _fitted(_core.make_regressor("ssgpr", 2, 1, n_features=5, warmup_samples=5,
                                                                      warmup_stride=1, warmup_lag=50,
                                                                      warmup_evaluations=5)),
                                 lambda: _fitted(_core.make_regressor("lwpr", 3, 2, warmup_samples=4, warmup_stride=1,
                                                                      warmup_lag=2))],
    gp.Kernel: [lambda: gp.SEKernel(np.ones(2)), lambda: gp.LinearKernel(), lambda: gp.SEKernel(np.ones(3), 2.0, 0.1)],
    gp.SEKernel: [lambda: gp.SEKernel(np.ones(2)), lambda: gp.SEKernel(np.array([0.5, 1.0, 2.0]), 1.5, 0.01)],
    gp.LinearKernel: [lambda: gp.LinearKernel(), lambda: gp.LinearKernel(2.0, 0.1)],
    gp.GaussianProcess: [lambda: gp.GaussianProcess(gp.SEKernel(np.ones(2))), _gp_fitted],
    gp.HyperparameterFit: [_hyper_fit],
    gp.IncrementalGP: [lambda: gp.IncrementalGP(gp.SEKernel(np.ones(2)), 20),
                       lambda: _fitted(gp.IncrementalGP(gp.SEKernel(np.ones(2)), 8, mode="cholesky")),
                       lambda: _fitted(gp.IncrementalGP(gp.SEKernel(np.ones(2)), 30, n_outputs=2))],
    gp.LocalGPSet: [lambda: gp.LocalGPSet(gp.SEKernel(np.ones(2))),
                    lambda: _fitted(gp.LocalGPSet(gp.SEKernel(np.full(2, 0.3)), max_models=4, max_points_per_model=5),
                                    30)],
    gp.LocalGPSetConfig: [lambda: gp.LocalGPSetConfig()],
    gp.IncrementalGPConfig: [lambda: gp.IncrementalGPConfig(), lambda: gp.LocalGPSetConfig().model],
    gp.IncrementalGPView: [lambda: _fitted(gp.LocalGPSet(gp.SEKernel(np.full(2, 0.3)), max_models=4,
                                                         max_points_per_model=5), 30).model(0)],
    gp.SSGPR: [lambda: gp.SSGPR(10, gp.SEKernel(np.ones(2))), lambda: _fitted(gp.SSGPR(5, gp.SEKernel(np.ones(2))))],
    gp.LWPR: [lambda: gp.LWPR(2, 1), lambda: _fitted(gp.LWPR(3, 2, init_d=4.0, max_receptive_fields=5), 30)],
    rs.BayesianLinearRegression: [lambda: rs.BayesianLinearRegression(3, 1),
                                  lambda: _fitted(rs.BayesianLinearRegression(2, 2, forgetting=0.99))],
    rs.EchoStateNetwork: [lambda: rs.EchoStateNetwork(2, 20), lambda: rs.EchoStateNetwork(1, 10, feedback=1)],
    rs.EsnConfig: [lambda: rs.EsnConfig()],
    rs.HebbianPCA: [lambda: rs.HebbianPCA(4, 2), lambda: _fitted_pca()],
    rs.PCESN: [lambda: rs.PCESN(2, 1, n_units=20), lambda: _fitted(rs.PCESN(3, 2, n_components=2, n_units=15))],
    rs.RidgeReadout: [lambda: rs.RidgeReadout(3, 1), lambda: _ridge_fitted()],
    ctl.BabblingStage: [lambda: ctl.BabblingStage.COLLECT],
    ctl.ExplorationNoiseConfig: [lambda: ctl.ExplorationNoiseConfig()],
    ctl.GoalBabbling: [_babbling],
    ctl.GoalBabblingConfig: [lambda: ctl.GoalBabblingConfig()],
    ctl.InverseKernel: [lambda: ctl.InverseKernel.SE],
    ctl.TrackingLearnerConfig: [lambda: ctl.TrackingLearnerConfig()],
    ctl.VarianceRegularizedController: [_vrc],
    ctl.CocontractionPid: [lambda: ctl.CocontractionPid(), lambda: ctl.CocontractionPid(kp=2.0, ki=1.0, kd=0.1)],
    ctl.CocontractionPidConfig: [lambda: ctl.CocontractionPidConfig(), lambda: ctl.CocontractionPid().config],
    ctl.VrcConfig: [lambda: ctl.VrcConfig(), lambda: _vrc().config],
    ctl.VrcStep: [lambda: _vrc().step(np.zeros(1), np.zeros(1))],
    gp.MinimizerConfig: [lambda: gp.MinimizerConfig(), lambda: ctl.VrcConfig().solver],
    sim.Plant: [plant, lambda: plant("arm4_pam8")],
    sim.PlantDescription: [lambda: plant().description, lambda: plant("arm4_pam8").description],
    sim.Observation: [lambda: plant().observe()],
    sim.GroundTruth: [lambda: plant().ground_truth(), lambda: plant("arm4_pam8").ground_truth()],
    sim.DynamicsSample: [lambda: plant().ground_truth().dynamics],
    sim.Marker: [lambda: plant(CAMERA_MODEL).markers[0]],
    sim.PamConfig: [lambda: sim.PamConfig(), lambda: plant("arm4_pam8").pam_params(0)],
    sim.ConfigurationCheck: [lambda: sim.ConfigurationCheck(plant(CAMERA_MODEL))],
    sim.SiteKinematics: [lambda: sim.SiteKinematics(plant("arm4_reach"), "grasp_center")],
    sim.GeomShape: [lambda: plant("arm4_reach").geom_shape("thumb")],
    sim.ConfigurationReport: [lambda: sim.ConfigurationCheck(plant(CAMERA_MODEL)).check(np.zeros(6))],
    sim.SensorNoise: [lambda: sim.SensorNoise(), lambda: sim.SensorNoise(joint_position_std=0.01)],
    vis.AprilTagTracker: [_tracker],
    vis.DetectorConfig: [lambda: _tracker().settings, lambda: vis.DetectorConfig()],
    vis.RenderConfig: [lambda: vis.RenderConfig(), lambda: _renderer().settings],
    vis.MarkerObserverConfig: [lambda: vis.MarkerObserverConfig(), lambda: _observer().settings],
    vis.MarkerFrame: [lambda: _observer().observe()],
    vis.MarkerObserver: [_observer],
    vis.MarkerView: [lambda: _observer().predict_views(sim.ConfigurationCheck(plant(CAMERA_MODEL)).check(np.zeros(6)))[0]],
    vis.MarkerSpec: [lambda: vis.tagged_markers(plant(CAMERA_MODEL))[0]],
    vis.OffscreenRenderer: [_renderer],
    vis.Pose: [lambda: vis.Pose(), lambda: _detections().pose],
    vis.PoseCandidate: [lambda: _detections().candidates[0]],
    vis.TagDetection: [_detections],
    vis.TagFamilyLayout: [lambda: vis.tag_family_layout("tag36h11")],
    bs.LocalModelConfig: [lambda: bs.LocalModelConfig(), lambda: _bs_config().local],
    bs.BodySchemeConfig: [lambda: bs.BodySchemeConfig(), _bs_config],
    bs.LocalModel: [lambda: bs.LocalModel(0, 1, [0], 2), _local_trained],
    bs.BodyScheme: [lambda: bs.BodyScheme(_bs_config()), _bs_trained],
    bs.ObserveReport: [lambda: bs.BodyScheme(_bs_config()).observe(np.zeros(2), [vis.Pose()] * 3)],
    bs.StructureEdge: [lambda: _bs_trained().structure()[0]],
    bs.TestError: [lambda: _local_trained().test_error],
    bs.TreeEdge: [lambda: bs.TreeEdge(0, 1, 0, 0.5)],
    dsm.GaussianMixtureConfig: [lambda: dsm.GaussianMixtureConfig(), lambda: dsm.GaussianMixtureConfig(n_components=3)],
    dsm.GaussianMixture: [_gmm, lambda: dsm.GaussianMixture([1.0], [[0.0, 1.0]], [np.eye(2)])],
    dsm.GaussianMixtureRegression: [lambda: dsm.GaussianMixtureRegression(_gmm(), [0], [1, 2]),
                                    lambda: dsm.GaussianMixtureRegression(_gmm(), [2, 0], [1])],
    dsm.ReachingModulationConfig: [lambda: dsm.ReachingModulationConfig(),
                                   lambda: dsm.ReachingModulationConfig(alpha=0.5, gamma0=0.2)],
    dsm.ReachingModulation: [lambda: dsm.ReachingModulation(np.ones(4), np.ones(3)),
                             lambda: dsm.ReachingModulation(np.full(2, 0.4), np.ones(2),
                                                            dsm.ReachingModulationConfig(gamma0=0.0))],
    dsm.TaskModelKind: [lambda: dsm.TaskModelKind.VELOCITY, lambda: dsm.TaskModelKind.ACCELERATION],
    dsm.TaskModel: [lambda: dsm.TaskModel(_gmm(), dsm.TaskModelKind.ACCELERATION, 1),
                    lambda: dsm.TaskModel(_gmm(), dsm.TaskModelKind.VELOCITY, 2, tau=0.5)],
    dsm.BicSelection: [lambda: dsm.fit_gaussian_mixture_bic(_gmm().sample(30, 1), 2)],
}


def _fitted_pca():
    p = rs.HebbianPCA(3, 2, learning_rate=0.01)
    X, _ = _data(20, 3, 1)
    for x in X:
        p.update(x)
    return p


def _ridge_fitted():
    r = rs.RidgeReadout(3, 2)
    r.fit(*_data(10, 3, 2))
    return r


def make(cls, i):
    return FACTORIES[cls][i % len(FACTORIES[cls])]()


class Context:
    """What argument strategies of one call may use: sizes and names of the instance."""

    def __init__(self, instance=None, saved_path=""):
        self.instance = instance
        self.saved_path = saved_path
        self.sizes = [0, 1, 2, 3]
        self.names = []
        self.kwarg_names = ["seed", "noise_var", "max_points", "mode", "n_units", "forgetting", "kernel",
                            "lengthscales", "joint_position_std", "pressure_std", "exact"]
        if instance is not None:
            for attr in dir(instance):
                if attr.startswith("n_") or attr in ("size", "width", "height"):
                    try:
                        v = getattr(instance, attr)
                    except Exception:  # a getter that fails is checked by its own property
                        continue
                    if isinstance(v, int) and 0 <= v <= 10**4:
                        self.sizes.append(v)
                if attr.endswith("_names"):
                    try:
                        self.names += [str(n) for n in getattr(instance, attr)]
                    except Exception:
                        continue

    def objects(self):
        return [self.instance] if self.instance is not None else []


# --- the property ---------------------------------------------------------------

class Finding(AssertionError):
    pass


def check_finite(value, where="result"):
    """Raise Finding when a returned value holds NaN or Inf."""
    if isinstance(value, np.ndarray):
        if value.dtype.kind in "fc" and not np.all(np.isfinite(value)):
            raise Finding(f"non-finite values in {where} (shape {value.shape})")
    elif isinstance(value, float):
        if not np.isfinite(value):
            raise Finding(f"non-finite {where}: {value}")
    elif isinstance(value, (tuple, list)):
        for i, v in enumerate(value):
            check_finite(v, f"{where}[{i}]")
    elif isinstance(value, dict):
        for k, v in value.items():
            check_finite(v, f"{where}[{k!r}]")
    elif isinstance(value, _core.Prediction):
        check_finite(np.asarray(value.mean), where + ".mean")
        check_finite(np.asarray(value.variance), where + ".variance")


def describe(value):
    """A short, readable form of an argument (arrays by shape, dtype, layout, values)."""
    if isinstance(value, np.ndarray):
        flags = "F" if value.flags.f_contiguous and not value.flags.c_contiguous else (
            "C" if value.flags.c_contiguous else f"strides={value.strides}")
        head = value.ravel()[:6].tolist() if value.size and value.strides != (0,) * value.ndim else (
            value.ravel()[:1].tolist() if value.size else [])
        ro = "" if value.flags.writeable else ", readonly"
        return f"array(shape={value.shape}, dtype={value.dtype}, {flags}{ro}, values={head})"
    if isinstance(value, dict):
        return "{" + ", ".join(f"{k!r}: {describe(v)}" for k, v in value.items()) + "}"
    if isinstance(value, (list, tuple)):
        return type(value)(describe(v) for v in value).__repr__()
    if isinstance(value, str) and len(value) > 40:
        return repr(value[:20] + "...") + f"(len {len(value)})"
    text = repr(value)
    return text if len(text) < 80 else text[:77] + "..."


class Runner:
    def __init__(self, progress, workdir):
        self.progress = progress
        self.workdir = workdir
        self.entries = entry_points()

    def log_call(self, entry, text):
        # Written before each call: the last line is the example a crash happened in.
        self.progress.write(json.dumps({"call": entry, "example": text}) + "\n")
        self.progress.flush()

    def call(self, entry, fn, args, kwargs):
        text = ", ".join([describe(a) for a in args] + [f"{k}={describe(v)}" for k, v in kwargs.items()])
        self.log_call(entry, text)
        faulthandler.dump_traceback_later(CALL_TIMEOUT, exit=True)
        try:
            result = fn(*args, **kwargs)
        except ALLOWED_ERRORS:
            return None
        except LookupError:
            if entry.endswith(".__getitem__"):
                return None  # the mapping protocol: a missing key is a KeyError
            raise Finding(f"{type(sys.exc_info()[1]).__name__}: {sys.exc_info()[1]}\n  call: {entry}({text})")
        except Exception as e:
            raise Finding(f"{type(e).__name__}: {e}\n  call: {entry}({text})") from e
        finally:
            faulthandler.cancel_dump_traceback_later()
        try:
            check_finite(result)
        except Finding as e:
            raise Finding(f"{e}\n  call: {entry}({text})") from None
        return result

    def draw_call(self, data, entry, instance):
        """Draws arguments for one call of entry on instance and makes it."""
        kind, owner, attr = self.entries[entry]
        ctx = Context(instance, os.path.join(self.workdir, "saved.bin"))
        if kind == "getter":
            return self.call(entry, lambda: getattr(instance, attr), (), {})
        if kind == "setter":
            current = getattr(instance, attr)
            value = data.draw(strategy_for(setter_type(current), ctx))
            return self.call(entry, lambda v: setattr(instance, attr, v), (value,), {})
        fn = getattr(owner_module_of(entry), attr) if kind == "function" else (
            getattr(type(instance), attr) if attr == "__init__" else getattr(owner, attr)
            if isinstance(vars(owner)[attr], staticmethod) else getattr(instance, attr))
        sigs = self.signatures(entry)
        params = data.draw(st.sampled_from(sigs))
        args, kwargs, by_name = [], {}, False
        for name, typ, has_default, kw_only in params:
            if has_default and data.draw(st.integers(0, 3)) == 0:
                by_name = True  # an optional argument left out: the ones after it go by name
                continue
            value = data.draw(strategy_for(typ, ctx))
            if typ == "**kwargs":
                kwargs.update(value)
            elif kw_only or by_name:
                kwargs[name] = value
            else:
                args.append(value)
        if attr == "__init__":
            # A constructor re-run on a fresh object of the class.
            obj = owner.__new__(owner)
            return self.call(entry, lambda *a, **k: owner.__init__(obj, *a, **k), args, kwargs)
        return self.call(entry, fn, args, kwargs)

    def signatures(self, entry):
        kind, owner, attr = self.entries[entry]
        fn = getattr(owner_module_of(entry), attr) if kind == "function" else getattr(owner, attr)
        return [parse_signature(s) for s in _signatures(fn)]

    def coverage_gap(self, entry):
        """Why entry cannot be exercised here, or None when it can."""
        kind, owner, attr = self.entries[entry]
        if owner is not None and not FACTORIES.get(owner):
            return f"no factory for class {owner.__qualname__}"
        if kind == "getter":
            return None
        if kind == "setter":
            current = getattr(make(owner, 0), attr)
            if strategy_for(setter_type(current), Context()) is None:
                return f"no strategy for a value of type {type(current).__name__}"
            return None
        sigs = self.signatures(entry)
        if not sigs:
            return "no pybind11 signature in its docstring"
        ctx = Context()
        for params in sigs:
            for name, typ, _, _ in params:
                if strategy_for(typ, ctx) is None:
                    return f"no strategy for parameter {name}: {typ}"
        return None

    def instance_for(self, data, entry):
        kind, owner, _ = self.entries[entry]
        if owner is None:
            return None
        return make(owner, data.draw(st.integers(0, len(FACTORIES[owner]) - 1)))

    def run_entry(self, entry, examples):
        """The property for one entry point; raises Finding for a counterexample."""
        if self.entries[entry][0] != "function" and self.entries[entry][1] is None:
            raise Finding(f"{entry}: not an entry point")

        kind = self.entries[entry][0]
        # A property read has little to vary; a write varies one value.
        examples = {"getter": min(examples, 3), "setter": min(examples, 8)}.get(kind, examples)

        @settings(max_examples=examples, derandomize=True, database=None, deadline=None,
                  phases=[Phase.explicit, Phase.generate, Phase.shrink],
                  suppress_health_check=list(HealthCheck))
        @given(st.data())
        def prop(data):
            self.draw_call(data, entry, self.instance_for(data, entry))

        prop()

    def run_sequence(self, cls_name, examples):
        """Call sequences on one object: methods, property reads, save / load in any order."""
        owner = resolve_class(cls_name)
        # Its own members and the ones it inherits (an OnlineRegressor's update).
        members = [e for e, (k, o, a) in self.entries.items()
                   if o is not None and issubclass(owner, o) and a != "__init__" and k != "setter"]
        loader = getattr(owner, "load", None)

        @settings(max_examples=examples, derandomize=True, database=None, deadline=None,
                  phases=[Phase.explicit, Phase.generate, Phase.shrink],
                  suppress_health_check=list(HealthCheck))
        @given(st.data())
        def prop(data):
            obj = make(owner, data.draw(st.integers(0, len(FACTORIES[owner]) - 1)))
            for _ in range(data.draw(st.integers(1, 8))):
                if loader is not None and data.draw(st.integers(0, 4)) == 0:
                    # Round trip through a file mid-sequence; later calls use the loaded object.
                    path = os.path.join(self.workdir, "sequence.bin")
                    self.call(cls_name + ".save", obj.save, (path,), {})
                    loaded = self.call(cls_name + ".load", loader, (path,), {})
                    obj = loaded if loaded is not None else obj
                    continue
                entry = data.draw(st.sampled_from(members))
                self.draw_call(data, entry, obj)

        prop()


def setter_type(current):
    """The pybind11 type string of a property, from its current value."""
    simple = {bool: "bool", int: "typing.SupportsInt", float: "typing.SupportsFloat", str: "str",
              np.ndarray: "numpy.typing.NDArray[numpy.float64]"}
    return simple.get(type(current), f"{type(current).__module__}.{type(current).__qualname__}")


def resolve_class(qualified):
    area, _, name = qualified.rpartition(".")
    mod = getattr(_core, area) if area else _core
    return getattr(mod, name)


def area_prefix(cls):
    mod = cls.__module__
    return "" if mod == "myoctl._core" else mod.split(".")[-1] + "."


def owner_module_of(entry):
    area, _, _ = entry.rpartition(".")
    return getattr(_core, area) if area else _core


def sequence_classes():
    """The classes whose objects carry state across calls: those with a save, update, step or fit."""
    stateful = ("save", "update", "step", "fit", "learn_step", "observe", "add")
    return [area_prefix(cls) + cls.__qualname__ for cls in FACTORIES
            if any(hasattr(cls, a) for a in stateful) and cls is not _core.OnlineRegressor]


def explain(e):
    """The finding behind a hypothesis failure (its sub-exceptions when it wraps them)."""
    subs = getattr(e, "exceptions", None)
    if subs:
        return "\n".join(explain(x) for x in subs)
    return f"{type(e).__name__}: {e}"


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("entries", nargs="*", help="entry points (default: all); 'sequence:CLASS' for call sequences")
    parser.add_argument("--examples", type=int, default=20)
    parser.add_argument("--sequence-examples", type=int, default=20)
    parser.add_argument("--progress", default=None, help="JSON-lines file: calls and results")
    args = parser.parse_args(argv)
    # numpy's casts (complex to real) warn; the property is about what the binding does.
    warnings.simplefilter("ignore")
    with tempfile.TemporaryDirectory(prefix="myoctl-props-") as workdir:
        os.chdir(workdir)  # any relative path a string strategy makes lands here
        progress = open(args.progress, "a") if args.progress else open(os.devnull, "w")
        runner = Runner(progress, workdir)
        entries = args.entries or list(runner.entries) + ["sequence:" + c for c in sequence_classes()]
        failed = 0
        for entry in entries:
            progress.write(json.dumps({"start": entry}) + "\n")
            progress.flush()
            try:
                if entry.startswith("sequence:"):
                    runner.run_sequence(entry.split(":", 1)[1], args.sequence_examples)
                else:
                    runner.run_entry(entry, args.examples)
                status = {"entry": entry, "status": "ok"}
            except Exception as e:  # noqa: BLE001  a Finding, or the hypothesis wrapper around one
                failed += 1
                status = {"entry": entry, "status": "fail", "error": explain(e)}
                print(f"{entry}: {status['error']}", file=sys.stderr)
            progress.write(json.dumps(status) + "\n")
            progress.flush()
        return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
