"""Dynamics of NAO's legs (Section 3.2, Eqs. 17-26), the ZMP, and the closed chain of double support.

Every function returns a cached ``casadi.Function`` with named inputs and outputs. Joint vectors are
in ``JOINT_NAMES`` order with NAOqi's signs whatever the ``support`` (a sole, or ``None``: the torso
fixed); the support frame is the world, z up.

Example:
    >>> import numpy as np
    >>> from naoopt import models, dynamics
    >>> robot = models.paper()
    >>> tau = dynamics.inverse(robot, "r_sole")(np.zeros(12), np.zeros(12), np.zeros(12))
    >>> tau.shape
    (12, 1)
"""

from __future__ import annotations

from functools import cache

import casadi as ca
import numpy as np

from .._validate import choice, positive
from ..errors import InputError, ModelError
from ..models import JOINT_NAMES, Robot
from . import lagrange
from .contact import frame_jacobian
from .derivatives import rnea_derivatives
from .rnea import G, Gravity, bodies, crba, rnea

#: What a function can hold fixed to the ground: the right sole (the paper's single support, Eq. 18),
#: the left sole, or ``None`` (the torso fixed, as a fixed-base URDF is rooted).
SUPPORTS = ("r_sole", "l_sole", None)
#: The formulations: the recursive Newton-Euler and composite rigid body algorithms (default), or
#: the paper's Lagrangian (Eq. 19) differentiated by CasADi (large, a cross-check).
METHODS = ("rnea", "lagrange")
_OPTS = {"cse": True}


def _check(robot: Robot, support: str | None, method: str = "rnea") -> None:
    if not isinstance(robot, Robot):
        raise ModelError(f"robot: expected a naoopt.models.Robot, got {type(robot).__name__}")
    choice(support, "support", SUPPORTS)
    choice(method, "method", METHODS)
    if not robot.has_masses:
        raise ModelError(f"robot {robot.name}: the model has no masses; dynamics need link masses and inertias")


def _gravity(g: object, allow_zero: bool = True) -> Gravity:
    """``g``: a magnitude (m/s^2) along the support frame's -z, or a gravity vector in the support
    frame (a tuple of 3 numbers, m/s^2: the support sole on a slope), checked."""
    if isinstance(g, tuple | list | np.ndarray):
        v = np.asarray(g, dtype=float).reshape(-1)
        if v.shape != (3,) or not np.all(np.isfinite(v)) or v[2] >= 0:
            raise InputError("g", "a magnitude or a gravity vector of 3 finite numbers pointing down (z < 0)", repr(g))
        return (float(v[0]), float(v[1]), float(v[2]))
    return positive(g, "g", allow_zero=allow_zero)


def _root(support: str | None) -> str:
    return "torso" if support is None else support


def _syms() -> tuple[ca.SX, ca.SX, ca.SX]:
    return ca.SX.sym("q", 12), ca.SX.sym("qd", 12), ca.SX.sym("qdd", 12)


@cache
def _terms(robot: Robot, support: str | None, method: str, g: Gravity) -> tuple[ca.SX, ...]:
    """(q, qd, qdd, tau, M, Cqd, B) as SX for one formulation."""
    if method == "lagrange":
        q, qd, qdd, M, Cqd, B, tau = lagrange.terms(robot, support, g)
        return q, qd, qdd, tau, M, Cqd, B
    tree = robot.tree(_root(support))
    q, qd, qdd = _syms()
    zero = ca.SX.zeros(12)
    armature = ca.DM(robot.armature)
    tau = rnea(tree, q, qd, qdd, g)[0] + armature * qdd
    M = crba(tree, q) + ca.diag(armature)
    Cqd = rnea(tree, q, qd, zero, 0.0)[0]
    B = rnea(tree, q, zero, zero, g)[0]
    return q, qd, qdd, tau, M, Cqd, B


