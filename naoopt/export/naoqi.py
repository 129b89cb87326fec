"""``naoopt export naoqi``: a gait as the arguments of NAOqi's ``ALMotion.angleInterpolation``.

:func:`naoqi_data` gives the arguments (``names``, ``angleLists``, ``timeLists``) of a results
folder's gait; :func:`export_naoqi` writes them as JSON with a player script, ``play_naoqi.py``.
"""

from __future__ import annotations

import json
import os
import tempfile
from importlib import resources
from pathlib import Path

import numpy as np

from ..errors import InputError
from ..models import JOINT_NAMES
from .library import read_gait

#: The joints written (RHipYawPitch follows LHipYawPitch on the robot).
NAMES = tuple(j for j in JOINT_NAMES if j != "RHipYawPitch")
PLAYER = "play_naoqi.py"
#: The walk an export plays by default (s): whole cycles, rounded up.
WALK_SECONDS = 10.0


def naoqi_data(
    folder: object, gait: str = "optimised", cycles: int | None = None, lead_in: float = 1.0, force: bool = False
) -> dict[str, object]:
    """The ``angleInterpolation`` arguments of a results folder's gait.

    The gait's samples are the keys, over ``cycles`` cycles and closed by the first sample again
    (the motion ends where a cycle starts): key i is sample i mod n at ``lead_in + i * cycle / n``
    seconds after the call. ``RHipYawPitch`` is left out (NAOqi drives it from ``LHipYawPitch``).

    Args:
        folder: A results folder written by ``naoopt optimise`` (``results/<problem>/``).
        gait: ``optimised`` or ``baseline``.
        cycles: Gait cycles (two steps each) to play, an integer >= 1 (default: a walk of
            :data:`WALK_SECONDS`, the cycles rounded up).
        lead_in: Seconds from the call to the first key (> 0): the time the robot has to move
            from where it stands to the gait's first posture.
        force: Export the gait of a failed optimisation too; the data then says so
            (``failed_plan``: why it failed).

    Returns:
        ``names`` (NAOqi joint names), ``angleLists`` (rad, one list a joint) and ``timeLists``
        (s, one list a joint), ``isAbsolute`` (True) and ``call``, with what they came from:
        ``source``, ``gait``, ``cycles``, ``cycle_time`` (s), ``step_length`` (m), ``step_time``
        (s), ``samples_per_cycle``, ``lead_in`` (s), ``failed_plan`` (None, or why the plan's
        optimisation failed) and a ``note``.

    Raises:
        InputError: The folder holds a failed optimisation (without ``force``), ``cycles`` or
            ``lead_in`` is invalid (named ``--cycles``, ``--lead-in``), the folder holds no
            readable gait (:func:`~naoopt.export.library.read_gait`), or the gait's two
            HipYawPitch angles differ (NAO has one motor for both).
    """
    if cycles is not None and (isinstance(cycles, bool) or not isinstance(cycles, int) or cycles < 1):
        raise InputError("--cycles", "an integer >= 1", repr(cycles))
    if not isinstance(lead_in, int | float) or not np.isfinite(lead_in) or lead_in <= 0:
        raise InputError("--lead-in", "a time > 0 s", repr(lead_in))
    g = read_gait(folder, gait, force)
    lh, rh = JOINT_NAMES.index("LHipYawPitch"), JOINT_NAMES.index("RHipYawPitch")
    gap = float(np.max(np.abs(g.q[:, lh] - g.q[:, rh])))
    if gap > 1e-9:
        raise InputError(
            "folder",
            "a gait whose two HipYawPitch angles are equal (NAO has one motor for both)",
            f"{gap:.3g} rad apart",
        )
    n, cycle = len(g.t), 2 * g.step_time
    cycles = max(1, int(np.ceil(WALK_SECONDS / cycle - 1e-9))) if cycles is None else cycles
    k = np.arange(cycles * n + 1)
    times = [float(lead_in + i * cycle / n) for i in k]
    angles = {j: [float(g.q[i % n, JOINT_NAMES.index(j)]) for i in k] for j in NAMES}
    return {
        "names": list(NAMES),
        "angleLists": [angles[j] for j in NAMES],
        "timeLists": [times for _ in NAMES],
        "isAbsolute": True,
        "call": "ALMotion.angleInterpolation(names, angleLists, timeLists, isAbsolute)",
        "source": str(Path(g.folder).resolve()),
        "gait": gait,
        "cycles": cycles,
        "cycle_time": cycle,
        "step_length": g.step_length,
        "step_time": g.step_time,
        "samples_per_cycle": n,
        "lead_in": float(lead_in),
        "failed_plan": g.failure,
        "note": "times in s from the call, angles in rad (NAOqi's names and signs); RHipYawPitch is left out: "
        "NAO's two HipYawPitch joints are one motor, driven as LHipYawPitch (the gait's two are equal). "
        "Key i is the gait's sample i mod n at t = lead_in + i * cycle_time / n; the last closes the cycle.",
    }


def _write(path: Path, text: str, mode: int) -> None:
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w") as fh:
            fh.write(text)
        os.chmod(tmp, mode)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)


def export_naoqi(
    folder: object,
    out: object,
    gait: str = "optimised",
    cycles: int | None = None,
    lead_in: float = 1.0,
    force: bool = False,
) -> Path:
    """Write the gait's ``angleInterpolation`` file ``out`` and ``play_naoqi.py`` beside it (atomically).

    The player plays the file on a robot with the NAOqi Python SDK (not a dependency of this
    project) or checks it with ``--dry-run``.

    Args:
        folder: A results folder written by ``naoopt optimise`` (``results/<problem>/``).
        out: The JSON file to write (``.json``); its folder is created if needed.
        gait: ``optimised`` or ``baseline``.
        cycles: Gait cycles (two steps each) to play, an integer >= 1 (default: a walk of
            :data:`WALK_SECONDS`).
        lead_in: Seconds from the call to the first key (> 0).
        force: Export the gait of a failed optimisation too (the file says it is one).

    Returns:
        ``out``, holding :func:`naoqi_data`'s arguments.

    Raises:
        InputError: As :func:`naoqi_data`, or ``out`` does not end in ``.json``.
    """
    data = naoqi_data(folder, gait, cycles, lead_in, force)
    target = Path(str(out))
    if target.suffix != ".json":
        raise InputError("--out", "a file name ending in .json", str(target))
    target.parent.mkdir(parents=True, exist_ok=True)
    _write(target, json.dumps(data, indent=1) + "\n", 0o644)
    _write(target.parent / PLAYER, resources.files("naoopt.export").joinpath(f"src/{PLAYER}").read_text(), 0o755)
    return target
