"""``myoctl report``: claims beside ours, figures embedded, checked in a real
browser; the README's result blocks are generated, never typed."""
import os
import re
import shutil
import subprocess
import sys

import pytest

from myoctl import report, sweep

from test_sweep import SPEC, tiny_cfg

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))


@pytest.fixture(scope="module")
def results(tmp_path_factory):
    root = tmp_path_factory.mktemp("results")
    sweep.run_sweep(SPEC, tiny_cfg(), [("variant", ["full", "no_esn"])], [0, 1], str(root / "ablation"),
                    workers=2, reference={"variant": "full"}, progress=False)
    subprocess.run([sys.executable, "-m", "myoctl", "run", "tracking", "--quick", "--out", str(root / "single"),
                    "--no-progress"], check=True, capture_output=True)
    return root


def test_claims_are_set_beside_ours_with_a_verdict(results):
    doc = report.build([str(results)])
    kinds = {e["kind"] for e in doc["entries"]}
    assert kinds == {"run", "sweep"}
    by_id = {}
    for r in doc["claims"]:
        by_id.setdefault(r["id"], []).append(r)
    # sim1's RMSE claim is checked on the single run and on the sweep's full cell.
    sim1 = by_id["sim1_rmse"]
    assert {r["n"] for r in sim1} == {1, 2}
    for r in sim1:
        assert r["held"] == (r["mean"] <= 0.15)
        assert "no unit and no normaliser" in r["protocol"]
        assert r["note"].endswith("mm")  # the RMSE in mm beside the relative one
    # The ablation claim needs the sim2 arm: these arm2 results do not match it.
    assert by_id["sim2_beats_no_esn"][0]["held"] is None


def test_html_is_self_contained_and_loads_every_figure_in_a_browser(results, tmp_path):
    out = tmp_path / "report.html"
    md = tmp_path / "report.md"
    subprocess.run([sys.executable, "-m", "myoctl", "report", str(results), "--out", str(out), "--markdown", str(md)],
                   check=True, capture_output=True)
    page = out.read_text()
    n_figures = page.count("<img class='figure'")
    assert n_figures >= 4  # the sweep figure and the single run's three
    assert "src='data:image/png;base64," in page and "file://" not in page
    assert "held" in page and "resolved config" in page and "versions and machine" in page
    assert "| claim | paper | ours | verdict | result |" in md.read_text()
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    if chromium is None:
        pytest.skip("Chromium is not installed (Debian package 'chromium'): the report was not checked in a browser")
    flags = [chromium, "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
             "--disable-background-networking", "--disable-component-update", "--disable-sync",
             f"--user-data-dir={tmp_path / 'profile'}"]
    # Chromium is not our code: under make test-sanitize it must not inherit the
    # preloaded ASan runtime (it hangs under it).
    env = {k: v for k, v in os.environ.items() if k not in ("LD_PRELOAD", "ASAN_OPTIONS", "UBSAN_OPTIONS")}
    dom = subprocess.run(flags + ["--dump-dom", out.as_uri()], capture_output=True, text=True, timeout=120, env=env)
    m = re.search(r'data-figures-loaded="(\d+)/(\d+)"', dom.stdout)
    assert m, dom.stderr[-2000:]
    assert int(m.group(1)) == int(m.group(2)) == n_figures
    shot = tmp_path / "shot.png"
    subprocess.run(flags + [f"--screenshot={shot}", "--window-size=1200,1600", out.as_uri()], capture_output=True,
                   timeout=120, env=env)
    data = shot.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 20000  # a page with figures, not a blank one


def test_readme_blocks_are_regenerated_from_the_result_files():
    # Every number in the README's result blocks comes from docs/results; a
    # hand-edited number fails here (regenerate: see the README).
    readme = os.path.join(REPO, "README.md")
    with open(readme, encoding="utf-8") as f:
        text = f.read()
    doc = report.build([os.path.join(REPO, "docs", "results")])
    assert report.readme_blocks(doc, text, readme) == text, (
        "README result blocks are stale: run  myoctl report docs/results --out /tmp/report.html --readme README.md")
    edited = text.replace("| **held** |", "| **not held** |", 1)
    assert edited != text and report.readme_blocks(doc, edited, readme) == text


def test_report_of_nothing_is_a_clear_error(tmp_path):
    with pytest.raises(ValueError, match="no result.json or sweep.json"):
        report.build([str(tmp_path)])
    with pytest.raises(ValueError, match="not a folder"):
        report.build([str(tmp_path / "nope")])


def test_every_file_the_readme_links_to_exists():
    # A regenerated results folder with another seed leaves an image link in
    # the README's prose pointing at nothing (the body_scheme figures once did).
    with open(os.path.join(REPO, "README.md"), encoding="utf-8") as f:
        text = f.read()
    targets = [t.split("#")[0] for t in re.findall(r"\]\(([^)\s]+)\)", text)]
    local = [t for t in targets if t and not re.match(r"[a-z]+:", t)]
    assert local, "the README links to no file of the repository"
    missing = [t for t in local if not os.path.exists(os.path.join(REPO, t))]
    assert not missing, f"README links to missing files: {missing}"


def test_a_result_names_every_setting_that_differs_from_its_preset():
    from myoctl.config import to_dict, with_overrides
    from myoctl.experiments import ds_reaching as dr

    spec = type("Spec", (), {"presets": dr.PRESETS})
    changed = with_overrides(dr.PRESETS["grasp"], {"model.initialisation": "kmeans++", "teacher.front_reach_m": 0.03})
    assert sorted(report._changes(spec, "grasp", to_dict(changed))) == ["model.initialisation=kmeans++",
                                                                         "teacher.front_reach_m=0.03"]
    # A config read back from JSON (tuples as lists) differs in nothing.
    import json
    assert report._changes(spec, "grasp", json.loads(json.dumps(to_dict(dr.PRESETS["grasp"])))) == []
