"""Input checks shared by the public functions (internal)."""

from __future__ import annotations

from collections.abc import Iterable

import numpy as np

from .errors import InputError, UnknownNameError

#: Tolerance on orthonormality of a rotation matrix given by a user.
ROTATION_TOL = 1e-6


def finite_array(value: object, name: str, shape: tuple[int, ...] | None = None) -> np.ndarray:
    """Return ``value`` as a float array of ``shape``, or raise :class:`InputError`."""
    try:
        arr = np.array(value, dtype=float)
    except (TypeError, ValueError):
        raise InputError(name, f"an array of numbers{_shape_text(shape)}", type(value).__name__) from None
    if shape is not None:
        if arr.size == int(np.prod(shape)) and arr.ndim <= 2 and len(shape) == 1:
            arr = arr.reshape(shape)
        if arr.shape != shape:
            raise InputError(name, f"shape {shape}", f"shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise InputError(name, "finite numbers (no NaN or inf)", "a non-finite entry")
    return arr


def vector(value: object, name: str, n: int) -> np.ndarray:
    """A finite vector of length ``n`` (row, column or flat)."""
    return finite_array(value, name, (n,))


def pose(value: object, name: str) -> np.ndarray:
    """A 4x4 homogeneous transform with a proper rotation block."""
    T = finite_array(value, name, (4, 4))
    if not np.allclose(T[3], [0.0, 0.0, 0.0, 1.0], atol=1e-12, rtol=0):
        raise InputError(name, "a homogeneous transform with last row [0, 0, 0, 1]", T[3].tolist())
    rotation(T[:3, :3], name + "[:3, :3]")
    return T


def rotation(value: object, name: str) -> np.ndarray:
    """A 3x3 rotation matrix (orthonormal within 1e-6, determinant +1)."""
    R = finite_array(value, name, (3, 3))
    err = float(np.max(np.abs(R.T @ R - np.eye(3))))
    if err > ROTATION_TOL or np.linalg.det(R) < 0:
        raise InputError(
            name,
            "a rotation matrix (R^T R = I, det R = +1)",
            f"orthonormality error {err:.3g}, det {np.linalg.det(R):.3g}",
        )
    return R


def choice(value: object, name: str, valid: Iterable[object]) -> object:
    """``value`` if it is one of ``valid``, else :class:`UnknownNameError` listing them."""
    valid = tuple(valid)
    if value not in valid:
        raise UnknownNameError(name, value, [str(v) for v in valid])
    return value


def positive(value: object, name: str, allow_zero: bool = False) -> float:
    """A finite positive (or non-negative) float."""
    try:
        x = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        raise InputError(name, "a number", repr(value)) from None
    if not np.isfinite(x) or x < 0 or (x == 0 and not allow_zero):
        raise InputError(name, "a finite number " + (">= 0" if allow_zero else "> 0"), repr(value))
    return x


def _shape_text(shape: tuple[int, ...] | None) -> str:
    return "" if shape is None else f" of shape {shape}"


def evaluate(fn: object, **inputs: object) -> dict[str, np.ndarray]:
    """Call a package ``casadi.Function`` by input name, checking every input first.

    Each input must be finite and of the shape the function declares (a vector may be given
    flat); a missing, unknown, mis-shaped or non-finite input raises :class:`InputError` naming
    it. Returns the outputs by name as numpy arrays.

    Example:
        >>> from naoopt import dynamics, evaluate, models
        >>> out = evaluate(dynamics.gravity(models.paper()), q=[0.0] * 12)
        >>> out["B"].shape
        (12, 1)
    """
    import casadi as ca

    if not isinstance(fn, ca.Function):
        raise InputError("fn", "a casadi.Function", type(fn).__name__)
    names = fn.name_in()
    for key in inputs:
        if key not in names:
            raise UnknownNameError("input", key, names)
    args = {}
    for i, name in enumerate(names):
        if name not in inputs:
            raise InputError(name, f"a value (inputs of {fn.name()}: {', '.join(names)})", "nothing")
        shape = (fn.size1_in(i), fn.size2_in(i))
        arr = finite_array(inputs[name], name)
        if arr.ndim <= 1 and shape[1] == 1 and arr.size == shape[0]:
            arr = arr.reshape(shape)
        if arr.shape != shape:
            raise InputError(name, f"shape {shape}", f"shape {arr.shape}")
        args[name] = arr
    return {k: np.array(v) for k, v in fn(**args).items()}
