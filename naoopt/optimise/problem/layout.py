"""The NLP's structure and its numbers: what one solver serves, and what a problem fills in.

A :class:`Layout` holds the sparsity patterns, sample counts and variables a solver is built for;
:func:`data` turns a problem's numbers into that solver's parameter vector, and :func:`graph`
builds the NLP's objective and rows on a layout (the documentation's optimisation page).
"""

from __future__ import annotations

import hashlib
from collections import OrderedDict
from collections.abc import Callable
from dataclasses import dataclass
from functools import cached_property
from typing import TypeVar

import casadi as ca
import numpy as np
import scipy.sparse as sps

from ...errors import InputError
from ..kernel.symbolic import DIRS, N_A, N_L
from .samples import N_Y, Y

T = TypeVar("T")


def _csc(M: object) -> sps.csc_matrix:
    """``M`` (numpy, scipy or CasADi DM) as a scipy CSC matrix of its nonzero entries, sorted."""
    if isinstance(M, ca.DM):
        sp = M.sparsity()
        M = sps.csc_matrix((np.array(M.nonzeros()), np.array(sp.row()), np.array(sp.colind())), shape=M.shape)
    C = sps.csc_matrix(M)
    C.eliminate_zeros()
    C.sort_indices()
    return C


def _pattern(M: object) -> ca.Sparsity:
    C = _csc(M)
    return ca.Sparsity(C.shape[0], C.shape[1], C.indptr.astype(np.int64).tolist(), C.indices.astype(np.int64).tolist())


def _linear(sp: ca.Sparsity) -> np.ndarray:
    """The column-major linear index of each nonzero of ``sp`` (increasing)."""
    col = np.repeat(np.arange(sp.size2()), np.diff(np.array(sp.colind())))
    return col * sp.size1() + np.array(sp.row(), dtype=np.int64)


