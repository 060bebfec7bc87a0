"""Active, inertial and gravitational pushrim forces (Eqs. 7–11).

Each part solves [G Q] [F_part, F_ext,part] = rhs_part, a 3×3 system per sample:

* active (Eq. 7):        rhs = −H τ
* inertial (Eq. 8):      rhs = M q̈ + k
* gravitational (Eq. 9): rhs = −k_G

Their sum is Eq. 5, so F = F_a + F_i + F_g (Eq. 10) and F_roll = ΣF_ext (Eq. 11).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from harness.analytic import model
from harness.analytic.dynamics import inertial_terms
from harness.analytic.kinematics import Kinematics
from harness.params import Params

Array = NDArray[np.float64]

PARTS = ("active", "inertial", "gravity")


@dataclass(frozen=True)
class Contribution:
    """One part of the pushrim force: F (N, 2) [N] and the external force F_ext (N,) [N]."""

    F: Array
    F_ext: Array


def decompose(kin: Kinematics, tau: Array, p: Params) -> dict[str, Contribution]:
    """The three contributions for joint moments τ (N, 2) [N·m] on kinematics ``kin``."""
    G = model.rim_force_map(kin.x, kin.beta, kin.alpha, p)
    GQ = np.concatenate([G, np.broadcast_to(model.Q[:, None], G.shape[:-1] + (1,))], axis=-1)
    rhs = {
        "active": -np.einsum("ij,nj->ni", model.H, tau),
        "inertial": inertial_terms(kin, p),
        "gravity": -model.gravity(kin.beta, kin.alpha, p),
    }
    stacked = np.stack([rhs[k] for k in PARTS], axis=-1)  # (N, 3, 3 parts)
    sol = np.linalg.solve(GQ, stacked)
    return {k: Contribution(F=sol[:, :2, i], F_ext=sol[:, 2, i]) for i, k in enumerate(PARTS)}