def _name(base: str, support: str | None, method: str) -> str:
    return f"{base}_{support or 'torso'}" + ("_lagrange" if method == "lagrange" else "")


@cache
def inverse(robot: Robot, support: str | None = "r_sole", method: str = "rnea", g: Gravity = G) -> ca.Function:
    """Inverse dynamics, Eq. 25: the joint torques of a motion in single support.

    ``tau = M(q) qdd + C(q, qd) qd + B(q)``, each joint's ``armature * qdd`` included (the rotor
    spinning with its joint, gyroscopic coupling with the links left out, as in Pinocchio and
    MuJoCo).

    Args:
        robot: The model; it must have masses.
        support: The frame fixed to the ground, the world frame (z up): ``"r_sole"`` (the paper's
            case, Eq. 18), ``"l_sole"``, or ``None`` (the torso fixed).
        method: ``"rnea"``: recursive Newton-Euler on the tree rooted at the support (what the
            later stages evaluate and generate); ``"lagrange"``: the paper's Lagrangian (Eq. 19)
            differentiated by CasADi, large and slow to compile, kept as a cross-check.
        g: Gravity: its magnitude (m/s^2) along the support frame's -z (0: none), or a tuple of 3
            numbers, the gravity vector in the support frame (m/s^2, z < 0: a sole on a slope).

    Returns:
        ``casadi.Function`` ``inverse_dynamics_<support>`` (``torso`` for ``None``; ``_lagrange``
            appended for that method), cached per arguments. Inputs ``q`` (rad), ``qd`` (rad/s),
            ``qdd`` (rad/s^2), shape (12,) each, in ``JOINT_NAMES`` order. Output ``tau`` (N m),
            shape (12,).

    Raises:
        ModelError: ``robot`` is not a :class:`~naoopt.models.Robot`, or has no masses.
        UnknownNameError: ``support`` or ``method`` is not one of :data:`SUPPORTS`, :data:`METHODS`.
        InputError: ``g`` is neither a finite magnitude >= 0 nor a finite downward vector.
    """
    _check(robot, support, method)
    q, qd, qdd, tau, *_ = _terms(robot, support, method, _gravity(g))
    return ca.Function(
        _name("inverse_dynamics", support, method), [q, qd, qdd], [tau], ["q", "qd", "qdd"], ["tau"], _OPTS
    )


@cache
def inverse_derivatives(
    robot: Robot, support: str | None = "r_sole", g: Gravity = G, method: str = "analytic"
) -> ca.Function:
    """Partial derivatives of the inverse dynamics of Eq. 25 (for gradient-based optimisers).

    Args:
        robot: The model; it must have masses.
        support: ``"r_sole"``, ``"l_sole"`` or ``None`` (the torso fixed), as for :func:`inverse`.
        g: Gravity: a magnitude (m/s^2) along the support frame's -z, or a tuple of 3 numbers, the
            gravity vector in the support frame.
        method: ``"analytic"`` (default): Carpentier & Mansard's recursion in the world frame
            (:mod:`naoopt.dynamics.derivatives`, smaller than AD on a sole); ``"ad"``: reverse-mode
            AD of the Newton-Euler recursion (12 adjoint sweeps), kept as a cross-check.

    Returns:
        ``casadi.Function`` ``inverse_derivatives_<support>`` (``_ad`` appended for AD), cached.
            Inputs ``q`` (rad), ``qd`` (rad/s), ``qdd`` (rad/s^2), shape (12,) each. Output ``dtau``,
            shape (12, 36): [d tau/d q (N m/rad), d tau/d qd (N m s/rad), d tau/d qdd (kg m^2)], the
            last block being M with the armature on its diagonal.

    Raises:
        UnknownNameError: ``method``, or ``support``, is not a valid name.
        ModelError: ``robot`` is not a model with masses.
        InputError: ``g`` is not a valid gravity.
    """
    choice(method, "method", ("analytic", "ad"))
    fid = inverse(robot, support, "rnea", g)
    x = [ca.SX.sym(n, 12) for n in fid.name_in()]
    if method == "ad":
        dtau = ca.jtimes(fid(*x), ca.vertcat(*x), ca.SX.eye(12), True).T
    else:
        dq, dqd, M = rnea_derivatives(robot.tree(_root(support)), *x, _gravity(g))
        dtau = ca.horzcat(dq, dqd, M + ca.diag(ca.DM(robot.armature)))
    name = _name("inverse_derivatives", support, "rnea") + ("_ad" if method == "ad" else "")
    return ca.Function(name, x, [dtau], fid.name_in(), ["dtau"], _OPTS)