@dataclass(frozen=True)
class Layout:
    """The structure of an NLP; built by :func:`layout`.

    At every sample i of step s, ``l_i = B_i x + c_i``, ``y_i = kernel_s(l_i, a)``,
    ``g_i = S_i y_i - o_i`` and ``f = dt sum_i y_i[cost]``, plus the linear path rows ``A x + cA``.
    The layout is the patterns of B, S and A, the sample counts and the number of variables: a
    solver built for it takes every problem with that layout, its numbers passed as the NLP's
    parameter vector (:func:`data`).

    Attributes:
        n_x: The variables.
        samples: The samples of step 0 and of step 1.
        basis: The patterns of each step's B (:data:`~naoopt.optimise.kernel.N_L` samples x n_x:
            :meth:`~naoopt.optimise.problem.builder.Builder.kernel_basis`).
        rows: The patterns of each step's S for the rows held (rows x :data:`N_Y` samples).
        path: The pattern of the path rows' A for the rows held (rows x n_x).
        keep: The rows of the whole problem this NLP holds (indices into step 0's, step 1's and
            the path's rows in turn: :meth:`~naoopt.optimise.problem.builder.Builder.bounds`; the
            working set).
    """

    n_x: int
    samples: tuple[int, int]
    basis: tuple[ca.Sparsity, ca.Sparsity]
    rows: tuple[ca.Sparsity, ca.Sparsity]
    path: ca.Sparsity
    keep: tuple[int, ...]

    @property
    def sizes(self) -> list[tuple[str, int]]:
        """The parameter vector's parts: (name, size), in order (``B0``, ``c0``, ``S0``, ``o0``, the
        same of step 1, ``a``, ``A``, ``cA``, ``dt``; B, S and A by their nonzeros)."""
        out: list[tuple[str, int]] = []
        for s in (0, 1):
            n = self.samples[s]
            out += [(f"B{s}", self.basis[s].nnz()), (f"c{s}", N_L * n), (f"S{s}", self.rows[s].nnz())]
            out += [(f"o{s}", self.rows[s].size1())]
        return [*out, ("a", N_A), ("A", self.path.nnz()), ("cA", self.path.size1()), ("dt", 1)]

    @property
    def n_p(self) -> int:
        """Entries of the parameter vector."""
        return sum(n for _, n in self.sizes)

    @cached_property
    def offsets(self) -> dict[str, int]:
        """Where each part of the parameter vector starts."""
        starts = np.cumsum([0, *(n for _, n in self.sizes)])
        return {name: int(k) for (name, _), k in zip(self.sizes, starts)}

    def key(self) -> tuple[object, ...]:
        """A hashable identity: two problems with equal keys share a solver (computed once).

        Returns:
            (n_x, samples, rows held, a SHA-256 of the rows held and of the patterns).
        """
        return self._key

    @cached_property
    def _key(self) -> tuple[object, ...]:
        h = hashlib.sha256(np.asarray(self.keep, dtype=np.int64).tobytes())
        for p in (*self.basis, *self.rows, self.path):
            h.update(repr(p.shape).encode())
            h.update(np.asarray(p.row(), dtype=np.int64).tobytes())
            h.update(np.asarray(p.colind(), dtype=np.int64).tobytes())
        return (self.n_x, self.samples, len(self.keep), h.hexdigest())

    def split(self, P: ca.MX | ca.DM) -> dict[str, ca.MX | ca.DM]:
        """The parameter vector's parts by name.

        Args:
            P: The parameter vector (``casadi.MX`` or ``casadi.DM``, :attr:`n_p` entries).

        Returns:
            The parts of :attr:`sizes` by name: ``B0``, ``B1``, ``S0``, ``S1`` and ``A`` as sparse
                matrices with the layout's patterns, the others as column vectors.
        """
        parts = {name: P[self.offsets[name] : self.offsets[name] + n] for name, n in self.sizes}
        for s in (0, 1):
            parts[f"B{s}"] = _with(self.basis[s], parts[f"B{s}"])
            parts[f"S{s}"] = _with(self.rows[s], parts[f"S{s}"])
        parts["A"] = _with(self.path, parts["A"])
        return parts


class Built:
    """What is built once per key (a layout's solver, its row check, its SQP step) and kept for
    the process: the last ``size`` used.

    Args:
        size: How many items are kept (the least recently used is dropped beyond it).
    """

    def __init__(self, size: int = 16) -> None:
        self.size, self._items = size, OrderedDict()  # type: ignore[var-annotated]

    def get(self, key: tuple[object, ...], build: Callable[[], T]) -> T:
        """The item of a key, built the first time.

        Args:
            key: The item's key (hashable).
            build: Builds the item (called without arguments, only when the key is new).

        Returns:
            The item.
        """
        if key in self._items:
            self._items.move_to_end(key)
        else:
            self._items[key] = build()
            while len(self._items) > self.size:
                self._items.popitem(last=False)
        return self._items[key]


def _with(sp: ca.Sparsity, nz: ca.MX | ca.DM) -> ca.MX | ca.DM:
    if isinstance(nz, ca.MX):
        return ca.MX(sp, nz) if sp.nnz() else ca.MX(sp.size1(), sp.size2())
    return ca.DM(sp, np.array(nz).ravel()) if sp.nnz() else ca.DM(sp.size1(), sp.size2())


