"""Prints the Python packages the development venv needs, one per line.

They come from pyproject.toml (build requirements, run-time dependencies and
the `test` and `ray` extras: the tests compare the Ray backend with the
process pool), so that file stays the one list of Python packages.
"""
import pathlib
import tomllib

doc = tomllib.loads((pathlib.Path(__file__).resolve().parent.parent / "pyproject.toml").read_text())
reqs = list(doc["build-system"]["requires"])
reqs += doc["project"]["dependencies"]
reqs += doc["project"]["optional-dependencies"]["test"]
reqs += doc["project"]["optional-dependencies"]["ray"]
print("\n".join(reqs))
