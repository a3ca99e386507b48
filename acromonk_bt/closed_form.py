"""The pinned 2-DOF dynamics in closed form, for loops that cannot afford a Pinocchio call.

Any planar chain of two revolute joints with parallel axes has

    M(q2) = [[a + 2 b cos q2 + 2 c sin q2, d + b cos q2 + c sin q2], [sym, d + k]]
    g(q)  = [e1 sin q1 + e2 cos q1 + g2, g2],  g2 = e3 sin(q1 + q2) + e4 cos(q1 + q2)

(k: the elbow's armature, a rotor's inertia on its diagonal alone, read off the model) and
the Coriolis terms follow from M (Christoffel symbols). The other nine numbers are read off
the support's Pinocchio model once (least squares over sampled configurations, checked to
round-off), so ``f`` and its analytic Jacobian ``linearize`` are a few float operations
and agree with ``PinnedModel`` (ABA and its derivatives) to ~1e-12.
"""

from __future__ import annotations

import math

import numpy as np

from acromonk_bt.model import PinnedModel

_Row = tuple[float, float, float, float]
_FIT_TOLERANCE = 1e-9  # relative: the basis is exact for a planar 2R chain


def _fit(rows: list[list[float]], values: list[float], what: str) -> np.ndarray:
    basis, target = np.array(rows), np.array(values)
    coefficients = np.linalg.lstsq(basis, target, rcond=None)[0]
    error = float(np.max(np.abs(basis @ coefficients - target)))
    if error > _FIT_TOLERANCE * max(1.0, float(np.max(np.abs(target)))):
        raise ValueError(f"{what} is not that of a planar 2R chain (fit error {error:.2e})")
    return coefficients