@cache
def mass_matrix(robot: Robot, support: str | None = "r_sole", method: str = "rnea") -> ca.Function:
    """The joint-space inertia matrix M(q) of Eq. 25.

    By the composite rigid body algorithm (``"rnea"``) or as the Hessian of the kinetic energy in
    qd (``"lagrange"``); the armature is on the diagonal.

    Args:
        robot: The model; it must have masses.
        support: ``"r_sole"``, ``"l_sole"`` or ``None`` (the torso fixed), as for :func:`inverse`.
        method: ``"rnea"`` or ``"lagrange"``, as for :func:`inverse`.

    Returns:
        ``casadi.Function`` ``mass_matrix_<support>``, cached. Input ``q`` (rad), shape (12,).
            Output ``M`` (kg m^2), shape (12, 12), symmetric and positive definite, but only
            semi-definite where a joint moves no inertia (the paper's swing ankle joints).

    Raises:
        ModelError: ``robot`` is not a model with masses.
        UnknownNameError: ``support`` or ``method`` is not a valid name.
    """
    _check(robot, support, method)
    q, _, _, _, M, _, _ = _terms(robot, support, method, G)
    return ca.Function(_name("mass_matrix", support, method), [q], [M], ["q"], ["M"], _OPTS)


@cache
def bias(robot: Robot, support: str | None = "r_sole", method: str = "rnea") -> ca.Function:
    """The Coriolis and centrifugal torques C(q, qd) qd of Eq. 25.

    The inverse dynamics at zero acceleration without gravity (``"rnea"``), or
    ``d/dq (dT/dqd) qd - dT/dq`` of the kinetic energy T (``"lagrange"``).

    Args:
        robot: The model; it must have masses.
        support: ``"r_sole"``, ``"l_sole"`` or ``None`` (the torso fixed), as for :func:`inverse`.
        method: ``"rnea"`` or ``"lagrange"``, as for :func:`inverse`.

    Returns:
        ``casadi.Function`` ``bias_<support>``, cached. Inputs ``q`` (rad), ``qd`` (rad/s), shape
            (12,) each. Output ``Cqd`` (N m), shape (12,).

    Raises:
        ModelError: ``robot`` is not a model with masses.
        UnknownNameError: ``support`` or ``method`` is not a valid name.
    """
    _check(robot, support, method)
    q, qd, _, _, _, Cqd, _ = _terms(robot, support, method, G)
    return ca.Function(_name("bias", support, method), [q, qd], [Cqd], ["q", "qd"], ["Cqd"], _OPTS)


@cache
def gravity(robot: Robot, support: str | None = "r_sole", method: str = "rnea", g: Gravity = G) -> ca.Function:
    """The gravity torques B(q) of Eq. 25 (the torques that hold a pose at rest).

    Args:
        robot: The model; it must have masses.
        support: ``"r_sole"``, ``"l_sole"`` or ``None`` (the torso fixed), as for :func:`inverse`.
        method: ``"rnea"`` or ``"lagrange"``, as for :func:`inverse`.
        g: Gravity: a magnitude (m/s^2) along the support frame's -z, or a tuple of 3 numbers, the
            gravity vector in the support frame.

    Returns:
        ``casadi.Function`` ``gravity_<support>``, cached. Input ``q`` (rad), shape (12,). Output
            ``B`` (N m), shape (12,).

    Raises:
        ModelError: ``robot`` is not a model with masses.
        UnknownNameError: ``support`` or ``method`` is not a valid name.
        InputError: ``g`` is not a valid gravity.
    """
    _check(robot, support, method)
    q, _, _, _, _, _, B = _terms(robot, support, method, _gravity(g))
    return ca.Function(_name("gravity", support, method), [q], [B], ["q"], ["B"], _OPTS)


