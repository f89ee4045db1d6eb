"""Typed configs: range checks naming the field, dotted overrides, unknown keys
naming the closest, TOML round trip, presets built from one base."""
import dataclasses
from dataclasses import dataclass, field

import pytest

from myoctl import config as C
from myoctl.experiments import tracking


@dataclass(frozen=True)
class Inner(C.Config):
    gain: float = C.setting(1.0, unit="N/m", range="(0, 10]", doc="a gain")
    steps: int = C.setting(3, unit="steps", range="[1, 100]")
    mode: str = C.setting("fast", choices=("fast", "slow"))
    centre: tuple[float, float] = C.setting((0.0, 0.5), unit="m", range="[-1, 1]")
    on: bool = C.setting(True)


@dataclass(frozen=True)
class Outer(C.Config):
    name: str = C.setting("x")
    inner: Inner = field(default_factory=Inner)


def test_out_of_range_names_the_field_the_range_and_the_value():
    with pytest.raises(ValueError, match=r"Inner\.gain: must be in \(0, 10\] N/m, got 0\.0"):
        Inner(gain=0.0)
    with pytest.raises(ValueError, match=r"inner\.steps: must be in \[1, 100\] steps, got 101"):
        C.with_overrides(Outer(), {"inner.steps": 101})
    with pytest.raises(ValueError, match=r"inner\.mode: must be one of fast, slow; got 'medium'"):
        C.with_overrides(Outer(), {"inner.mode": "medium"})
    with pytest.raises(ValueError, match=r"centre: must be in \[-1, 1\]"):
        Inner(centre=(0.0, 2.0))
    with pytest.raises(ValueError, match="expected an integer"):
        Inner(steps=2.5)
    with pytest.raises(ValueError, match="expected true or false"):
        Inner(on="yes")
    with pytest.raises(ValueError, match="must be in"):
        Inner(gain=float("nan"))


def test_values_are_coerced_to_the_field_type():
    i = Inner(gain=2, centre=[0.1, 0.2])
    assert isinstance(i.gain, float) and i.centre == (0.1, 0.2)


def test_unknown_keys_name_the_closest_known_key():
    with pytest.raises(ValueError, match="did you mean 'inner.steps'"):
        C.with_overrides(Outer(), {"inner.step": 2})
    with pytest.raises(ValueError, match="did you mean 'inner.gain'"):
        C.parse_assignments(Outer, ["other.gain=2"])  # right leaf, wrong section
    with pytest.raises(ValueError, match="is a section"):
        C.with_overrides(Outer(), {"inner": 3})


def test_assignments_are_parsed_by_field_type():
    o = C.parse_assignments(Outer, ["inner.gain=2.5", "inner.steps=7", "inner.on=false", "inner.centre=0.1,-0.2",
                                    "name=abc"])
    assert o == {"inner.gain": 2.5, "inner.steps": 7, "inner.on": False, "inner.centre": (0.1, -0.2), "name": "abc"}
    with pytest.raises(ValueError, match="inner.steps: expected an integer, got 'two'"):
        C.parse_assignments(Outer, ["inner.steps=two"])
    with pytest.raises(ValueError, match="KEY=VALUE"):
        C.parse_assignments(Outer, ["inner.steps"])


def test_toml_round_trip_is_exact():
    cfg = C.with_overrides(Outer(), {"inner.gain": 0.1 + 0.2, "inner.centre": (1 / 3, -0.0), "name": 'q"uote'})
    text = C.to_toml(cfg, header="a header\nsecond line")
    assert text.startswith("# a header\n# second line\n")
    assert C.from_toml(Outer, text) == cfg
    with pytest.raises(ValueError, match="did you mean 'inner.gain'"):
        C.from_toml(Outer, "[inner]\ngian = 2\n")
    with pytest.raises(ValueError, match="not valid TOML"):
        C.from_toml(Outer, "[inner\n")


def test_every_tracking_preset_round_trips_and_describes_every_field():
    for name, preset in tracking.PRESETS.items():
        assert C.from_toml(tracking.TrackingConfig, C.to_toml(preset)) == preset, name
    text = C.describe(tracking.SIM1)
    keys = [k for k, _, _ in C.leaf_keys(tracking.TrackingConfig)]
    assert len(keys) > 30
    for k in keys:
        assert f"  {k} = " in text, k
    for k, f, _ in C.leaf_keys(tracking.TrackingConfig):
        assert f.metadata.get("doc"), f"{k} has no doc"


def test_presets_are_derived_from_one_base():
    # sim2 changes what differs from sim1 and inherits the rest
    assert tracking.SIM2.learner.spectral_radius == tracking.SIM1.learner.spectral_radius
    assert tracking.SIM2.plant.model == "arm6_muscle12"
    assert tracking.REAL.learner.max_points == tracking.SIM2.learner.max_points
    with pytest.raises(dataclasses.FrozenInstanceError):
        tracking.SIM1.learner.delay = 5


def test_cross_field_checks():
    with pytest.raises(ValueError, match="eval_laps: must be <= evaluation.laps"):
        C.with_overrides(tracking.SIM1, {"evaluation.eval_laps": 20})
