"""Markdown tables over several results folders (``naoopt compare --markdown results/*``): the
README's tables are printed by this, from the committed ``summary.json`` files, never typed."""

from __future__ import annotations

import json
from pathlib import Path

from ..errors import InputError


def _load(folder: Path) -> dict:
    path = folder / "summary.json"
    if not path.is_file():
        raise InputError("folder", "a results folder with a summary.json (from 'naoopt optimise')", str(folder))
    try:
        return json.loads(path.read_text())
    except json.JSONDecodeError as exc:
        raise InputError("folder", f"a readable summary.json ({exc})", str(path)) from None


def _f(x: object, fmt: str = ".3f", scale: float = 1.0) -> str:
    return "n/a" if x is None else format(float(x) * scale, fmt)  # type: ignore[arg-type]


def _get(d: dict, *keys: str) -> object:
    for k in keys:
        if not isinstance(d, dict) or k not in d:
            return None
        d = d[k]
    return d


def markdown(folders: list[Path]) -> str:
    """Two tables: costs of every gait side by side, and what makes a gait executable.

    Args:
        folders: Results folders, each with its ``summary.json``; a row each, in this order,
            named by the folder.

    Returns:
        Two Markdown tables, a blank line apart. The first: each gait's cost, the optimised gait's
            change against the paper's and the corrected preview's (else the preview's), energy (J),
            the ZMP margin (mm; on the problem's samples, and for the optimised gait at the dense
            re-check) and the solver's iterations. The second: hip height (m), stance knee (rad),
            peak speed over its limit, the preview's worst ZMP error (mm; planned and corrected),
            whether the paper's and the optimised gait walk in simulation and their CoP errors (mm
            RMS). Missing values read ``n/a``.

    Raises:
        InputError: A folder has no ``summary.json``, or it is not readable JSON.
    """
    rows = [(f.name, _load(f)) for f in folders]
    out = [
        "| problem | model | cost: paper | preview | preview+mb | optimised | optimised vs paper | vs preview+mb "
        "| energy (J): paper | optimised | ZMP margin (mm): paper | optimised | verified at 10x | iterations |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for name, s in rows:
        b, o = s.get("baseline", {}), s.get("optimised") or {}
        pm = s.get("preview_multibody") or s.get("preview") or {}

        def rel(x: object, y: object) -> str:
            return "n/a" if x is None or y is None or not x else f"{100 * (float(y) - float(x)) / float(x):+.1f}%"  # type: ignore[arg-type]

        out.append(
            f"| {name} | {s.get('model')} | {_f(b.get('cost'))} | {_f(_get(s, 'preview', 'cost'))} "
            f"| {_f(_get(s, 'preview_multibody', 'cost'))} | {_f(o.get('cost'))} | {rel(b.get('cost'), o.get('cost'))} "
            f"| {rel(pm.get('cost'), o.get('cost'))} | {_f(b.get('energy'))} | {_f(o.get('energy'))} "
            f"| {_f(_get(b, 'zmp', 'min_margin'), '.1f', 1e3)} | {_f(_get(o, 'zmp', 'min_margin'), '.1f', 1e3)} "
            f"| {_f(_get(s, 'verification', 'min_zmp_margin'), '.1f', 1e3)} | {_get(s, 'solver', 'iterations')} |"
        )
    out += [
        "",
        "| problem | hip height (m): paper | optimised | stance knee min (rad): paper | optimised "
        "| peak speed / limit: paper | preview+mb | optimised | preview ZMP error, worst (mm): plan | corrected "
        "| walks in simulation: paper | optimised | CoP error RMS (mm): paper | optimised |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for name, s in rows:
        b, o = s.get("baseline", {}), s.get("optimised") or {}
        pm = s.get("preview_multibody") or {}

        def hips(g: dict) -> str:
            return f"{_f(_get(g, 'hip_height', 'min'))}-{_f(_get(g, 'hip_height', 'max'))}"

        def sim(gait: str, key: str, scale: float = 1.0, s: dict = s) -> str:
            v = _get(s, "simulation", gait, key)
            if isinstance(v, bool):
                outside = _get(s, "simulation", gait, "plan_problem")
                if v and outside:
                    return f"yes, outside its plan's limits: {outside}"
                if v:
                    return "yes"
                t_fall = _get(s, "simulation", gait, "t_fall")
                if t_fall is not None:
                    return f"no: falls at {_f(t_fall, '.2f')} s"
                return f"no: drifts {_f(_get(s, 'simulation', gait, 'drift_distance'), '.2f')} m"
            return _f(v, ".1f", scale)

        out.append(
            f"| {name} | {hips(b)} | {hips(o)} | {_f(_get(b, 'stance_knee', 'min'))} "
            f"| {_f(_get(o, 'stance_knee', 'min'))} "
            f"| {_f(b.get('peak_speed_ratio'), '.2f')} | {_f(pm.get('peak_speed_ratio'), '.2f')} "
            f"| {_f(o.get('peak_speed_ratio'), '.2f')} | {_f(_get(s, 'preview', 'zmp_error', 'max'), '.1f', 1e3)} "
            f"| {_f(_get(s, 'preview_multibody', 'zmp_error', 'max'), '.1f', 1e3)} "
            f"| {sim('baseline', 'walked')} | {sim('optimised', 'walked')} "
            f"| {sim('baseline', 'cop_error_rms', 1e3)} | {sim('optimised', 'cop_error_rms', 1e3)} |"
        )
    return "\n".join(out)