def cholesky_solve(A: ca.SX, b: ca.SX) -> ca.SX:
    """Solve ``A x = b`` for a symmetric positive definite ``A`` by a symbolic Cholesky factorisation.

    Stable without pivoting for SPD matrices, unlike a symbolic QR.

    Args:
        A: Symmetric positive definite matrix (SX), shape (n, n); only its lower triangle is read.
        b: Right-hand side (SX), shape (n,).

    Returns:
        x (SX), shape (n,).
    """
    n = A.shape[0]
    L = [[ca.SX(0)] * n for _ in range(n)]
    for j in range(n):
        d = A[j, j] - sum((L[j][k] * L[j][k] for k in range(j)), ca.SX(0))
        L[j][j] = ca.sqrt(d)
        for i in range(j + 1, n):
            L[i][j] = (A[i, j] - sum((L[i][k] * L[j][k] for k in range(j)), ca.SX(0))) / L[j][j]
    y = []
    for i in range(n):
        y.append((b[i] - sum((L[i][k] * y[k] for k in range(i)), ca.SX(0))) / L[i][i])
    x: list[ca.SX] = [ca.SX(0)] * n
    for i in range(n - 1, -1, -1):
        x[i] = (y[i] - sum((L[k][i] * x[k] for k in range(i + 1, n)), ca.SX(0))) / L[i][i]
    return ca.vertcat(*x)


@cache
def forward(robot: Robot, support: str | None = "r_sole", g: Gravity = G, armature: float = 0.0) -> ca.Function:
    """Forward dynamics, Eq. 26: the joint accelerations that torques produce.

    Solves ``(M + armature I) qdd = tau - C qd - B`` by a Cholesky factorisation (a linear
    solve, never an explicit inverse). M holds the model's own ``robot.armature``; ``armature``
    adds a further inertia to every joint (e.g. to regularise massless joints).

    Args:
        robot: The model; it must have masses.
        support: ``"r_sole"``, ``"l_sole"`` or ``None`` (the torso fixed), as for :func:`inverse`.
        g: Gravity: a magnitude (m/s^2) along the support frame's -z, or a tuple of 3 numbers, the
            gravity vector in the support frame.
        armature: A further inertia (kg m^2, >= 0) added to every joint's diagonal of M.

    Returns:
        ``casadi.Function`` ``forward_dynamics_<support>``, cached. Inputs ``q`` (rad), ``qd``
            (rad/s), ``tau`` (N m), shape (12,) each. Output ``qdd`` (rad/s^2), shape (12,).

    Raises:
        ModelError: ``robot`` is not a model with masses, or some joint moves no inertia in this
            support (the paper's model carries no mass beyond its ankles, so its swing foot's
            joints are massless): M is singular; pass ``armature``.
        UnknownNameError: ``support`` is not one of :data:`SUPPORTS`.
        InputError: ``armature`` is negative or not finite, or ``g`` is not a valid gravity.
    """
    _check(robot, support)
    positive(armature, "armature", allow_zero=True)
    q, qd, _, _, M, Cqd, _ = _terms(robot, support, "rnea", G)
    B = _terms(robot, support, "rnea", _gravity(g))[6]
    diag = np.diag(np.array(ca.Function("M", [q], [M])(np.full(12, 0.3)))) + armature
    if np.any(diag <= 1e-12):
        dead = [JOINT_NAMES[i] for i in np.flatnonzero(diag <= 1e-12)]
        raise ModelError(
            f"forward dynamics of {robot.name} with support {support}: joints {dead} move no inertia, so the mass "
            "matrix is singular; pass armature= (kg m^2) or use a model with masses there"
        )
    tau = ca.SX.sym("tau", 12)
    qdd = cholesky_solve(M + armature * ca.SX.eye(12), tau - Cqd - B)
    return ca.Function(
        _name("forward_dynamics", support, "rnea"), [q, qd, tau], [qdd], ["q", "qd", "tau"], ["qdd"], _OPTS
    )


