"""``myoctl report``: one self-contained HTML page (and Markdown from the same
data) of result and sweep folders, with the paper's claims set beside ours.

For every experiment found, each of its claims (``Experiment.claims``) is
checked on every result group that matches it — a single run, or a sweep
cell with its seeds — giving our value with its spread, held / not held, and
how our protocol differs from the paper's. Then each folder's figures
(embedded as data URIs), summary, resolved config, versions and machine.

The README's result tables are blocks between ``<!-- myoctl-report:begin
NAME -->`` and ``<!-- myoctl-report:end NAME -->`` that :func:`update_readme`
regenerates from the same data, so no number there is typed by hand.
"""
from __future__ import annotations

import base64
import html
import json
import math
import os
import re
from collections.abc import Mapping
from typing import Any, Optional

from . import experiments
from .config import to_toml
from .experiments.base import holds
from .results import write_text_atomic
from .sweep import RUNS, SWEEP, cell_label, mean_sd, welch

RESULT = "result.json"


# ---------------------------------------------------------------------------
# Reading folders

def _load(path: str) -> dict:
    with open(path, encoding="utf-8") as f:
        return json.load(f)


def find_entries(dirs: list[str]) -> list[dict]:
    """Result and sweep folders under ``dirs`` (a sweep's own runs are part of the sweep)."""
    entries, seen = [], set()
    for top in dirs:
        if not os.path.isdir(top):
            raise ValueError(f"report: {top} is not a folder")
        for root, sub, files in os.walk(top):
            sub[:] = sorted(d for d in sub if not d.startswith("."))
            root_abs = os.path.abspath(root)
            if root_abs in seen:
                continue
            if SWEEP in files:
                seen.add(root_abs)
                entries.append(_sweep_entry(root_abs))
                sub[:] = []  # its runs belong to it
            elif RESULT in files:
                seen.add(root_abs)
                doc = _load(os.path.join(root_abs, RESULT))
                entries.append({"kind": "run", "dir": root_abs, "doc": doc, "experiment": doc["experiment"],
                                "figures": [os.path.join(root_abs, f) for f in doc.get("figures", [])],
                                "videos": [os.path.join(root_abs, f) for f in doc.get("videos", [])]})
    if not entries:
        raise ValueError(f"report: no result.json or sweep.json under {', '.join(dirs)}")
    return entries


def _sweep_entry(folder: str) -> dict:
    sweep = _load(os.path.join(folder, SWEEP))
    runs = []
    for r in sweep["runs"]:
        p = os.path.join(folder, RUNS, r["hash"], RESULT)
        if os.path.isfile(p):
            runs.append(dict(r, doc=_load(p)))
    return {"kind": "sweep", "dir": folder, "doc": sweep, "experiment": sweep["experiment"], "runs": runs,
            "figures": [os.path.join(folder, f) for f in sweep.get("figures", [])], "videos": []}


# ---------------------------------------------------------------------------
# Claims

def _lookup(tree: dict, key: str) -> Any:
    node: Any = tree
    for p in key.split("."):
        if not isinstance(node, dict) or p not in node:
            return None
        node = node[p]
    return node


def _value(doc: dict, key: str) -> Any:
    """A result's metric by dotted key; ``timing.<key>`` reads its wall-clock timing instead (not a
    deterministic metric, e.g. a solve time per step)."""
    if key.startswith("timing."):
        return _lookup(doc.get("timing_s", {}), key[len("timing."):])
    return _lookup(doc["metrics"], key)


def _matches(where: dict, config: dict, preset: str) -> bool:
    for k, v in where.items():
        got = preset if k == "preset" else _lookup(config, k)
        if got != v:
            return False
    return True


def _groups(entry: dict) -> list[dict]:
    """Result groups of an entry: a single run, or one group per sweep cell."""
    if entry["kind"] == "run":
        d = entry["doc"]
        return [{"label": os.path.basename(entry["dir"]), "config": d["config"], "preset": d.get("preset", ""),
                 "docs": [d], "cell": {}}]
    out = []
    for cell in entry["doc"]["cells"]:
        docs = [r["doc"] for r in entry["runs"] if r["cell"] == cell]
        if docs:
            label = os.path.basename(entry["dir"]) + (f": {cell_label(cell)}" if cell else "")
            out.append({"label": label, "config": docs[0]["config"],
                        "preset": entry["doc"].get("preset", ""), "docs": docs, "cell": cell})
    return out


