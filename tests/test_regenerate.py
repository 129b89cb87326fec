"""The committed results match the code: ``naoopt regenerate --check``, relative paths, a light
repository, and outputs that are the same file when the same numbers are written again."""

from __future__ import annotations

import json
import shutil
import subprocess
from pathlib import Path

import pytest

from naoopt.cli import main
from naoopt.commands import regenerate
from naoopt.simulate import run_simulate

ROOT = Path(__file__).resolve().parents[1]
#: Image files in git at most, and their size (bytes): the figures the README and docs show.
MAX_IMAGES, MAX_IMAGE_BYTES = 20, 5 * 2**20
#: The tracked size of results/ at most (bytes): its CSVs and JSONs.
MAX_RESULTS_BYTES = 35 * 2**20


def _tracked(*patterns: str) -> list[Path]:
    if not (ROOT / ".git").exists() or shutil.which("git") is None:
        pytest.skip("not a git checkout")
    out = subprocess.run(["git", "ls-files", "-z", *patterns], cwd=ROOT, capture_output=True, check=True).stdout
    return [ROOT / p for p in out.decode().split("\0") if p]


def test_nothing_committed_is_stale():
    stale = regenerate.check(ROOT)
    assert stale == [], "stale (run 'naoopt regenerate'):\n" + "\n".join(map(str, stale))


def _copy(tmp_path: Path) -> Path:
    """The repository's problems, codegen and results (no figures) in a temporary folder."""
    root = tmp_path / "repo"
    shutil.copytree(ROOT / "problems", root / "problems")
    shutil.copytree(ROOT / "codegen", root / "codegen", ignore=shutil.ignore_patterns("*.so", "*.o", "*.a"))
    shutil.copytree(ROOT / "results", root / "results", ignore=shutil.ignore_patterns("*.png", "*.gif", "*.mp4"))
    return root


def test_an_edited_problem_file_makes_its_results_stale(tmp_path, capsys):
    root = _copy(tmp_path)
    assert regenerate.check(root) == []  # every stored path is relative: a moved tree is as fresh
    path = root / "problems" / "tight_margin_v5.toml"  # no sweep is based on it
    text = path.read_text()
    assert "zmp_margin = 0.035" in text
    path.write_text(text.replace("zmp_margin = 0.035", "zmp_margin = 0.036"))
    stale = regenerate.check(root)
    assert [s.path for s in stale] == ["results/tight_margin_v5"], stale
    capsys.readouterr()
    assert main(["regenerate", "--check", "--root", str(root)]) == 1
    out = capsys.readouterr().out
    assert "stale: results/tight_margin_v5: its key differs" in out and "1 stale" in out
    base = root / "problems" / "paper_walk_v5.toml"  # the posture sweep's base: its points too
    base.write_text(base.read_text().replace("knee_margin = 0.05 ", "knee_margin = 0.06 "))
    paths = [s.path for s in regenerate.check(root)]
    assert "results/paper_walk_v5" in paths
    assert sum(p.startswith("results/posture_sweep_v5/hip_height_") for p in paths) == 10, paths


def test_a_changed_simulation_or_sweep_point_or_library_is_stale(tmp_path):
    root = _copy(tmp_path)
    csv_file = root / "results" / "paper_walk_v5" / "optimised.csv"
    csv_file.write_text(csv_file.read_text() + "\n")
    sweep = root / "problems" / "posture_sweep_v5.toml"
    sweep.write_text(sweep.read_text().replace("0.1975", "0.1970"))
    point = next((root / "results" / "library_v5").glob("step_length_*/point.json"))
    info = json.loads(point.read_text())
    point.write_text(json.dumps({**info, "key": "0" * 20}))
    (root / "results" / "orphan").mkdir()
    paths = {s.path for s in regenerate.check(root)}
    assert "results/paper_walk_v5/sim_optimised" in paths
    assert any(p.startswith("results/posture_sweep_v5/hip_height_0.197_") for p in paths), paths
    assert f"results/library_v5/{point.parent.name}" in paths and "codegen/library_v5" in paths
    assert "results/orphan" in paths