@cache
def jacobian(robot: Robot, support: str | None = "r_sole") -> ca.Function:
    """The Jacobian J_LJ of Eq. 24: the state vector r_s of Eq. 18 differentiated by q.

    ``r_s = (x1, y1, z1, ..., x_n, y_n, z_n, q)``: the CoMs of the n bodies with mass (or inertia),
    in the tree's link order, then the 12 joint angles.

    Args:
        robot: The model; it must have masses.
        support: ``"r_sole"``, ``"l_sole"`` or ``None`` (the torso fixed), as for :func:`inverse`.

    Returns:
        ``casadi.Function`` ``jacobian_<support>``, cached. Input ``q`` (rad), shape (12,).
            Outputs ``J``, shape (3 n + 12, 12) (m/rad above the identity; the paper's 27 x 12 for its
            5 masses), and ``r`` (m), shape (3 n,): the CoM positions in the support frame.

    Raises:
        ModelError: ``robot`` is not a model with masses.
        UnknownNameError: ``support`` is not one of :data:`SUPPORTS`.
    """
    _check(robot, support)
    q = ca.SX.sym("q", 12)
    r = ca.vertcat(*[c for _, c, _, _ in bodies(robot.tree(_root(support)), q)])
    J = ca.vertcat(ca.jacobian(r, q), ca.SX.eye(12))
    return ca.Function(_name("jacobian", support, "rnea"), [q], [J, r], ["q"], ["J", "r"], _OPTS)


@cache
def com(robot: Robot, support: str | None = "r_sole") -> ca.Function:
    """The centre of mass of all bodies (the links'; the rotors are not separate bodies).

    Args:
        robot: The model; it must have masses.
        support: ``"r_sole"``, ``"l_sole"`` or ``None`` (the torso fixed), as for :func:`inverse`.

    Returns:
        ``casadi.Function`` ``com_<support>``, cached. Input ``q`` (rad), shape (12,). Output
            ``com`` (m), shape (3,), in the support frame.

    Raises:
        ModelError: ``robot`` is not a model with masses.
        UnknownNameError: ``support`` is not one of :data:`SUPPORTS`.
    """
    _check(robot, support)
    q = ca.SX.sym("q", 12)
    b = bodies(robot.tree(_root(support)), q)
    c = sum((m * p for m, p, _, _ in b), ca.SX.zeros(3)) / robot.total_mass
    return ca.Function(_name("com", support, "rnea"), [q], [c], ["q"], ["com"], _OPTS)