def _settings(prefix: str, value, out: dict) -> dict:
    """Every leaf of a config tree as ``a.b`` keys: numbers, strings, flags and lists alike (tuples as lists,
    as a config reads back from JSON)."""
    if isinstance(value, Mapping):
        for k, v in value.items():
            _settings(f"{prefix}.{k}" if prefix else str(k), v, out)
    else:
        out[prefix] = list(value) if isinstance(value, (list, tuple)) else value
    return out


def _changes(spec, preset: str, config: dict) -> list[str]:
    """Settings of ``config`` that differ from its preset's (dotted keys)."""
    from .config import to_dict

    if not preset or preset not in spec.presets:
        return []
    base = _settings("", to_dict(spec.presets[preset]), {})
    ours = _settings("", config, {})
    return [f"{k}={ours.get(k)}" for k in ours if base.get(k) != ours.get(k)]


def _provenance(spec, group: dict) -> str:
    """Where a result group comes from: its folder, preset and what it changed."""
    preset = group["preset"]
    if not preset:
        return f"{group['label']} (own config)"
    changes = _changes(spec, preset, group["config"])
    # the grid keys of a sweep cell are named in its label already
    changes = [c for c in changes if c.split("=", 1)[0] not in group["cell"]]
    if not changes:
        return f"{group['label']} (preset {preset})"
    shown = ", ".join(changes[:3]) + (f" and {len(changes) - 3} more" if len(changes) > 3 else "")
    return f"{group['label']} (preset {preset} with {shown})"


def evaluate_claims(entries: list[dict]) -> list[dict]:
    rows = []
    for spec in experiments.EXPERIMENTS:
        mine = [e for e in entries if e["experiment"] == spec.name]
        for claim in spec.claims:
            found = False
            for e in mine:
                if claim.kind == "value":
                    for g in _groups(e):
                        if not _matches(dict(claim.where), g["config"], g["preset"]):
                            continue
                        vals = [_value(d, claim.metric) for d in g["docs"]]
                        m, sd, n = mean_sd(vals)
                        if n == 0:
                            continue
                        found = True
                        seeds = sorted(d["seed"] for d in g["docs"])
                        note = ""
                        if claim.also:
                            key, unit, scale = claim.also
                            am, asd, an = mean_sd([_value(d, key) for d in g["docs"]])
                            if an:
                                note = (f"{scale * am:.3g} {unit}" if an == 1 else
                                        f"{scale * am:.3g} ± {scale * asd:.2g} {unit}")
                        rows.append(_claim_row(spec, claim, _provenance(spec, g), e["dir"], m, sd, n, seeds,
                                               holds(m, claim.relation, claim.threshold), note))
                elif claim.kind == "beats_metric":
                    found |= _beats_metric_rows(spec, claim, e, rows)
                elif e["kind"] == "sweep":
                    found |= _beats_rows(spec, claim, e, rows)
            if not found:
                rows.append(_claim_row(spec, claim, "", "", float("nan"), float("nan"), 0, [], None,
                                       "no matching result in the folders given"))
    return rows


def _compare(a: list, b: list, relation: str, threshold: float) -> tuple:
    """Mean, sd and count of a and of b, Welch's p, and whether a beats b (relation) with p < threshold."""
    ma, sa, na = mean_sd(a)
    mb, sb, nb = mean_sd(b)
    _, p = welch([x for x in a if x is not None], [x for x in b if x is not None])
    held = bool(holds(ma, relation, mb) and math.isfinite(p) and p < threshold)
    return (ma, sa, na), (mb, sb, nb), p, held


