"""Inverse dynamics (Eqs. 5, 6): joint moments and pushrim forces.

Eq. 5, [G H] z = M q̈ + k − k_G − Q F_roll with z = [Fx, Fy, τs, τe], has three equations for
four unknowns. The optimum minimises J = τs² + τe² (Eq. 6). Two solvers are exposed:

* :func:`solve_closed_form`: the KKT system of the equality-constrained QP, solved for all
  samples at once (a batched 7×7 linear solve);
* :func:`solve_osqp`: the same QP for all samples as one sparse block-diagonal problem in OSQP.

:func:`solve_tangential` is the F_r = 0 case of Section 2.3: the fourth equation
F_r = Fx cos φ − Fy sin φ = 0 makes the system square.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import osqp
import scipy.sparse as sp
from numpy.typing import NDArray

from harness.analytic import model
from harness.analytic.kinematics import Kinematics
from harness.params import Params

Array = NDArray[np.float64]


@dataclass(frozen=True)
class Solution:
    """Pushrim force F = [Fx, Fy] [N] and joint moments τ = [τs, τe] [N·m], each (N, 2)."""

    F: Array
    tau: Array

    @property
    def cost(self) -> Array:
        """J = τs² + τe² [N²·m²] (Eq. 6)."""
        return np.sum(self.tau**2, axis=-1)


def equation_terms(kin: Kinematics, p: Params) -> tuple[Array, Array]:
    """(A, b) of Eq. 5: A = [G H] (N, 3, 4), b = M q̈ + k − k_G − Q F_roll (N, 3)."""
    G = model.rim_force_map(kin.x, kin.beta, kin.alpha, p)
    A = np.concatenate([G, np.broadcast_to(model.H, G.shape[:-2] + (3, 2))], axis=-1)
    b = inertial_terms(kin, p) - model.gravity(kin.beta, kin.alpha, p) - model.Q * p.F_roll
    return A, b


def inertial_terms(kin: Kinematics, p: Params) -> Array:
    """M(q) q̈ + k(q, q̇), shape (N, 3) [N, N·m]."""
    M = model.mass_matrix(kin.beta, kin.alpha, p)
    k = model.coriolis(kin.beta, kin.alpha, kin.betad, kin.alphad, p)
    return np.einsum("nij,nj->ni", M, kin.qdd) + k


_P = np.diag([0.0, 0.0, 1.0, 1.0])  # Hessian of ½·2J over z = [Fx, Fy, τs, τe] (scaled)


def solve_closed_form(A: Array, b: Array) -> Solution:
    """Minimise τs² + τe² subject to A z = b by its KKT system, for every sample at once.

    [[P, Aᵀ], [A, 0]] [z, λ] = [0, b] with P = diag(0, 0, 1, 1); nonsingular when A has full
    row rank and P is positive definite on A's null space (the arm not straight).
    """
    n = A.shape[0]
    K = np.zeros((n, 7, 7))
    K[:, :4, :4] = _P
    K[:, :4, 4:] = np.swapaxes(A, 1, 2)
    K[:, 4:, :4] = A
    rhs = np.zeros((n, 7))
    rhs[:, 4:] = b
    z = np.linalg.solve(K, rhs[..., None])[..., 0]
    return Solution(F=z[:, :2], tau=z[:, 2:4])


def osqp_problem(A: Array, b: Array) -> tuple[sp.csc_matrix, sp.csc_matrix]:
    """The block-diagonal P (4N × 4N, upper triangle) and A (3N × 4N) of all samples."""
    n = A.shape[0]
    idx = np.arange(4 * n).reshape(n, 4)
    P = sp.csc_matrix(
        (np.ones(2 * n), (idx[:, 2:].ravel(), idx[:, 2:].ravel())), shape=(4 * n, 4 * n)
    )
    rows = np.repeat(np.arange(3 * n).reshape(n, 3, 1), 4, axis=2)
    cols = np.repeat(idx[:, None, :], 3, axis=1)
    Acon = sp.csc_matrix((A.ravel(), (rows.ravel(), cols.ravel())), shape=(3 * n, 4 * n))
    return P, Acon


def solve_osqp(A: Array, b: Array, eps: float = 1e-6, max_iter: int = 20000) -> Solution:
    """The same QP as :func:`solve_closed_form`, all samples as one sparse OSQP problem.

    OSQP minimises ½ zᵀ P z, which has the same minimiser as J. ADMM runs to ``eps``
    absolute and relative tolerance, then OSQP's solution polishing solves the KKT system of
    the active (here: all equality) constraints, which makes the result exact to rounding.
    A status other than "solved", or a failed polish, is an error.
    """
    n = A.shape[0]
    P, Acon = osqp_problem(A, b)
    bb = b.ravel()
    solver = osqp.OSQP()
    solver.setup(
        P=P,
        q=np.zeros(4 * n),
        A=Acon,
        l=bb,
        u=bb,
        eps_abs=eps,
        eps_rel=eps,
        max_iter=max_iter,
        polishing=True,
        verbose=False,
    )
    res = solver.solve()
    status = str(res.info.status)
    if status != "solved" or res.info.status_polish != 1:
        raise RuntimeError(
            f"OSQP did not solve the joint-moment QP: status {status!r}, "
            f"polish status {res.info.status_polish} (1 = polished)"
        )
    z = np.asarray(res.x).reshape(n, 4)
    return Solution(F=z[:, :2], tau=z[:, 2:])


def solve_tangential(A: Array, b: Array, phi: Array) -> Solution:
    """The F_r = 0 solution (end of Section 2.3): Eq. 5 plus Fx cos φ − Fy sin φ = 0."""
    n = A.shape[0]
    K = np.zeros((n, 4, 4))
    K[:, :3, :] = A
    K[:, 3, 0] = np.cos(phi)
    K[:, 3, 1] = -np.sin(phi)
    rhs = np.zeros((n, 4))
    rhs[:, :3] = b
    z = np.linalg.solve(K, rhs[..., None])[..., 0]
    return Solution(F=z[:, :2], tau=z[:, 2:])
