"""The paper's claims (Sections 3–4), each with the paper's value and ours."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from harness.analytic.analysis import Analysis, analyze, summarize
from harness.params import Params


@dataclass(frozen=True)
class Claim:
    claim: str
    paper: str
    ours: str
    agreed: bool
    how: str


def inertial_gravity_gap(speed: float, p: Params) -> float:
    """Push-mean |Fr_inertial| − push-mean |Fr_gravity| at a constant speed [N]."""
    s = summarize(analyze(p.replace(speed=speed), samples=161))
    return abs(s["Fr_inertial_mean_N"]) - abs(s["Fr_gravity_mean_N"])


def crossover_speed(p: Params, lo: float = 0.2, hi: float = 4.0) -> float:
    """Speed [m/s] above which the push-mean inertial radial contribution exceeds the
    gravitational one in magnitude (root of :func:`inertial_gravity_gap`)."""
    return float(brentq(inertial_gravity_gap, lo, hi, args=(p,), xtol=1e-10))


def claims(r: Analysis) -> list[Claim]:
    """The claims table for an analysis at 1.0 m/s (r.params.speed)."""
    p = r.params
    s = summarize(r)
    fef = 100 * s["FEF_mean"]
    v_cross = crossover_speed(p)
    g_in = float(np.mean(r.Fr_gravity_N > 0))
    i_out = float(np.mean(r.Fr_inertial_N < 0))
    tau = np.hypot(r.tau_s_Nm, r.tau_e_Nm)
    tau_tan = np.hypot(r.tau_s_tan_Nm, r.tau_e_tan_Nm)
    larger = float(np.mean(tau_tan > tau))
    return [
        Claim("mean FEF over the push at 1 m/s", "81 %", f"{fef:.1f} %", abs(fef - 81) < 1.5,
              "time-mean of Ft/|F| over φ0..φf (analysis_v1.0.csv)"),
        Claim("literature FEF 68–77 % [3], below the model's", "68–77 %", f"{fef:.1f} %",
              fef > 77, "the model lies slightly above the reported range, as the paper says"),
        Claim("gravitational radial contribution points inward", "inward",
              f"inward at {100 * g_in:.0f} % of samples, mean {s['Fr_gravity_mean_N']:+.1f} N",
              g_in == 1.0, "Fr_gravity > 0 (towards the axle)"),
        Claim("inertial radial contribution points outward", "outward",
              f"outward at {100 * i_out:.0f} % of samples, mean {s['Fr_inertial_mean_N']:+.1f} N",
              i_out == 1.0, "Fr_inertial < 0"),
        Claim("gravitational larger than inertial at 1.0 m/s", "larger",
              f"{abs(s['Fr_gravity_mean_N']):.1f} N vs {abs(s['Fr_inertial_mean_N']):.1f} N",
              abs(s["Fr_gravity_mean_N"]) > abs(s["Fr_inertial_mean_N"]),
              "push-mean magnitudes"),
        Claim("inertial exceeds gravitational above about 1.5 m/s", "> 1.5 m/s",
              f"{v_cross:.3f} m/s", 1.4 <= v_cross <= 1.75,
              "speed where push-mean |Fr_inertial| = push-mean |Fr_gravity| (brentq)"),
        Claim("F_r = 0 needs larger joint moments over almost the whole push",
              "almost the whole push",
              f"|τ| larger at {100 * larger:.0f} % of samples, J larger at "
              f"{100 * float(np.mean(r.J_tan > r.J)):.0f} %",
              larger > 0.9, "|τ| = sqrt(τs² + τe²) and J = τs² + τe² per sample"),
    ]  # fmt: skip
