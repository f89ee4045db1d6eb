"""The bindings' GIL contract, checked in their source: a scope that holds an
ObjectLock releasing the GIL (ObjectLock<> / ObjectLock, bindings/bindings.h)
must not touch a Python object (py::..., a numpy conversion, a dict helper):
doing so without the GIL crashes the interpreter, and only when the call gets
past its checks (LocalModel.error did, until its tuple was made outside the
lock). ObjectLock<Gil::kKeep> scopes keep the GIL and are not checked."""
from __future__ import annotations

import re
from pathlib import Path

BINDINGS = Path(__file__).resolve().parents[2] / "bindings"
RELEASING_LOCK = re.compile(r"\bObjectLock(<>|<Gil::kRelease>)?\s+\w+\(")
PYTHON_OBJECT = re.compile(r"\bpy::(?!arg\b|kw_only\b|gil_scoped)|PyObject|\.cast<|\bto_numpy\(|_object\(|\bpose_dict\(")


def python_objects_under_released_locks(text: str) -> list[tuple[int, str]]:
    """(line, code) of each Python-object use within a GIL-releasing lock's scope."""
    lines = text.split("\n")
    found = []
    for i, line in enumerate(lines):
        if not RELEASING_LOCK.search(line):
            continue
        depth = 0
        for k in range(i + 1, len(lines)):
            depth += lines[k].count("{") - lines[k].count("}")
            if depth < 0:
                break
            if PYTHON_OBJECT.search(lines[k]):
                found.append((k + 1, lines[k].strip()))
    return found


def test_no_python_object_is_touched_while_a_lock_releases_the_gil():
    sources = sorted(BINDINGS.glob("*.cpp")) + sorted(BINDINGS.glob("*.h"))
    assert sources
    bad = [f"{p.name}:{n}: {code}" for p in sources for n, code in python_objects_under_released_locks(p.read_text())]
    assert not bad, "Python objects used without the GIL:\n" + "\n".join(bad)


def test_the_check_finds_the_pattern_it_is_for():
    crashing = """
      .def("error", [](const LocalModel& self, const Vector& a) {
             ObjectLock<> lock(self);
             const TransformError e = self.error(a);
             return py::make_tuple(e.translation, e.rotation);
           })"""
    fixed = """
      .def("error", [](const LocalModel& self, const Vector& a) {
             TransformError e;
             {
               ObjectLock<> lock(self);
               e = self.error(a);
             }
             return py::make_tuple(e.translation, e.rotation);
           })"""
    kept = """
             ObjectLock<Gil::kKeep> lock(self);
             return py::make_tuple(1, 2);"""
    assert [n for n, _ in python_objects_under_released_locks(crashing)] == [5]
    assert python_objects_under_released_locks(fixed) == []
    assert python_objects_under_released_locks(kept) == []