def _beats_rows(spec, claim, e, rows) -> bool:
    ref = e["doc"].get("reference") or {}
    if not ref:
        return False
    found = False
    groups = _groups(e)
    for g in groups:
        if not all(g["cell"].get(k) == v for k, v in claim.cell.items()):
            continue
        if not _matches(dict(claim.where), g["config"], g["preset"]):
            continue
        ref_cell = dict(g["cell"], **ref)
        rg = next((x for x in groups if x["cell"] == ref_cell), None)
        if rg is None:
            continue
        (ma, sa, na), (mb, sb, nb), p, held = _compare(
            [_value(d, claim.metric) for d in rg["docs"]],
            [_value(d, claim.metric) for d in g["docs"]], claim.relation, claim.threshold)
        note = (f"{cell_label(ref_cell)} {ma:.4g} ± {sa:.2g} (n={na}) vs {cell_label(g['cell'])} "
                f"{mb:.4g} ± {sb:.2g} (n={nb}); Welch p = {p:.2g}")
        seeds = sorted(d["seed"] for d in g["docs"])
        rows.append(_claim_row(spec, claim, _provenance(spec, g), e["dir"], ma, sa, na, seeds, held, note, p=p))
        found = True
    return found


def _beats_metric_rows(spec, claim, e, rows) -> bool:
    """Our metric against the baseline's, both measured in each run of a group."""
    found = False
    for g in _groups(e):
        if not _matches(dict(claim.where), g["config"], g["preset"]):
            continue
        (ma, sa, na), (mb, sb, nb), p, held = _compare(
            [_value(d, claim.metric) for d in g["docs"]],
            [_value(d, claim.other) for d in g["docs"]], claim.relation, claim.threshold)
        if na == 0 or nb == 0:
            continue
        if na < 2 or nb < 2:  # one run is an example: no test, no verdict
            held = None
        note = (f"{claim.metric} {ma:.4g} ± {sa:.2g} vs {claim.other} {mb:.4g} ± {sb:.2g} (n={na}); "
                f"Welch p = {p:.2g}")
        seeds = sorted(d["seed"] for d in g["docs"])
        rows.append(_claim_row(spec, claim, _provenance(spec, g), e["dir"], ma, sa, na, seeds, held, note, p=p))
        found = True
    return found


def _claim_row(spec, claim, source, folder, mean, sd, n, seeds, held, note, p=None) -> dict:
    return {"experiment": spec.name, "id": claim.id, "statement": claim.statement, "paper": claim.paper,
            "metric": claim.metric, "unit": claim.unit, "kind": claim.kind,
            "test": (f"{claim.metric} {claim.relation} {claim.threshold:g}" if claim.kind == "value" else
                     f"{claim.metric} {claim.relation} {claim.other}, p < {claim.threshold:g}"
                     if claim.kind == "beats_metric" else
                     f"reference {claim.relation} {cell_label(claim.cell)}, p < {claim.threshold:g}"),
            "source": source, "folder": folder, "mean": mean, "sd": sd, "n": n, "seeds": seeds, "p": p,
            "held": held, "note": note, "protocol": claim.protocol}


def _ours(row: dict) -> str:
    if row["n"] == 0:
        return "—"
    seeds = row["seeds"]
    span = (f"seed {seeds[0]}" if len(seeds) == 1 else
            f"seeds {seeds[0]}–{seeds[-1]}" if seeds == list(range(seeds[0], seeds[-1] + 1)) else
            f"{len(seeds)} seeds")
    if row["kind"] in ("beats", "beats_metric"):
        return f"{row['note']} ({span})"
    also = f"; {row['note']}" if row["note"] else ""
    if row["n"] == 1:
        return f"{row['mean']:.4g}{also} ({span})"
    return f"{row['mean']:.4g} ± {row['sd']:.2g}{also} ({span}, mean ± sd)"


def _held(row: dict) -> str:
    return "not checked" if row["held"] is None else ("held" if row["held"] else "not held")


# ---------------------------------------------------------------------------
# Building the document

def build(dirs: list[str]) -> dict:
    entries = find_entries(dirs)
    return {"entries": entries, "claims": evaluate_claims(entries)}


def _headline(entry: dict) -> str:
    spec = experiments.get(entry["experiment"])
    metric = spec.headline_metric
    if entry["kind"] == "run":
        return entry["doc"].get("summary", "")
    parts = []
    for g in _groups(entry):
        bits = []
        for key in (metric,) + tuple(k for k in spec.table_metrics if k != metric):
            m, sd, n = mean_sd([_value(d, key) for d in g["docs"]])
            if n:  # a value equal over the seeds (a reference line) has no spread to show
                bits.append(f"{key} {m:.4g}" + (f" ± {sd:.2g}" if sd > 1e-9 * abs(m) else ""))
        seeds = sorted(d["seed"] for d in g["docs"])
        label = cell_label(g["cell"]) if g["cell"] else "all seeds"
        parts.append(f"{label}: {', '.join(bits)} (n={len(seeds)})")
    return "; ".join(parts)