def blocks(builder: object, keep: np.ndarray | None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Row indices of the whole problem split into step 0's, step 1's and the path's own.

    Args:
        builder: The problem's :class:`~naoopt.optimise.problem.builder.Builder`.
        keep: Indices into all its rows (:meth:`~naoopt.optimise.problem.builder.Builder.bounds`);
            None: all.

    Returns:
        Three integer arrays: the indices among step 0's rows, step 1's rows and the path rows.
    """
    b = builder
    n0, n1 = (b.rows(s).S.shape[0] for s in (0, 1))  # type: ignore[attr-defined]
    n2 = b.path_rows[0].shape[0]  # type: ignore[attr-defined]
    k = np.arange(n0 + n1 + n2) if keep is None else np.asarray(keep, dtype=int)
    return k[k < n0], k[(k >= n0) & (k < n0 + n1)] - n0, k[k >= n0 + n1] - n0 - n1


def layout(builder: object, keep: np.ndarray | None = None) -> Layout:
    """The layout of a problem's NLP holding some of its rows.

    Args:
        builder: The problem's :class:`~naoopt.optimise.problem.builder.Builder`.
        keep: The rows held, indices into all its rows (default: all).

    Returns:
        The :class:`Layout`.
    """
    b = builder
    k0, k1, k2 = blocks(b, keep)
    basis = tuple(_pattern(b.kernel_basis(s)[0]) for s in (0, 1))  # type: ignore[attr-defined]
    rows = tuple(_pattern(b.rows(s).S[k]) for s, k in ((0, k0), (1, k1)))  # type: ignore[attr-defined]
    samples = tuple(len(b.step_times(s)) for s in (0, 1))  # type: ignore[attr-defined]
    path = _pattern(b.path_rows[0][k2])  # type: ignore[attr-defined]
    n0 = b.rows(0).S.shape[0]  # type: ignore[attr-defined]
    kept = tuple(int(i) for i in np.concatenate([k0, k1 + n0, k2 + n0 + b.rows(1).S.shape[0]]))  # type: ignore[attr-defined]
    return Layout(b.n_params, samples, basis, rows, path, kept)  # type: ignore[arg-type,attr-defined]


_INDICES = Built(64)  # a pattern's linear indices, (row, column) pairs and CSC arrays, by its hash


def _indices(sp: ca.Sparsity) -> tuple[ca.Sparsity, np.ndarray, tuple[np.ndarray, np.ndarray], tuple[np.ndarray, ...]]:
    lin = _linear(sp)
    pattern = (np.array(sp.colind(), dtype=np.int64), np.array(sp.row(), dtype=np.int64))
    return sp, lin, (lin % sp.size1(), lin // sp.size1()), pattern


def _nonzeros(sp: ca.Sparsity, M: object, what: str) -> np.ndarray:
    """The entries of ``M`` at the nonzeros of ``sp`` (raises where ``M`` has others)."""
    cached = _INDICES.get((sp.hash(), sp.shape, sp.nnz()), lambda: _indices(sp))
    if cached[0] is not sp and cached[0] != sp:  # another pattern of the same hash
        cached = _indices(sp)
    lin = cached[1]
    if isinstance(M, np.ndarray):  # dense: pick the pattern's entries, count the others
        if M.shape != sp.shape:
            raise InputError(what, f"a {sp.size1()} x {sp.size2()} matrix (the solver's layout)", f"{M.shape}")
        out = M[cached[2]]
        if np.count_nonzero(M) != np.count_nonzero(out):
            raise InputError(
                what, "nonzeros within the solver's pattern (the layout changed: build a new solver)", "more"
            )
        return out
    C = _csc(M)
    if C.shape != sp.shape:
        raise InputError(what, f"a {sp.size1()} x {sp.size2()} matrix (the solver's layout)", f"{C.shape}")
    colind, row = cached[3]
    if np.array_equal(C.indptr, colind) and np.array_equal(C.indices, row):  # the same pattern
        return C.data.copy()
    col = np.repeat(np.arange(C.shape[1]), np.diff(C.indptr))
    mine = col * C.shape[0] + C.indices
    pos = np.searchsorted(lin, mine)
    if mine.size and (pos.max() >= lin.size or np.any(lin[np.minimum(pos, lin.size - 1)] != mine)):
        raise InputError(what, "nonzeros within the solver's pattern (the layout changed: build a new solver)", "more")
    out = np.zeros(lin.size)
    out[pos] = C.data
    return out


def data(builder: object, lay: Layout) -> np.ndarray:
    """A problem's numbers as the parameter vector of a layout's solver.

    Args:
        builder: The problem's :class:`~naoopt.optimise.problem.builder.Builder`.
        lay: The layout (its rows held are taken from the problem's).

    Returns:
        The parameter vector, shape (``lay.n_p``,), in the order of :attr:`Layout.sizes`.

    Raises:
        InputError: The numbers do not fit the layout: another number of variables, a matrix of
            another shape, or nonzeros outside its patterns (the layout changed: build a new solver).
    """
    b = builder
    if b.n_params != lay.n_x:  # type: ignore[attr-defined]
        raise InputError("problem", f"{lay.n_x} variables (the solver's layout)", str(b.n_params))  # type: ignore[attr-defined]
    parts = []
    k0, k1, k2 = blocks(b, np.array(lay.keep, dtype=int))
    for s, k in ((0, k0), (1, k1)):
        B, c = b.kernel_basis(s)  # type: ignore[attr-defined]
        R = b.rows(s)  # type: ignore[attr-defined]
        parts += [_nonzeros(lay.basis[s], B, f"basis of step {s}"), c]
        S = R.S if len(k) == R.S.shape[0] else R.S[k]  # all rows: no copy
        parts += [_nonzeros(lay.rows[s], S, f"constraint rows of step {s}"), R.offset[k]]
    A, c = b.path_rows[:2]  # type: ignore[attr-defined]
    parts += [b.kernel_constants(), _nonzeros(lay.path, A[k2], "path rows"), c[k2], [b.dt]]  # type: ignore[attr-defined]
    return np.concatenate([np.asarray(p, dtype=float).ravel() for p in parts])


def _within(sp: ca.Sparsity, full: ca.Sparsity, rows: np.ndarray) -> np.ndarray | None:
    """For each nonzero of ``sp`` (the rows ``rows`` of ``full``'s matrix), its place among
    ``full``'s nonzeros (-1: none there); None where ``full`` has a nonzero in those rows that
    ``sp`` has not (its numbers would be lost)."""
    n_sp, n_full = sp.size1(), full.size1()
    if n_sp != rows.size or sp.size2() != full.size2():
        return None
    lin = _linear(sp)
    mine = rows[lin % n_sp] + (lin // n_sp) * n_full  # sp's nonzeros as full's linear indices
    theirs = _linear(full)
    pos = np.searchsorted(theirs, mine)
    found = (pos < theirs.size) & (theirs[np.minimum(pos, theirs.size - 1)] == mine)
    inside = np.isin(theirs % n_full, rows)
    if np.count_nonzero(found) != np.count_nonzero(inside):
        return None
    return np.where(found, pos, -1)


_SUBSETS = Built(64)


def subset(full: Layout, lay: Layout) -> np.ndarray | None:
    """Where a working set's numbers are in the whole problem's: a gather, computed once per pair.

    Args:
        full: A layout holding every row.
        lay: A layout of the same problem holding some rows.

    Returns:
        ``idx`` (read-only integers, ``lay.n_p``) with ``data(b, lay) == where(idx >= 0,
            data(b, full)[idx], 0)`` for every builder ``b`` whose numbers fit ``full``; None where
            ``lay`` is not a part of ``full`` (other samples, variables or patterns).
    """
    return _SUBSETS.get((full.key(), lay.key()), lambda: _subset(full, lay))


def _subset(full: Layout, lay: Layout) -> np.ndarray | None:
    n = [full.rows[0].size1(), full.rows[1].size1(), full.path.size1()]
    if lay.n_x != full.n_x or lay.samples != full.samples or len(full.keep) != sum(n):
        return None
    keep = np.asarray(lay.keep, dtype=np.int64)
    starts = np.cumsum([0, *n])
    kept = [keep[(keep >= starts[i]) & (keep < starts[i + 1])] - starts[i] for i in range(3)]
    of, ol = full.offsets, lay.offsets
    idx = np.full(lay.n_p, -1, dtype=np.int64)

    def same(name: str, at: np.ndarray) -> None:  # lay's part ``name`` is full's at ``at``
        idx[ol[name] : ol[name] + at.size] = of[name] + at

    def within(name: str, sp: ca.Sparsity, whole: ca.Sparsity, rows: np.ndarray) -> bool:
        at = _within(sp, whole, rows)
        if at is not None:
            idx[ol[name] : ol[name] + at.size] = np.where(at >= 0, of[name] + at, -1)
        return at is not None

    for s in (0, 1):
        if not (within(f"B{s}", lay.basis[s], full.basis[s], np.arange(full.basis[s].size1()))
                and within(f"S{s}", lay.rows[s], full.rows[s], kept[s])):  # fmt: skip
            return None
        same(f"c{s}", np.arange(N_L * lay.samples[s]))
        same(f"o{s}", kept[s])
    if not within("A", lay.path, full.path, kept[2]):
        return None
    same("a", np.arange(N_A))
    same("cA", kept[2])
    same("dt", np.arange(1))
    idx.flags.writeable = False  # kept for the pair of layouts
    return idx


def local_states(lay: Layout, parts: dict, x: ca.MX, step: int) -> ca.MX:
    """The local states of every sample of a step, as expressions of the variables.

    Args:
        lay: The layout.
        parts: The parameter vector's parts (:meth:`Layout.split`).
        x: The variables (``casadi.MX``, ``lay.n_x``).
        step: 0 or 1.

    Returns:
        ``B x + c`` as a matrix of :data:`~naoopt.optimise.kernel.N_L` x the step's samples.
    """
    return ca.reshape(ca.mtimes(parts[f"B{step}"], x) + parts[f"c{step}"], N_L, lay.samples[step])


def directions(lay: Layout, parts: dict, step: int) -> ca.MX:
    """The rows of a step's B against which the kernel's Jacobian is taken.

    Args:
        lay: The layout.
        parts: The parameter vector's parts (:meth:`Layout.split`).
        step: 0 or 1.

    Returns:
        B's rows of the entries :data:`~naoopt.optimise.kernel.DIRS` of each sample's local state,
            sample by sample (:data:`~naoopt.optimise.kernel.N_D` samples x ``lay.n_x``).
    """
    n = lay.samples[step]
    idx = [N_L * i + d for i in range(n) for d in DIRS]
    return parts[f"B{step}"][idx, :]


def graph(lay: Layout, sample: tuple[ca.Function, ca.Function], x: ca.MX, P: ca.MX | ca.DM) -> tuple[ca.MX, ca.MX]:
    """The NLP's objective and constraint rows on a layout, as expressions.

    Args:
        lay: The layout.
        sample: The per-sample function of each step (the kernel's ``nlp_y0``, ``nlp_y1``:
            compiled or CasADi's), mapped over the step's samples.
        x: The variables (``casadi.MX``, ``lay.n_x``).
        P: The parameter vector (``casadi.MX`` for a solver's parameter, or ``casadi.DM`` numbers).

    Returns:
        ``(f, g)``: the cost ``dt sum_i y_i[cost]`` and the rows held (step 0's, step 1's, the path's).
    """
    parts = lay.split(P)
    f, g = 0, []
    for s in (0, 1):
        n = lay.samples[s]
        L = local_states(lay, parts, x, s)
        y = sample[s].map(n)(L, ca.repmat(parts["a"], 1, n))
        f = f + parts["dt"] * ca.sum2(y[Y["cost"], :])
        g.append(ca.mtimes(parts[f"S{s}"], ca.reshape(y, N_Y * n, 1)) - parts[f"o{s}"])
    g.append(ca.mtimes(parts["A"], x) + parts["cA"])
    return f, ca.vertcat(*g)
