"""The command line: the demo's output and exit codes, errors as one line on stderr."""

from __future__ import annotations

import ast
import subprocess
import sys

import numpy as np
import pytest

from naoopt import cli, models

CROUCH = [0.0, 0.0, -0.45, 0.9, -0.45, 0.0]  # the demo's pose of each leg


def _ik_lines(out: str) -> dict[str, str]:
    lines = [line.strip() for line in out.splitlines()]
    return {leg: line for line in lines for leg in ("left", "right") if line.startswith(f"IK ({leg})")}


def _check_demo_output(out: str, robot: models.Robot) -> None:
    lines = out.splitlines()
    assert lines[0].startswith(f"model {robot.name}: {robot.total_mass:.4f} kg, joints LHipYawPitch, LHipRoll")
    assert lines[0].endswith("RAnkleRoll")
    ik = _ik_lines(out)
    assert set(ik) == {"left", "right"}
    for line in ik.values():
        angles = ast.literal_eval(line.split(":", 1)[1].split("rad")[0].strip())
        np.testing.assert_allclose(angles, CROUCH, rtol=0, atol=1e-6)  # printed with 6 decimals
        assert float(line.rsplit("error", 1)[1]) < 1e-9


def test_demo(capsys):
    assert cli.main(["demo"]) == 0
    captured = capsys.readouterr()
    assert captured.err == ""
    _check_demo_output(captured.out, models.paper())
    # the paper's legs in the crouch, by hand: sole x = (thigh - tibia) sin 0.45, z = -(thigh + tibia) cos 0.45 - foot
    x, z = (0.100 - 0.10275) * np.sin(0.45), -(0.100 + 0.10275) * np.cos(0.45) - 0.04519
    for frame, y in (("l_sole", 0.05), ("r_sole", -0.05)):
        line = next(line for line in captured.out.splitlines() if line.startswith(frame))
        pos = ast.literal_eval(line.split(":", 1)[1].strip())
        np.testing.assert_allclose(pos, [x, y, z], rtol=0, atol=5e-6)  # printed with 5 decimals


def test_demo_nao_v5_and_urdf_path(capsys, tmp_path):
    assert cli.main(["demo", "--model", "nao_v5"]) == 0
    _check_demo_output(capsys.readouterr().out, models.nao_v5())
    path = tmp_path / "v5.urdf"
    models.nao_v5().to_urdf(path)
    assert cli.main(["demo", "--model", str(path)]) == 0
    _check_demo_output(capsys.readouterr().out, models.nao_v5())


def test_demo_missing_model_file(capsys):
    assert cli.main(["demo", "--model", "/no/such.urdf"]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    lines = captured.err.splitlines()
    assert len(lines) == 1 and captured.err.endswith("\n")
    assert lines[0].startswith("naoopt: error:")
    assert "/no/such.urdf" in lines[0]


def test_demo_malformed_model_file(capsys, tmp_path):
    path = tmp_path / "bad.urdf"
    path.write_text("<robot")
    assert cli.main(["demo", "--model", str(path)]) == 2
    lines = capsys.readouterr().err.splitlines()
    assert len(lines) == 1 and lines[0].startswith("naoopt: error:")


def test_usage_errors_exit_2(capsys):
    with pytest.raises(SystemExit) as exc:
        cli.main([])
    assert exc.value.code == 2
    with pytest.raises(SystemExit) as exc:
        cli.main(["demo", "--no-such-option"])
    assert exc.value.code == 2


def test_python_dash_m():
    proc = subprocess.run(
        [sys.executable, "-m", "naoopt", "demo"], capture_output=True, text=True, timeout=120, check=False
    )
    assert proc.returncode == 0, proc.stderr
    _check_demo_output(proc.stdout, models.paper())