def _data_uri(path: str) -> str:
    with open(path, "rb") as f:
        data = base64.b64encode(f.read()).decode("ascii")
    mime = "image/gif" if path.endswith(".gif") else "image/png"
    return f"data:{mime};base64,{data}"


def _config_text(entry: dict) -> str:
    spec = experiments.get(entry["experiment"])
    cfg_dict = entry["doc"]["config"] if entry["kind"] == "run" else entry["doc"]["base_config"]
    if spec.config_class is None:
        return json.dumps(cfg_dict, indent=2)
    from .config import from_dict

    try:
        return to_toml(from_dict(spec.config_class, cfg_dict))
    except ValueError:  # a config of an older version: show it as recorded
        return json.dumps(cfg_dict, indent=2)


_CSS = """
body{font-family:system-ui,sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;color:#222}
table{border-collapse:collapse;margin:1em 0;font-size:14px}td,th{border:1px solid #bbb;padding:4px 8px;
vertical-align:top}th{background:#eee}.held{color:#060;font-weight:bold}.not{color:#a00;font-weight:bold}.none{color:#777}
img{max-width:100%;border:1px solid #ddd;margin:4px 0}pre{background:#f6f6f6;padding:8px;overflow:auto;
font-size:12px}.small{font-size:12px;color:#555}
"""

# Sets data-figures-loaded="loaded/total" on <body> once the page has loaded,
# so a headless browser can check that every figure decoded.
_CHECK_JS = """
window.addEventListener('load', function () {
  var imgs = document.querySelectorAll('img.figure'), ok = 0;
  imgs.forEach(function (i) { if (i.complete && i.naturalWidth > 0) ok++; });
  document.body.setAttribute('data-figures-loaded', ok + '/' + imgs.length);
});
"""


def render_html(doc: dict) -> str:
    e = html.escape
    out = ["<!DOCTYPE html><html><head><meta charset='utf-8'><title>myoctl report</title>",
           f"<style>{_CSS}</style><script>{_CHECK_JS}</script></head><body>", "<h1>myoctl report</h1>"]
    notes = _protocol_notes(doc["claims"])
    out.append("<h2>The papers' claims beside ours</h2><table><tr><th>experiment</th><th>claim</th><th>paper</th>"
               "<th>ours</th><th>test</th><th>verdict</th><th>result</th><th>protocol</th></tr>")
    for r in doc["claims"]:
        cls = {True: "held", False: "not", None: "none"}[r["held"]]
        ref = f"[{notes.index(r['protocol']) + 1}]" if r["protocol"] else ""
        out.append(f"<tr><td>{e(r['experiment'])}</td><td>{e(r['statement'])}</td><td>{e(r['paper'])}</td>"
                   f"<td>{e(_ours(r))}</td><td>{e(r['test'])}</td><td class='{cls}'>{e(_held(r))}</td>"
                   f"<td class='small'>{e(r['source'] or r['note'])}</td><td>{ref}</td></tr>")
    out.append("</table><ol class='small'>" + "".join(f"<li>{e(n)}</li>" for n in notes) + "</ol>")
    for entry in doc["entries"]:
        d = entry["doc"]
        title = f"{entry['experiment']} — {os.path.basename(entry['dir'])} ({entry['kind']})"
        out.append(f"<h2>{e(title)}</h2><p class='small'>{e(entry['dir'])}</p><p>{e(_headline(entry))}</p>")
        if entry["kind"] == "sweep":
            out.append(f"<p class='small'>grid: {e(json.dumps(d['grid']))}; seeds {e(str(d['seeds']))}; "
                       f"reference {e(cell_label(d.get('reference') or {}))}; {len(entry['runs'])} of "
                       f"{len(d['runs'])} runs finished</p>")
        for f in entry["figures"]:
            if os.path.isfile(f):
                out.append(f"<div><img class='figure' alt='{e(os.path.basename(f))}' src='{_data_uri(f)}'></div>")
        for v in entry["videos"]:
            if v.endswith(".gif") and os.path.isfile(v):
                out.append(f"<div><img class='figure' alt='{e(os.path.basename(v))}' src='{_data_uri(v)}'></div>")
        out.append(f"<details><summary>resolved config</summary><pre>{e(_config_text(entry))}</pre></details>")
        out.append(f"<details><summary>versions and machine</summary><pre>"
                   f"{e(json.dumps({'versions': d.get('versions'), 'machine': d.get('machine')}, indent=2))}"
                   f"</pre></details>")
    out.append("</body></html>")
    return "\n".join(out)