@cache
def zmp(robot: Robot, support: str = "r_sole", g: Gravity = G) -> ca.Function:
    """The zero-moment point from the whole-body motion.

    The ground must supply the wrench (f, n) that the recursion leaves at the support sole's
    origin; the ZMP is the point of the ground plane z = 0 about which its horizontal moment
    vanishes: ``x = -n_y / f_z``, ``y = n_x / f_z``. It needs no force distribution, so it is the
    same in double support. The rotors' reaction torques are internal to their link pairs.

    Args:
        robot: The model; it must have masses.
        support: ``"r_sole"`` or ``"l_sole"``: the sole whose frame is the world (z up).
        g: Gravity, not 0: a magnitude (m/s^2) along the sole's -z, or a tuple of 3 numbers, the
            gravity vector in the sole frame (the ZMP is then on the inclined ground plane z = 0).

    Returns:
        ``casadi.Function`` ``zmp_<support>``, cached. Inputs ``q`` (rad), ``qd`` (rad/s),
            ``qdd`` (rad/s^2), shape (12,) each. Outputs ``zmp`` (m), shape (2,): x and y in the
            support sole's frame; ``fz`` (N): the ground reaction along the sole's z, normal to the
            ground (the motion lifts off where it is <= 0).

    Raises:
        ModelError: ``robot`` is not a model with masses.
        UnknownNameError: ``support`` is not a sole.
        InputError: ``g`` is 0 or not a valid gravity.
    """
    _check(robot, support)
    if support is None:
        choice(support, "support", ("r_sole", "l_sole"))
    q, qd, qdd = _syms()
    _, f, n = rnea(robot.tree(support), q, qd, qdd, _gravity(g, allow_zero=False))
    p = ca.vertcat(-n[1] / f[2], n[0] / f[2])
    return ca.Function(_name("zmp", support, "rnea"), [q, qd, qdd], [p, f[2]], ["q", "qd", "qdd"], ["zmp", "fz"], _OPTS)


@cache
def energy(robot: Robot, support: str | None = "r_sole", g: Gravity = G) -> ca.Function:
    """The kinetic and potential energy of Eq. 19.

    The links' kinetic energy (translation and rotation) plus the rotors' ``0.5 armature qd^2``;
    the potential energy ``sum m g . c`` of the CoMs c is measured from the support frame's origin.

    Args:
        robot: The model; it must have masses.
        support: ``"r_sole"``, ``"l_sole"`` or ``None`` (the torso fixed), as for :func:`inverse`.
        g: Gravity: a magnitude (m/s^2) along the support frame's -z, or a tuple of 3 numbers, the
            gravity vector in the support frame.

    Returns:
        ``casadi.Function`` ``energy_<support>``, cached. Inputs ``q`` (rad), ``qd`` (rad/s), shape
            (12,) each. Outputs ``T`` and ``V`` (J), scalars.

    Raises:
        ModelError: ``robot`` is not a model with masses.
        UnknownNameError: ``support`` is not one of :data:`SUPPORTS`.
        InputError: ``g`` is not a valid gravity.
    """
    _check(robot, support)
    q, qd = ca.SX.sym("q", 12), ca.SX.sym("qd", 12)
    T, V = lagrange.energies(robot, support, q, qd, _gravity(g))
    return ca.Function(_name("energy", support, "rnea"), [q, qd], [T, V], ["q", "qd"], ["T", "V"], _OPTS)


def _other(support: str, frame: str, robot: Robot) -> None:
    choice(support, "support", ("r_sole", "l_sole"))
    choice(frame, "frame", (*robot.frame_names, "torso"))


@cache
def contact_jacobian(robot: Robot, support: str = "r_sole", frame: str = "l_sole") -> ca.Function:
    """The Jacobian of a frame's spatial velocity in the support frame (a second contact).

    Pinocchio's LOCAL_WORLD_ALIGNED frame Jacobian: the frame origin's linear velocity, then the
    angular velocity, both in the support sole's axes.

    Args:
        robot: The model; it must have masses.
        support: ``"r_sole"`` or ``"l_sole"``: the sole fixed to the ground.
        frame: Any frame of the model (the other sole by default), a joint's name or ``"torso"``.

    Returns:
        ``casadi.Function`` ``contact_jacobian_<frame>_<support>``, cached. Input ``q`` (rad),
            shape (12,). Output ``J``, shape (6, 12): m/s and rad/s per rad/s.

    Raises:
        ModelError: ``robot`` is not a model with masses.
        UnknownNameError: ``support`` is not a sole, or ``frame`` not a frame of the model.
    """
    _check(robot, support)
    _other(support, frame, robot)
    q = ca.SX.sym("q", 12)
    J = frame_jacobian(robot.tree(support), frame, q)
    return ca.Function(f"contact_jacobian_{frame}_{support}", [q], [J], ["q"], ["J"], _OPTS)