class ClosedFormPinned:
    """``f(x, u)`` and ``linearize(x, u)`` of ``pinned`` (with its damping) in closed form."""

    def __init__(self, pinned: PinnedModel) -> None:
        self.support = pinned.support
        self._k = float(pinned.model.armature[1])  # the elbow's; 0 in the URDF's robot
        rng = np.random.default_rng(0)
        samples = rng.uniform(-math.pi, math.pi, size=(12, 2))
        m_rows, m_values, g_rows, g_values = [], [], [], []
        for q1, q2 in samples:
            m = pinned.mass_matrix(np.array([q1, q2]))
            c2, s2 = math.cos(q2), math.sin(q2)
            # unknowns (a, b, c, d): M11, M12, M22 less the armature
            m_rows += [[1.0, 2.0 * c2, 2.0 * s2, 0.0], [0.0, c2, s2, 1.0], [0.0, 0.0, 0.0, 1.0]]
            m_values += [m[0, 0], 0.5 * (m[0, 1] + m[1, 0]), m[1, 1] - self._k]
            g = pinned.gravity(np.array([q1, q2]))
            s1, c1, s12, c12 = math.sin(q1), math.cos(q1), math.sin(q1 + q2), math.cos(q1 + q2)
            g_rows += [[s1, c1, s12, c12], [0.0, 0.0, s12, c12]]
            g_values += [g[0], g[1]]
        self._a, self._b, self._c, self._d = _fit(m_rows, m_values, "M(q)").tolist()
        self._e1, self._e2, self._e3, self._e4 = _fit(g_rows, g_values, "g(q)").tolist()
        self._d1, self._d2 = (float(v) for v in pinned.damping_nms_rad)
        self._scale = pinned.torque_scale  # the elbow's joint torque per N m of the motor's

    def _terms(self, q1: float, q2: float, dq1: float, dq2: float, u: float) -> tuple:
        """Shared pieces: M^-1 entries, s = dM12/dq2, the accelerations, the trig values."""
        c2, s2 = math.cos(q2), math.sin(q2)
        a, b, c, d = self._a, self._b, self._c, self._d
        m11 = a + 2.0 * (b * c2 + c * s2)
        m12 = d + b * c2 + c * s2
        m22 = d + self._k
        det = m11 * m22 - m12 * m12
        i11, i12, i22 = m22 / det, -m12 / det, m11 / det
        s = c * c2 - b * s2
        s12, c12 = math.sin(q1 + q2), math.cos(q1 + q2)
        g2 = self._e3 * s12 + self._e4 * c12
        g1 = self._e1 * math.sin(q1) + self._e2 * math.cos(q1) + g2
        r1 = -self._d1 * dq1 - s * (2.0 * dq1 * dq2 + dq2 * dq2) - g1
        r2 = self._scale * u - self._d2 * dq2 + s * dq1 * dq1 - g2
        return i11, i12, i22, s, i11 * r1 + i12 * r2, i12 * r1 + i22 * r2, c2, s2, s12, c12

    def accelerations(
        self, q1: float, q2: float, dq1: float, dq2: float, u: float
    ) -> tuple[float, float]:
        """(ddq1, ddq2) = M^-1 (tau - C dq - g - D dq), on plain floats."""
        terms = self._terms(q1, q2, dq1, dq2, u)
        return terms[4], terms[5]

    def f(self, x: np.ndarray, u: float) -> np.ndarray:
        """dx/dt, shape (4,), as ``PinnedModel.f``."""
        q1, q2, dq1, dq2 = (float(v) for v in x)
        ddq1, ddq2 = self.accelerations(q1, q2, dq1, dq2, float(u))
        return np.array([dq1, dq2, ddq1, ddq2])

    def jacobian_and_accelerations(
        self, q1: float, q2: float, dq1: float, dq2: float, u: float
    ) -> tuple[_Row, _Row, float, float, float, float]:
        """d ddq1 / dx and d ddq2 / dx (the last two rows of A), d ddq / du (B's), and then
        ``accelerations`` at the same point, from one evaluation of the shared terms (the
        EKF's prediction needs both)."""
        i11, i12, i22, s, ddq1, ddq2, c2, s2, s12, c12 = self._terms(q1, q2, dq1, dq2, u)
        ds = -self._c * s2 - self._b * c2  # d s / d q2
        dg2 = self._e3 * c12 - self._e4 * s12  # d g2 / d q1 = d g2 / d q2
        dg1_dq1 = self._e1 * math.cos(q1) - self._e2 * math.sin(q1) + dg2
        # d r / d q (r = tau - h - g) minus dM/dq2 ddq (dM/dq2 = [[2s, s], [s, 0]])
        v1_q1, v2_q1 = -dg1_dq1, -dg2
        v1_q2 = -ds * (2.0 * dq1 * dq2 + dq2 * dq2) - dg2 - (2.0 * s * ddq1 + s * ddq2)
        v2_q2 = ds * dq1 * dq1 - dg2 - s * ddq1
        # d r / d dq
        v1_v1, v1_v2 = -self._d1 - 2.0 * s * dq2, -2.0 * s * (dq1 + dq2)
        v2_v1, v2_v2 = 2.0 * s * dq1, -self._d2
        row_1 = (
            i11 * v1_q1 + i12 * v2_q1,
            i11 * v1_q2 + i12 * v2_q2,
            i11 * v1_v1 + i12 * v2_v1,
            i11 * v1_v2 + i12 * v2_v2,
        )
        row_2 = (
            i12 * v1_q1 + i22 * v2_q1,
            i12 * v1_q2 + i22 * v2_q2,
            i12 * v1_v1 + i22 * v2_v1,
            i12 * v1_v2 + i22 * v2_v2,
        )
        return row_1, row_2, i12 * self._scale, i22 * self._scale, ddq1, ddq2

    def linearize(self, x: np.ndarray, u: float) -> tuple[np.ndarray, np.ndarray]:
        """A = df/dx (4x4) and B = df/du (4x1), analytic."""
        q1, q2, dq1, dq2 = (float(v) for v in x)
        row_1, row_2, b1, b2, _, _ = self.jacobian_and_accelerations(q1, q2, dq1, dq2, float(u))
        A = np.array([[0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0], row_1, row_2])
        return A, np.array([[0.0], [0.0], [b1], [b2]])