def write_html(doc: dict, path: str) -> None:
    if not path.endswith(".html"):
        raise ValueError(f"--out {path}: the report is an .html file")
    folder = os.path.dirname(os.path.abspath(path))
    os.makedirs(folder, exist_ok=True)
    write_text_atomic(path, render_html(doc))


# ---------------------------------------------------------------------------
# Markdown and the README

def _protocol_notes(rows: list[dict]) -> list[str]:
    return list(dict.fromkeys(r["protocol"] for r in rows if r["protocol"]))


def claims_markdown(doc: dict, experiment: Optional[str] = None) -> str:
    rows = [r for r in doc["claims"] if experiment is None or r["experiment"] == experiment]
    notes = _protocol_notes(rows)
    lines = ["| claim | paper | ours | verdict | result |", "|---|---|---|---|---|"]
    for r in rows:
        ref = f" [{notes.index(r['protocol']) + 1}]" if r["protocol"] else ""
        lines.append(f"| {_md(r['statement'])}{ref} | {_md(r['paper'])} | {_md(_ours(r))} | **{_held(r)}** | "
                     f"{_md(r['source'] or r['note'])} |")
    if notes:
        lines.append("")
        lines += [f"[{i + 1}] {_md(n)}." for i, n in enumerate(notes)]
    return "\n".join(lines)


def runs_markdown(doc: dict, experiment: Optional[str] = None, relative_to: Optional[str] = None) -> str:
    lines = ["| result | what | wall time |", "|---|---|---|"]
    for entry in doc["entries"]:
        if experiment is not None and entry["experiment"] != experiment:
            continue
        where = os.path.relpath(entry["dir"], relative_to) if relative_to else entry["dir"]
        if entry["kind"] == "run":
            wall = f"{entry['doc'].get('timing_s', {}).get('wall', float('nan')):.1f} s"
        else:
            walls = [r["doc"].get("timing_s", {}).get("wall", 0.0) for r in entry["runs"]]
            wall = f"{sum(walls):.0f} s over {len(walls)} runs"
        lines.append(f"| `{where}` | {_md(_headline(entry))} | {wall} |")
    return "\n".join(lines)


def _md(text: str) -> str:
    return str(text).replace("|", "\\|").replace("\n", " ")


def render_markdown(doc: dict, path: str) -> str:
    base = os.path.dirname(os.path.abspath(path))
    out = ["# myoctl report", "", "## The papers' claims beside ours", "", claims_markdown(doc), "",
           "## Results", "", runs_markdown(doc, relative_to=base), ""]
    for entry in doc["entries"]:
        for f in entry["figures"]:
            out.append(f"![{os.path.basename(f)}]({os.path.relpath(f, base)})")
    return "\n".join(out) + "\n"


def write_markdown(doc: dict, path: str) -> None:
    write_text_atomic(path, render_markdown(doc, path))


_BLOCK = re.compile(r"(<!-- myoctl-report:begin (\w+) -->\n)(.*?)(<!-- myoctl-report:end \2 -->)", re.S)


def readme_blocks(doc: dict, readme_text: str, readme_path: str) -> str:
    """``readme_text`` with every report block regenerated from ``doc``."""
    base = os.path.dirname(os.path.abspath(readme_path))

    def fill(m):
        name = m.group(2)
        body = (claims_markdown(doc, name) + "\n\n" + runs_markdown(doc, name, relative_to=base) + "\n")
        return m.group(1) + body + m.group(4)

    if not _BLOCK.search(readme_text):
        raise ValueError(f"{readme_path}: no '<!-- myoctl-report:begin NAME -->' block to regenerate")
    return _BLOCK.sub(fill, readme_text)


def update_readme(doc: dict, path: str) -> None:
    with open(path, encoding="utf-8") as f:
        text = f.read()
    write_text_atomic(path, readme_blocks(doc, text, path))