@cache
def contact_wrench(robot: Robot, support: str = "r_sole", g: Gravity = G) -> ca.Function:
    """The wrench the ground must supply to the whole body, at the support sole.

    Its single-support reaction, or the sum over both soles in double support (what the recursion
    leaves at its root).

    Args:
        robot: The model; it must have masses.
        support: ``"r_sole"`` or ``"l_sole"``: the sole whose frame is the world.
        g: Gravity: a magnitude (m/s^2) along the sole's -z, or a tuple of 3 numbers, the gravity
            vector in the sole frame.

    Returns:
        ``casadi.Function`` ``contact_wrench_<support>``, cached. Inputs ``q`` (rad), ``qd``
            (rad/s), ``qdd`` (rad/s^2), shape (12,) each. Outputs ``f`` (N), shape (3,), and ``n``
            (N m), shape (3,), about the support sole's origin, both in the support frame.

    Raises:
        ModelError: ``robot`` is not a model with masses.
        UnknownNameError: ``support`` is not a sole.
        InputError: ``g`` is not a valid gravity.
    """
    _check(robot, support)
    choice(support, "support", ("r_sole", "l_sole"))
    q, qd, qdd = _syms()
    _, f, n = rnea(robot.tree(support), q, qd, qdd, _gravity(g))
    return ca.Function(
        _name("contact_wrench", support, "rnea"), [q, qd, qdd], [f, n], ["q", "qd", "qdd"], ["f", "n"], _OPTS
    )


@cache
def inverse_with_contact(robot: Robot, support: str = "r_sole", frame: str = "l_sole", g: Gravity = G) -> ca.Function:
    """Inverse dynamics of the closed chain of double support (the paper's future work (b)).

    The support sole is fixed and the ground exerts a wrench ``w`` on ``frame``: by virtual work
    ``tau = tau_support - J^T w``, J the :func:`contact_jacobian` of ``frame``. The motion must
    keep ``frame`` fixed too (both soles on the ground) for it to be the robot's.

    Args:
        robot: The model; it must have masses.
        support: ``"r_sole"`` or ``"l_sole"``: the sole fixed to the ground, the world frame.
        frame: The frame the ground pushes on (the other sole by default).
        g: Gravity: a magnitude (m/s^2) along the sole's -z, or a tuple of 3 numbers, the gravity
            vector in the sole frame.

    Returns:
        ``casadi.Function`` ``inverse_dynamics_<support>_contact_<frame>``, cached. Inputs ``q``
            (rad), ``qd`` (rad/s), ``qdd`` (rad/s^2), shape (12,) each, and ``w``, shape (6,): the
            force (N), then the moment about ``frame``'s origin (N m), in the support frame. Output
            ``tau`` (N m), shape (12,).

    Raises:
        ModelError: ``robot`` is not a model with masses.
        UnknownNameError: ``support`` is not a sole, or ``frame`` not a frame of the model.
        InputError: ``g`` is not a valid gravity.
    """
    fid = inverse(robot, support, "rnea", g)
    _other(support, frame, robot)
    q, qd, qdd, w = (ca.SX.sym(n, k) for n, k in (("q", 12), ("qd", 12), ("qdd", 12), ("w", 6)))
    J = frame_jacobian(robot.tree(support), frame, q)
    tau = fid(q, qd, qdd) - J.T @ w
    name = f"inverse_dynamics_{support}_contact_{frame}"
    return ca.Function(name, [q, qd, qdd, w], [tau], ["q", "qd", "qdd", "w"], ["tau"], _OPTS)


__all__ = [
    "G",
    "METHODS",
    "SUPPORTS",
    "bias",
    "com",
    "contact_jacobian",
    "contact_wrench",
    "energy",
    "forward",
    "gravity",
    "inverse",
    "inverse_derivatives",
    "inverse_with_contact",
    "jacobian",
    "mass_matrix",
    "zmp",
]
