"""Typed experiment configs: frozen, nested dataclasses whose fields carry their
unit, valid range and meaning.

An experiment's config is a tree of frozen dataclasses (``plant``,
``learner``, ...). Each leaf field is declared with :func:`setting`, which
records its unit, its range or allowed values and a one-line doc; the
dataclass derives from :class:`Config`, which checks every field on
construction, so a config out of range can never exist::

    @dataclass(frozen=True)
    class LearnerConfig(Config):
        delay: int = setting(2, unit="control steps", range="[1, 50]",
                             doc="dead time between a command and its effect")

Dotted keys name leaves of the tree (``learner.delay``). The same functions
serve presets (:func:`with_overrides` on a base config), the command line
(``--set learner.delay=3``, values parsed by the field's type), TOML files
(:func:`to_toml`, :func:`from_toml`) and result files (:func:`to_dict`).
Unknown keys raise and name the closest known key.
"""
from __future__ import annotations

import dataclasses
import difflib
import math
import re
import tomllib
import types
import typing
from typing import Any, Iterable, Mapping

__all__ = ["Config", "setting", "to_dict", "from_dict", "with_overrides", "parse_assignments",
           "leaf_keys", "describe", "to_toml", "from_toml", "ConfigError"]


class ConfigError(ValueError):
    """A config value or key is invalid; the message names the key."""


# ---------------------------------------------------------------------------
# Declaring fields

_INTERVAL = re.compile(r"^\s*([\[(])\s*([^,]+?)\s*,\s*([^\])]+?)\s*([\])])\s*$")


def _parse_interval(text: str) -> tuple[float, float, bool, bool]:
    m = _INTERVAL.match(text)
    if not m:
        raise ValueError(f"range must look like '[0, 1]' or '(0, inf)', got {text!r}")
    lo, hi = float(m.group(2)), float(m.group(3))
    return lo, hi, m.group(1) == "[", m.group(4) == "]"


def setting(default: Any = dataclasses.MISSING, *, unit: str = "", range: str | None = None,
            choices: Iterable[Any] | None = None, doc: str = "", default_factory: Any = dataclasses.MISSING):
    """A config field with its unit, valid range (an interval such as ``"(0, 1]"``,
    ``"[1, inf)"``) or allowed values, and a one-line meaning."""
    if range is not None:
        _parse_interval(range)  # reject a malformed range at declaration
    meta = {"unit": unit, "range": range, "choices": tuple(choices) if choices is not None else None, "doc": doc}
    if default_factory is not dataclasses.MISSING:
        return dataclasses.field(default_factory=default_factory, metadata=meta)
    return dataclasses.field(default=default, metadata=meta)


def _hints(cls) -> dict[str, Any]:
    return typing.get_type_hints(cls)


def _is_config_type(tp) -> bool:
    return isinstance(tp, type) and dataclasses.is_dataclass(tp)


def _coerce(tp, value: Any, where: str) -> Any:
    """``value`` as type ``tp`` (ints accepted for floats, lists for tuples), or ConfigError."""
    origin = typing.get_origin(tp)
    if origin is typing.Union or origin is types.UnionType:
        args = typing.get_args(tp)
        if value is None and type(None) in args:
            return None
        errors = []
        for a in args:
            if a is type(None):
                continue
            try:
                return _coerce(a, value, where)
            except ConfigError as e:
                errors.append(str(e))
        raise ConfigError(errors[0] if errors else f"{where}: bad value {value!r}")
    if origin is tuple:
        args = typing.get_args(tp)
        if not isinstance(value, (list, tuple)):
            raise ConfigError(f"{where}: expected a sequence, got {value!r}")
        if len(args) == 2 and args[1] is Ellipsis:
            return tuple(_coerce(args[0], v, where) for v in value)
        if len(value) != len(args):
            raise ConfigError(f"{where}: expected {len(args)} values, got {len(value)} ({value!r})")
        return tuple(_coerce(a, v, where) for a, v in zip(args, value))
    if tp is bool:
        if isinstance(value, bool):
            return value
        raise ConfigError(f"{where}: expected true or false, got {value!r}")
    if tp is int:
        if isinstance(value, bool) or not isinstance(value, int):
            if isinstance(value, float) and value.is_integer():
                return int(value)
            raise ConfigError(f"{where}: expected an integer, got {value!r}")
        return value
    if tp is float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ConfigError(f"{where}: expected a number, got {value!r}")
        return float(value)
    if tp is str:
        if not isinstance(value, str):
            raise ConfigError(f"{where}: expected a string, got {value!r}")
        return value
    return value


