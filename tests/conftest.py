"""Shared fixtures: the built-in models, and their URDFs loaded by Pinocchio (cached per session)."""

from __future__ import annotations

from collections.abc import Callable

import known
import pinocchio as pin
import pytest

from naoopt import models


@pytest.fixture(params=known.MODEL_NAMES)
def robot(request: pytest.FixtureRequest) -> models.Robot:
    """Each built-in model in turn."""
    return known.robot(request.param)


@pytest.fixture(params=known.LEGS)
def leg(request: pytest.FixtureRequest) -> str:
    """Each leg in turn."""
    return request.param


@pytest.fixture(scope="session")
def pin_model(tmp_path_factory: pytest.TempPathFactory) -> Callable[[models.Robot, str], pin.Model]:
    """``pin_model(robot, root)``: the model written by ``robot.to_urdf(path, root=root)``, loaded by Pinocchio."""
    folder = tmp_path_factory.mktemp("urdf")
    cache: dict[tuple[str, str], pin.Model] = {}

    def get(robot: models.Robot, root: str = "torso") -> pin.Model:
        key = (robot.parameter_hash, root)
        if key not in cache:
            cache[key] = known.pinocchio_model(robot, folder, root)
        return cache[key]

    return get