def test_no_absolute_path_in_committed_results():
    roots = ("/work/", "/home/", "/root/", "/tmp/", "/Users/", str(ROOT))

    def strings(value: object) -> list[str]:
        if isinstance(value, str):
            return [value]
        if isinstance(value, dict):
            return [s for k, v in value.items() for s in (k, *strings(v))]
        if isinstance(value, list):
            return [s for v in value for s in strings(v)]
        return []

    files = _tracked("results")
    assert files
    for path in files:
        if path.suffix == ".json":
            bad = [s for s in strings(json.loads(path.read_text())) if s.startswith("/") or s.startswith(roots)]
            assert not bad, f"{path.relative_to(ROOT)}: {bad[:3]}"
        elif path.suffix in (".csv", ".toml"):
            text = path.read_text()
            assert not any(r in text for r in roots), path.relative_to(ROOT)


def test_the_repository_is_light():
    results = _tracked("results")
    size = sum(p.stat().st_size for p in results)
    assert size < MAX_RESULTS_BYTES, f"results/ tracks {size / 2**20:.1f} MB"
    images = [p for p in _tracked() if p.suffix.lower() in (".png", ".gif", ".mp4", ".jpg", ".svg")]
    assert len(images) <= MAX_IMAGES, [str(p.relative_to(ROOT)) for p in images]
    assert sum(p.stat().st_size for p in images) <= MAX_IMAGE_BYTES
    assert not [p for p in results if p.suffix.lower() in (".png", ".gif", ".mp4")], "figures of results/ are ignored"
    for source, target in regenerate.DOC_FIGURES:
        assert (ROOT / target).is_file(), f"{target} (copied from {source} by 'naoopt regenerate')"


def test_optimise_twice_writes_the_same_files(tmp_path, capsys):
    """Two runs of the README's command: every file the same bytes, but the wall times (timing.json,
    git-ignored); the figures carry no software version or date."""
    for run in ("a", "b"):
        assert (
            main(["optimise", str(ROOT / "problems" / "paper_walk.toml"), "--quiet", "--out", str(tmp_path / run)]) == 0
        )
    capsys.readouterr()
    a, b = tmp_path / "a" / "paper_walk", tmp_path / "b" / "paper_walk"
    names = sorted(p.relative_to(a) for p in a.rglob("*") if p.is_file())
    assert names == sorted(p.relative_to(b) for p in b.rglob("*") if p.is_file())
    assert Path("timing.json") in names and any(n.suffix == ".png" for n in names)
    differ = [str(n) for n in names if (a / n).read_bytes() != (b / n).read_bytes()]
    assert differ == ["timing.json"]
    assert b"Software" not in (a / "feet.png").read_bytes()
    ignored = subprocess.run(["git", "check-ignore", "-q", "results/paper_walk/timing.json"], cwd=ROOT)
    assert ignored.returncode == 0, "timing.json must be git-ignored under results/"
    # simulated (in the comparison's order, not the alphabet's), then optimised again: the
    # simulations of the same plans stay, and every file but the wall times is the same
    run_simulate(a, ["baseline", "preview", "optimised"], {"cycles": 1}, plots=False)
    before = {n: (a / n).read_bytes() for n in _files(a)}
    assert main(["optimise", str(ROOT / "problems" / "paper_walk.toml"), "--quiet", "--out", str(tmp_path / "a")]) == 0
    after = {n: (a / n).read_bytes() for n in _files(a)}
    assert sorted(after) == sorted(before)
    assert [str(n) for n in after if after[n] != before[n] and n.name != "timing.json"] == []
    assert list(json.loads((a / "summary.json").read_text())["simulation"]) == ["baseline", "preview", "optimised"]


def _files(folder: Path) -> list[Path]:
    return sorted(p.relative_to(folder) for p in folder.rglob("*") if p.is_file())