def _check_range(meta: Mapping[str, Any], value: Any, where: str) -> None:
    if meta.get("choices") is not None:
        # A tuple setting with choices (e.g. the methods run) takes each element from them.
        for v in value if isinstance(value, tuple) else (value,):
            if v not in meta["choices"]:
                raise ConfigError(f"{where}: must be one of {', '.join(map(str, meta['choices']))}; got {v!r}")
    if meta.get("range") is None or value is None:
        return
    lo, hi, lo_in, hi_in = _parse_interval(meta["range"])
    values = value if isinstance(value, tuple) else (value,)
    for v in values:
        ok = isinstance(v, (int, float)) and not isinstance(v, bool) and not math.isnan(v)
        ok = ok and (v >= lo if lo_in else v > lo) and (v <= hi if hi_in else v < hi)
        if not ok:
            unit = f" {meta['unit']}" if meta.get("unit") else ""
            raise ConfigError(f"{where}: must be in {meta['range']}{unit}, got {value!r}")


@dataclasses.dataclass(frozen=True)
class Config:
    """Base of every experiment config: checks each field's type and range on
    construction (ConfigError, a ValueError, names the field and the range)."""

    def __post_init__(self) -> None:
        hints = _hints(type(self))
        for f in dataclasses.fields(self):
            where = f"{type(self).__name__}.{f.name}"
            value = getattr(self, f.name)
            tp = hints[f.name]
            if _is_config_type(tp):
                if not isinstance(value, tp):
                    raise ConfigError(f"{where}: expected a {tp.__name__}, got {value!r}")
                continue
            coerced = _coerce(tp, value, where)
            _check_range(f.metadata, coerced, where)
            if coerced is not value:
                object.__setattr__(self, f.name, coerced)


# ---------------------------------------------------------------------------
# Dotted keys

def leaf_keys(cls) -> list[tuple[str, dataclasses.Field, Any]]:
    """Every leaf of a config class as (dotted key, field, type), in declaration order."""
    out = []
    hints = _hints(cls)
    for f in dataclasses.fields(cls):
        tp = hints[f.name]
        if _is_config_type(tp):
            out += [(f"{f.name}.{k}", ff, t) for k, ff, t in leaf_keys(tp)]
        else:
            out.append((f.name, f, tp))
    return out


def _unknown_key(cls, key: str) -> ConfigError:
    known = [k for k, _, _ in leaf_keys(cls)]
    tail = key.rsplit(".", 1)[-1]
    close = [k for k in known if k.rsplit(".", 1)[-1] == tail][:1]  # a right leaf in a wrong section
    if not close:
        close = difflib.get_close_matches(key, known, n=1, cutoff=0.5)
    hint = f"; did you mean {close[0]!r}?" if close else ""
    return ConfigError(f"unknown setting {key!r} for {cls.__name__}{hint} "
                       f"('myoctl run NAME --help' lists them)")


def _nest(flat: Mapping[str, Any]) -> dict[str, Any]:
    tree: dict[str, Any] = {}
    for key, value in flat.items():
        node = tree
        parts = key.split(".")
        for p in parts[:-1]:
            node = node.setdefault(p, {})
            if not isinstance(node, dict):
                raise ConfigError(f"setting {key!r}: {p!r} is a value, not a section")
        node[parts[-1]] = value
    return tree


def _replace_tree(cfg, tree: Mapping[str, Any], prefix: str, root_cls):
    hints = _hints(type(cfg))
    names = {f.name: f for f in dataclasses.fields(cfg)}
    changes = {}
    for name, value in tree.items():
        key = f"{prefix}{name}"
        if name not in names:
            raise _unknown_key(root_cls, key)
        tp = hints[name]
        if _is_config_type(tp):
            if not isinstance(value, Mapping):
                raise ConfigError(f"{key}: is a section; set its fields ({key}.FIELD=...)")
            changes[name] = _replace_tree(getattr(cfg, name), value, f"{key}.", root_cls)
        else:
            if isinstance(value, Mapping):
                raise ConfigError(f"{key}: is a value, not a section")
            changes[name] = value
    try:
        return dataclasses.replace(cfg, **changes)
    except ConfigError as e:  # name the dotted key, not only the class field
        msg = str(e)
        m = re.match(r"^(\w+)\.(\w+): (.*)$", msg, re.S)
        if m and m.group(1) == type(cfg).__name__:
            raise ConfigError(f"{prefix}{m.group(2)}: {m.group(3)}") from None
        raise


def with_overrides(cfg, overrides: Mapping[str, Any]):
    """A copy of ``cfg`` with dotted keys replaced (values already typed, or
    nested mappings). Every value is checked; unknown keys name the closest."""
    return _replace_tree(cfg, _nest(overrides), "", type(cfg))


