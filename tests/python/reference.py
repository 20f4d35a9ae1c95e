"""A pure-numpy reference of the closed-form wrench-feasibility evaluation (navigation-manifold.md §1-3).

Written from the spec, independently of the C++ (which uses E⁻¹ and J⁻¹ E⁻¹ J⁻ᵀ): here the shape E is moved
to the base frame (Eq. 21) and ``v_ii = sqrt((B⁻¹)_ii)`` of ``B = Jᵀ E J`` is read off the inverse of
``Lᵀ J`` (``E = L Lᵀ``), all vectorised over N poses with batched ``np.linalg`` calls. The tests check
:func:`cablenav.evaluate` against it (a test oracle: it lives in tests/python, not in the package) and
``benchmarks/bench_evaluate.py`` times it beside the C++ loop. It
allocates and is slower; use :func:`cablenav.evaluate` for real work.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Optional

import numpy as np

__all__ = ["ModelArrays", "ReferenceEvaluation", "rotation", "evaluate"]


@dataclass(frozen=True)
class ModelArrays:
    """The numbers of a hexapod model (lengths in one unit, forces N, moments N·length)."""

    base_anchors: np.ndarray  # (6, 3) a_i in F1
    platform_anchors: np.ndarray  # (6, 3) b_i in F2
    length_limits: np.ndarray  # (6, 2) (lo, hi)
    tension_limits: np.ndarray  # (6, 2) (lo, hi)
    load_wrench: np.ndarray  # (6,) centre in F3 (parallel to F1 at the platform point g)
    load_shape: np.ndarray  # (6, 6) E in F3
    load_point: np.ndarray  # (3,) g in F2
    orientation: str = "tilt-torsion"
    contact_wrench: Optional[np.ndarray] = None  # (6,) in F1
    contact_shape: Optional[np.ndarray] = None  # (6, 6) in F1

    @classmethod
    def of(cls, m) -> ModelArrays:
        """From anything with the attributes of a :class:`cablenav.HexapodModel` (a Problem works too)."""
        if isinstance(m, ModelArrays):
            return m
        return cls(
            base_anchors=np.array(m.base_anchors, dtype=float),
            platform_anchors=np.array(m.platform_anchors, dtype=float),
            length_limits=np.array(m.length_limits, dtype=float),
            tension_limits=np.array(m.tension_limits, dtype=float),
            load_wrench=np.array(m.load_wrench, dtype=float),
            load_shape=np.array(m.load_shape, dtype=float),
            load_point=np.array(m.load_point, dtype=float),
            orientation=m.orientation,
            contact_wrench=None if m.contact_wrench is None else np.array(m.contact_wrench, dtype=float),
            contact_shape=None if m.contact_shape is None else np.array(m.contact_shape, dtype=float),
        )


@dataclass(frozen=True)
class ReferenceEvaluation:
    """Same fields as :class:`cablenav.Evaluation`, plus J, v and the singular flag."""

    lengths: np.ndarray  # (N, 6)
    f0: np.ndarray  # (N, 6)
    v: np.ndarray  # (N, 6)
    fmin: np.ndarray  # (N, 6)
    fmax: np.ndarray  # (N, 6)
    margins: np.ndarray  # (N, 24)
    min_margin: np.ndarray  # (N,)
    feasible: np.ndarray  # (N,) bool
    det_j: np.ndarray  # (N,)
    J: np.ndarray  # (N, 6, 6)
    singular: np.ndarray  # (N,) bool: J could not be inverted


def _rz(a: np.ndarray) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    z, o = np.zeros_like(a), np.ones_like(a)
    return np.stack([np.stack([c, -s, z], -1), np.stack([s, c, z], -1), np.stack([z, z, o], -1)], -2)


def _ry(a: np.ndarray) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    z, o = np.zeros_like(a), np.ones_like(a)
    return np.stack([np.stack([c, z, s], -1), np.stack([z, o, z], -1), np.stack([-s, z, c], -1)], -2)


def rotation(phi, theta, sigma, orientation: str = "tilt-torsion") -> np.ndarray:
    """base_R_platform, (..., 3, 3): tilt-and-torsion Rz(φ) Ry(θ) Rz(σ − φ), or ZYZ Rz(φ) Ry(θ) Rz(σ)."""
    phi, theta, sigma = (np.asarray(x, dtype=float) for x in (phi, theta, sigma))
    if orientation == "tilt-torsion":
        last = sigma - phi
    elif orientation == "zyz":
        last = sigma
    else:
        raise ValueError(f"orientation: expected tilt-torsion or zyz, got {orientation!r}")
    return _rz(phi) @ _ry(theta) @ _rz(last)


def _skew(c: np.ndarray) -> np.ndarray:
    """[c]× for c of shape (N, 3) → (N, 3, 3)."""
    z = np.zeros(c.shape[0])
    x, y, w = c[:, 0], c[:, 1], c[:, 2]
    return np.stack([np.stack([z, -w, y], -1), np.stack([w, z, -x], -1), np.stack([-y, x, z], -1)], -2)


def _batched(fn, *arrays):
    """fn over a batch; on a singular matrix, redo it one pose at a time and mark those poses."""
    n = arrays[0].shape[0]
    try:
        return fn(*arrays), np.zeros(n, dtype=bool)
    except np.linalg.LinAlgError:
        out, bad = [], np.zeros(n, dtype=bool)
        for k in range(n):
            try:
                out.append(fn(*(a[k : k + 1] for a in arrays))[0])
            except np.linalg.LinAlgError:
                bad[k] = True
                out.append(None)
        shape = next(o.shape for o in out if o is not None) if not bad.all() else None
        res = np.full((n,) + (shape or ()), np.nan)
        for k, o in enumerate(out):
            if o is not None:
                res[k] = o
        return res, bad


def evaluate(model, poses) -> ReferenceEvaluation:
    """Evaluate N poses (N, 6) (or one (6,)) with the formulas of navigation-manifold.md §1-3."""
    m = ModelArrays.of(model)
    q = np.asarray(poses, dtype=float).reshape(-1, 6)
    n = q.shape[0]
    a, b = m.base_anchors, m.platform_anchors

    R = rotation(q[:, 3], q[:, 4], q[:, 5], m.orientation)  # (N, 3, 3)
    p = q[:, :3]
    d = p[:, None, :] + np.einsum("nij,kj->nki", R, b) - a[None, :, :]  # Eq. 1, (N, cable, 3)
    lengths = np.linalg.norm(d, axis=-1)  # Eq. 2
    u = d / lengths[..., None]
    J = np.empty((n, 6, 6))
    J[:, :3, :] = np.swapaxes(u, 1, 2)  # column i: u_i
    J[:, 3:, :] = np.swapaxes(np.cross(a[None, :, :], u), 1, 2)  # column i: a_i × u_i
    det_j = np.linalg.det(J)

    # the wrench set in F1 (Eqs. 20-21): centre [f; m + c × f], shape e31ᵀ E e31 with e31 = [I 0; -[c]× I]
    c = p + R @ m.load_point
    f3, m3 = m.load_wrench[:3], m.load_wrench[3:]
    w0 = np.concatenate([np.broadcast_to(f3, (n, 3)), m3 + np.cross(c, f3)], axis=1)
    e31 = np.broadcast_to(np.eye(6), (n, 6, 6)).copy()
    e31[:, 3:, :3] = -_skew(c)
    E = np.swapaxes(e31, 1, 2) @ m.load_shape @ e31
    if m.contact_wrench is not None:
        # Minkowski bound of weight and contact ellipsoids (Eqs. 22-23): ½ Ew (Ew + Ec)⁻¹ Ec
        w0 = w0 + m.contact_wrench
        E = 0.5 * E @ np.linalg.solve(E + m.contact_shape, np.broadcast_to(m.contact_shape, (n, 6, 6)))

    f0, bad1 = _batched(lambda J_, w_: np.linalg.solve(J_, w_[..., None])[..., 0], J, w0)
    # The tensions fill (f - f0)ᵀ B (f - f0) <= 1 with B = Jᵀ E J; v_ii = sqrt((B⁻¹)_ii). With E = L Lᵀ
    # (Cholesky) and M = Lᵀ J, B = Mᵀ M and B⁻¹ = M⁻¹ M⁻ᵀ, so v_i is the norm of row i of M⁻¹: the same
    # number as inverting B, without squaring the condition number of M.
    L = np.linalg.cholesky(E)
    Minv, bad2 = _batched(np.linalg.inv, np.swapaxes(L, 1, 2) @ J)
    v = np.linalg.norm(Minv, axis=2)
    singular = bad1 | bad2 | ~np.isfinite(f0).all(axis=1) | ~np.isfinite(v).all(axis=1)

    fmin, fmax = f0 - v, f0 + v
    lo_l, hi_l = m.length_limits[:, 0], m.length_limits[:, 1]
    lo_f, hi_f = m.tension_limits[:, 0], m.tension_limits[:, 1]
    margins = np.concatenate([lengths - lo_l, hi_l - lengths, fmin - lo_f, hi_f - fmax], axis=1)
    margins[singular, 12:] = -np.inf
    min_margin = margins.min(axis=1)
    feasible = ~singular & (min_margin > 0)
    return ReferenceEvaluation(lengths, f0, v, fmin, fmax, margins, min_margin, feasible, det_j, J, singular)