def from_dict(cls_or_base, tree: Mapping[str, Any]):
    """A config from a nested mapping (TOML, JSON): keys it does not name keep
    the defaults of ``cls_or_base`` (a class or a base instance)."""
    base = cls_or_base() if isinstance(cls_or_base, type) else cls_or_base
    return _replace_tree(base, tree, "", type(base))


def to_dict(cfg) -> dict[str, Any]:
    """The config as a nested dict of plain values (tuples become lists)."""
    out = {}
    for f in dataclasses.fields(cfg):
        v = getattr(cfg, f.name)
        if dataclasses.is_dataclass(v):
            out[f.name] = to_dict(v)
        elif isinstance(v, tuple):
            out[f.name] = list(v)
        else:
            out[f.name] = v
    return out


# ---------------------------------------------------------------------------
# The command line: KEY=VALUE strings

def _parse_text(tp, text: str, key: str) -> Any:
    origin = typing.get_origin(tp)
    if origin is typing.Union or origin is types.UnionType:
        if text.strip().lower() in ("none", "null", ""):
            return None
        tp = next(a for a in typing.get_args(tp) if a is not type(None))
        origin = typing.get_origin(tp)
    if origin is tuple:
        parts = [p for p in text.strip().strip("[]()").split(",") if p.strip()]
        args = typing.get_args(tp)
        elem = args[0] if (len(args) == 2 and args[1] is Ellipsis) else None
        return tuple(_parse_text(elem or args[min(i, len(args) - 1)], p, key) for i, p in enumerate(parts))
    t = text.strip()
    if tp is bool:
        low = t.lower()
        if low in ("true", "yes", "on", "1"):
            return True
        if low in ("false", "no", "off", "0"):
            return False
        raise ConfigError(f"{key}: expected true or false, got {text!r}")
    if tp is int:
        try:
            return int(t)
        except ValueError:
            raise ConfigError(f"{key}: expected an integer, got {text!r}") from None
    if tp is float:
        try:
            return float(t)
        except ValueError:
            raise ConfigError(f"{key}: expected a number, got {text!r}") from None
    return text


def parse_assignments(cls, assignments: Iterable[str]) -> dict[str, Any]:
    """``["learner.delay=3", ...]`` as typed dotted overrides for config class ``cls``."""
    types = {k: t for k, _, t in leaf_keys(cls)}
    out = {}
    for a in assignments:
        if "=" not in a:
            raise ConfigError(f"--set takes KEY=VALUE, got {a!r}")
        key, text = a.split("=", 1)
        key = key.strip()
        if key not in types:
            raise _unknown_key(cls, key)
        out[key] = _parse_text(types[key], text, key)
    return out


def describe(cfg) -> str:
    """One line per setting: key, default (of ``cfg``), unit, range and meaning."""
    lines = []
    for key, f, _ in leaf_keys(type(cfg)):
        value = cfg
        for p in key.split("."):
            value = getattr(value, p)
        m = f.metadata
        bits = []
        if m.get("unit"):
            bits.append(m["unit"])
        if m.get("range"):
            bits.append(f"in {m['range']}")
        if m.get("choices"):
            bits.append("one of " + "|".join(map(str, m["choices"])))
        extra = f" [{'; '.join(bits)}]" if bits else ""
        doc = f"  {m['doc']}" if m.get("doc") else ""
        lines.append(f"  {key} = {_toml_value(value)}{extra}{doc}")
    return "\n".join(lines)


# ---------------------------------------------------------------------------
# TOML (the stdlib reads it; this writes the small subset configs need)

def _toml_value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        if math.isnan(v):
            return "nan"
        return repr(v)  # shortest repr that reads back to the same double
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    if v is None:
        raise ConfigError("TOML has no null: a None setting cannot be written")
    raise ConfigError(f"cannot write {v!r} as TOML")


def to_toml(cfg, header: str = "") -> str:
    """The whole config as TOML (scalars first, then one table per section);
    :func:`from_toml` reads it back to an equal config."""
    lines = [f"# {h}" for h in header.splitlines()] if header else []

    def emit(node, name: str):
        scalars = {k: v for k, v in node.items() if not isinstance(v, dict)}
        tables = {k: v for k, v in node.items() if isinstance(v, dict)}
        if name:
            lines.append("")
            lines.append(f"[{name}]")
        for k, v in scalars.items():
            if v is not None:
                lines.append(f"{k} = {_toml_value(v)}")
        for k, v in tables.items():
            emit(v, f"{name}.{k}" if name else k)

    emit(to_dict(cfg), "")
    return "\n".join(lines).lstrip("\n") + "\n"


def from_toml(cls_or_base, text: str, source: str = "config"):
    """A config from TOML text; unknown keys raise naming the closest known key."""
    try:
        tree = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise ConfigError(f"{source}: not valid TOML: {e}") from None
    return from_dict(cls_or_base, tree)
