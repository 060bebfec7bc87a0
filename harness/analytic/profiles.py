"""Variable-speed motion profiles from samples: x(t), ẋ(t), ẍ(t) at any t of the sampled span.

The paper imposes a constant speed (Section 2.2) and names measured speed profiles as the next
step. A :class:`SampledProfile` turns samples of the chair's speed ẋ [m/s] or displacement
x [m] into one piecewise polynomial x(t) that is at least C² on the sampled span, so that the
inverse kinematics (Eqs. 1, 3, 4) and Eq. 5 get consistent x, ẋ, ẍ (ẍ ≠ 0 enters Eq. 5
through M q̈) at the sample times *and* at any time in between (the MuJoCo replay evaluates
the profile at its integrator's stage times).

Methods (``method`` of the profile says which one built it):

* speed, clean (``smoothing=None``): ẋ is the not-a-knot cubic interpolating spline of the
  speed samples (C²), x its antiderivative from x(0) = 0 (C³), ẍ its derivative (C¹).
  Exact for speeds that are polynomials of degree ≤ 3; error O(h⁴) in ẋ otherwise.
* displacement, clean: x is the quintic (k = 5) not-a-knot interpolating B-spline of the
  displacement samples (C⁴); ẋ, ẍ are its derivatives. Exact for polynomial x of degree ≤ 5;
  error O(h⁴) in ẍ otherwise.
* ``smoothing="spline"`` (noisy data): the penalised cubic smoothing spline of
  :func:`scipy.interpolate.make_smoothing_spline`, which minimises
  Σ (y_i − f(t_i))² + λ ∫ f''² dt, of the displacement (x = f, C²: ẍ is continuous and
  piecewise linear) or of the speed (then integrated, x is C³). λ is set from ``cutoff_hz``
  (default 6 Hz): on a uniform grid of step h the smoothing spline is the zero-lag filter
  1/(1 + (f/f_c)⁴) with λ = 1/(h·(2π f_c)⁴), gain ½ at f_c (checked in
  tests/test_profiles.py); or λ is given directly as ``lam``. Generalised cross-validation,
  scipy's default, over-smoothed the noisy test signal of the tests (ẍ error 0.59 m/s² rms
  against 0.015 at 6 Hz), so it is not used. x, ẋ, ẍ are derivatives of one function, so
  they stay consistent between the samples as well as at them.

Savitzky–Golay filtering is deliberately not offered here: its value, first and second
derivative at the samples are not derivatives of one function, and any interpolant through
them passes the filter's stop-band leakage into ẍ between the samples (on the noisy test
signal of tests/test_profiles.py, 16 m/s² rms against 0.015 m/s² for the smoothing spline).

After smoothing a displacement, x is re-zeroed (x(0) = 0 at φ0 by convention); the offset
removed is stored in ``zero_offset_m``.
"""

from __future__ import annotations

import csv
import math
from collections.abc import Sequence
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.interpolate import (
    BPoly,
    BSpline,
    CubicSpline,
    PPoly,
    make_interp_spline,
    make_smoothing_spline,
)

from harness.analytic import model
from harness.analytic.kinematics import MotionProfile, ReachError, arm_angles
from harness.params import Params

Array = NDArray[np.float64]

#: Fewest samples a profile accepts (the quintic displacement spline needs six).
MIN_SAMPLES = 6

#: Default cut-off of the smoothing spline [Hz] (the usual low-pass for wheelchair kinematics).
DEFAULT_CUTOFF_HZ = 6.0

#: Column names of a profile CSV: time, and exactly one of speed or displacement.
TIME_COLUMN = "t_s"
SPEED_COLUMN = "v_mps"
DISPLACEMENT_COLUMN = "x_m"


class ProfileError(ValueError):
    """A motion profile's samples or file are unusable (the message names where and why)."""


def _as_ppoly(f: PPoly | BSpline | BPoly) -> PPoly:
    if isinstance(f, PPoly):
        return f
    if isinstance(f, BSpline):
        return PPoly.from_spline(f)
    if isinstance(f, BPoly):
        return PPoly.from_bernstein_basis(f)
    raise TypeError(f"unsupported piecewise polynomial {type(f).__name__}")


def _row(i: int, first_row: int | None) -> str:
    """'row N' in file numbering when the samples came from a file, else 'sample i'."""
    return f"row {i + first_row}" if first_row is not None else f"sample {i}"


def check_samples(
    t: ArrayLike,
    y: ArrayLike,
    column: str,
    source: str = "samples",
    first_row: int | None = None,
    forward_only: bool = True,
) -> tuple[Array, Array]:
    """Validate profile samples; return them as float arrays.

    ``column`` is ``'v_mps'`` (speed [m/s]) or ``'x_m'`` (displacement [m]). Checks: at least
    :data:`MIN_SAMPLES` samples, finite values, t strictly increasing, t[0] = 0, x[0] = 0 for
    a displacement, and with ``forward_only`` a speed ≥ 0 (or a non-decreasing
    displacement). Errors name ``source``, the row (``first_row`` = file row of sample 0),
    the column, the value and the limit.
    """
    if column not in (SPEED_COLUMN, DISPLACEMENT_COLUMN):
        raise ValueError(
            f"column = {column!r}: expected {SPEED_COLUMN!r} or {DISPLACEMENT_COLUMN!r}"
        )
    t = np.asarray(t, dtype=float).ravel()
    y = np.asarray(y, dtype=float).ravel()
    if t.shape != y.shape:
        raise ProfileError(
            f"{source}: {t.size} values of {TIME_COLUMN!r} but {y.size} of {column!r}"
        )
    if t.size < MIN_SAMPLES:
        raise ProfileError(f"{source}: {t.size} samples; a profile needs at least {MIN_SAMPLES}")
    for name, a in ((TIME_COLUMN, t), (column, y)):
        bad = ~np.isfinite(a)
        if bad.any():
            i = int(np.argmax(bad))
            raise ProfileError(
                f"{source}: {_row(i, first_row)} column {name!r} = {float(a[i])!r}: must be "
                "a finite number"
            )
    if t[0] != 0.0:
        raise ProfileError(
            f"{source}: {_row(0, first_row)} column {TIME_COLUMN!r} = {float(t[0])!r}: the profile "
            "must start at t = 0 s (t = 0 at phi0)"
        )
    dt = np.diff(t)
    if (dt <= 0).any():
        i = int(np.argmax(dt <= 0)) + 1
        raise ProfileError(
            f"{source}: {_row(i, first_row)} column {TIME_COLUMN!r} = {float(t[i])!r}: time must "
            f"increase strictly (previous row has {float(t[i - 1])!r} s)"
        )
    if column == DISPLACEMENT_COLUMN:
        if y[0] != 0.0:
            raise ProfileError(
                f"{source}: {_row(0, first_row)} column {column!r} = {float(y[0])!r}: the profile "
                "must start at x = 0 m (x = 0 at phi0)"
            )
        if forward_only:
            dx = np.diff(y)
            if (dx < 0).any():
                i = int(np.argmax(dx < 0)) + 1
                raise ProfileError(
                    f"{source}: {_row(i, first_row)} column {column!r} = {float(y[i])!r} m is less "
                    f"than the previous {float(y[i - 1])!r} m: the chair moves backwards (negative "
                    "speed); the displacement must not decrease"
                )
    elif forward_only and (y < 0).any():
        i = int(np.argmax(y < 0))
        raise ProfileError(
            f"{source}: {_row(i, first_row)} column {column!r} = {float(y[i])!r} m/s: the speed "
            "must be >= 0 (the push propels the chair forward)"
        )
    return t, y


def smoothing_lambda(t: Array, cutoff_hz: float) -> float:
    """λ of the cubic smoothing spline whose gain is ½ at ``cutoff_hz`` [Hz] (mean step of t).

    On a uniform grid of step h the spline acts as the filter 1/(1 + (f/f_c)⁴) for
    λ = 1/(h·(2π f_c)⁴).
    """
    if not (math.isfinite(cutoff_hz) and cutoff_hz > 0):
        raise ProfileError(f"cutoff_hz = {cutoff_hz!r}: must be a positive frequency [Hz]")
    h = float(np.mean(np.diff(t)))
    return 1.0 / (h * (2 * math.pi * cutoff_hz) ** 4)


def _smoothing_spline(
    t: Array, y: Array, lam: float | None, cutoff_hz: float | None
) -> tuple[PPoly, str]:
    if lam is not None and cutoff_hz is not None:
        raise ProfileError("give lam or cutoff_hz, not both")
    if lam is None:
        fc = DEFAULT_CUTOFF_HZ if cutoff_hz is None else cutoff_hz
        lam = smoothing_lambda(t, fc)
        how = f"lam = {lam:.4g} for a {fc:g} Hz cut-off"
    else:
        if not (math.isfinite(lam) and lam >= 0):
            raise ProfileError(f"lam = {lam!r}: must be finite and >= 0")
        how = f"lam = {lam:.4g}"
    return _as_ppoly(make_smoothing_spline(t, y, lam=lam)), how


class SampledProfile(MotionProfile):
    """A chair motion x(t) [m] from samples, one piecewise polynomial on [0, t_end].

    Build it with :meth:`from_speed` or :meth:`from_displacement`, or directly from a
    piecewise polynomial x(t) with x(0) = 0 on [0, t_samples[-1]] (at least C²).
    ``evaluate(t)`` accepts any t in [0, t_end] (a relative tolerance of 1e-9 of the span is
    clipped); ``time_at(x)`` returns the first time x is reached. Attributes: ``t_samples``
    [s], ``method`` (how x(t) was built), ``source`` (where the samples came from),
    ``zero_offset_m`` (displacement removed to make x(0) = 0 after smoothing).
    """

    def __init__(
        self,
        x_of_t: PPoly | BSpline | BPoly,
        t_samples: ArrayLike,
        method: str,
        source: str = "samples",
        zero_offset_m: float = 0.0,
    ) -> None:
        pp = _as_ppoly(x_of_t)
        self._x = pp
        self._xd = pp.derivative(1)
        self._xdd = pp.derivative(2)
        self.t_samples = np.asarray(t_samples, dtype=float)
        self.t_end = float(self.t_samples[-1])
        self.method = method
        self.source = source
        self.zero_offset_m = float(zero_offset_m)

    # --- constructors --------------------------------------------------------------------
    @classmethod
    def from_speed(
        cls,
        t: ArrayLike,
        v: ArrayLike,
        smoothing: str | None = None,
        *,
        lam: float | None = None,
        cutoff_hz: float | None = None,
        source: str = "samples",
        first_row: int | None = None,
        forward_only: bool = True,
    ) -> SampledProfile:
        """From speed samples ẋ [m/s] at times t [s] (t[0] = 0); x = ∫ẋ dt from x(0) = 0."""
        t, v = check_samples(t, v, SPEED_COLUMN, source, first_row, forward_only)
        if smoothing is None:
            spline: PPoly = CubicSpline(t, v, bc_type="not-a-knot")
            method = "cubic spline of speed"
        elif smoothing == "spline":
            spline, how = _smoothing_spline(t, v, lam, cutoff_hz)
            method = f"cubic smoothing spline of speed ({how})"
        else:
            raise ProfileError(f"smoothing = {smoothing!r}: expected None or 'spline'")
        x = spline.antiderivative()  # zero at t[0] = 0
        return cls(x, t, method + ", x by its antiderivative", source)

    @classmethod
    def from_displacement(
        cls,
        t: ArrayLike,
        x: ArrayLike,
        smoothing: str | None = None,
        *,
        lam: float | None = None,
        cutoff_hz: float | None = None,
        source: str = "samples",
        first_row: int | None = None,
        forward_only: bool = True,
    ) -> SampledProfile:
        """From displacement samples x [m] at times t [s] (t[0] = 0, x[0] = 0)."""
        t, x = check_samples(t, x, DISPLACEMENT_COLUMN, source, first_row, forward_only)
        if smoothing is None:
            return cls(make_interp_spline(t, x, k=5), t, "quintic spline of displacement", source)
        if smoothing == "spline":
            pp, how = _smoothing_spline(t, x, lam, cutoff_hz)
            x0 = float(pp(0.0))
            pp = PPoly(pp.c.copy(), pp.x.copy())
            pp.c[-1] -= x0
            method = f"cubic smoothing spline of displacement ({how})"
            return cls(pp, t, method, source, zero_offset_m=x0)
        raise ProfileError(f"smoothing = {smoothing!r}: expected None or 'spline'")

    # --- MotionProfile -------------------------------------------------------------------
    def _clip(self, t: ArrayLike) -> Array:
        t = np.asarray(t, dtype=float)
        tol = 1e-9 * self.t_end
        bad = ~np.isfinite(t) | (t < -tol) | (t > self.t_end + tol)
        if bad.any():
            v = t.ravel()[int(np.argmax(bad.ravel()))]
            raise ProfileError(
                f"{self.source}: t = {float(v)!r} s is outside the profile's span "
                f"[0, {self.t_end!r}] s"
            )
        return np.clip(t, 0.0, self.t_end)

    def evaluate(self, t: ArrayLike) -> tuple[Array, Array, Array]:
        """(x [m], ẋ [m/s], ẍ [m/s²]) at times t [s] in [0, t_end]."""
        t = self._clip(t)
        return self._x(t), self._xd(t), self._xdd(t)

    @property
    def x_end(self) -> float:
        """Displacement at the last sample [m]."""
        return float(self._x(self.t_end))

    def time_at(self, x: ArrayLike) -> Array:
        """First time [s] at which the chair has travelled x [m]; error if never reached."""
        x = np.asarray(x, dtype=float)
        out = np.empty(x.shape)
        tol = 1e-12 * max(1.0, abs(self.x_end))
        for idx, xv in np.ndenumerate(x):
            if abs(xv - float(self._x(0.0))) <= tol:
                out[idx] = 0.0
                continue
            roots = np.asarray(self._x.solve(xv, extrapolate=False), dtype=float)
            roots = roots[np.isfinite(roots)]
            if roots.size == 0:
                if abs(xv - self.x_end) <= tol:
                    out[idx] = self.t_end
                    continue
                raise ProfileError(
                    f"{self.source}: x = {float(xv)!r} m is never reached: the profile spans "
                    f"t = 0 to {self.t_end!r} s and ends at x = {self.x_end!r} m"
                )
            out[idx] = float(np.clip(roots.min(), 0.0, self.t_end))
        return out

    def end_time(self, p: Params) -> float:
        """Time [s] at which φ reaches φf (x = R2·(φf − φ0)); error if the profile stops short."""
        if self.x_end < p.push_distance and not math.isclose(
            self.x_end, p.push_distance, rel_tol=1e-12
        ):
            phi_end = math.degrees(float(model.wheel_angle(self.x_end, p)))
            raise ProfileError(
                f"{self.source}: phi never reaches phi_f = {p.phi_f_deg!r} deg "
                f"(x = {p.push_distance:.6g} m): the profile ends at t = {self.t_end!r} s, "
                f"x = {self.x_end:.6g} m, phi = {phi_end:.3f} deg"
            )
        return float(self.time_at(np.array([p.push_distance]))[0])

    def __repr__(self) -> str:
        return (
            f"SampledProfile({self.t_samples.size} samples, t_end={self.t_end!r} s, "
            f"method={self.method!r}, source={self.source!r})"
        )


# --- CSV files ---------------------------------------------------------------------------
def _sniff_delimiter(header_line: str, source: str) -> None:
    if "," in header_line:
        return
    for delim, name in ((";", "';'"), ("\t", "a tab"), ("|", "'|'")):
        if delim in header_line:
            raise ProfileError(
                f"{source}: row 1 (header) {header_line.strip()!r} is separated by {name}; "
                "a profile CSV must be comma-separated"
            )
    if " " in header_line.strip():
        raise ProfileError(
            f"{source}: row 1 (header) {header_line.strip()!r} is separated by spaces; "
            "a profile CSV must be comma-separated"
        )


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def read_profile_csv(
    path: str | Path,
    smoothing: str | None = None,
    **options: float,
) -> SampledProfile:
    """A profile from a CSV file with a header and columns ``t_s`` and ``v_mps`` or ``x_m``.

    t [s] starts at 0 (φ0); x [m] starts at 0; speed [m/s] must be ≥ 0. Other columns are
    ignored. ``smoothing`` and ``options`` (``lam``, ``cutoff_hz``) choose the
    method (module docstring). Errors (:class:`ProfileError`) name the file, the row (the
    header is row 1), the column, the value and the limit.
    """
    path = Path(path)
    src = str(path)
    if not path.is_file():
        raise ProfileError(f"profile file {src!r} does not exist")
    with path.open(newline="", encoding="utf-8-sig") as fh:  # a spreadsheet's BOM is not data
        lines = fh.read().splitlines()
    while lines and not lines[-1].strip():  # blank lines at the end hold no samples
        lines.pop()
    if not lines or not lines[0].strip():
        raise ProfileError(f"{src}: empty file; expected a header row with {TIME_COLUMN!r}")
    _sniff_delimiter(lines[0], src)
    rows = list(csv.reader(lines))
    header = [h.strip() for h in rows[0]]
    if _is_number(header[0]):
        raise ProfileError(
            f"{src}: row 1 {lines[0]!r} is numeric; the file needs a header row naming the "
            f"columns {TIME_COLUMN!r} and {SPEED_COLUMN!r} or {DISPLACEMENT_COLUMN!r}"
        )
    dup = sorted({h for h in header if header.count(h) > 1})
    if dup:
        raise ProfileError(f"{src}: header repeats column(s) {dup}")
    if TIME_COLUMN not in header:
        raise ProfileError(f"{src}: missing column {TIME_COLUMN!r}; header is {header}")
    has_v, has_x = SPEED_COLUMN in header, DISPLACEMENT_COLUMN in header
    if has_v == has_x:
        what = "both" if has_v else "neither"
        raise ProfileError(
            f"{src}: header has {what} of {SPEED_COLUMN!r} and {DISPLACEMENT_COLUMN!r}; "
            f"give exactly one (header is {header})"
        )
    col = SPEED_COLUMN if has_v else DISPLACEMENT_COLUMN
    it, iy = header.index(TIME_COLUMN), header.index(col)
    t_vals: list[float] = []
    y_vals: list[float] = []
    for r, row in enumerate(rows[1:], start=2):
        if not row or all(not c.strip() for c in row):
            raise ProfileError(f"{src}: row {r} is empty")
        if len(row) != len(header):
            raise ProfileError(
                f"{src}: row {r} has {len(row)} fields, the header has {len(header)}"
            )
        for name, i, out in ((TIME_COLUMN, it, t_vals), (col, iy, y_vals)):
            text = row[i].strip()
            try:
                value = float(text)
            except ValueError:
                raise ProfileError(
                    f"{src}: row {r} column {name!r} = {text!r}: not a number"
                ) from None
            if not math.isfinite(value):
                raise ProfileError(
                    f"{src}: row {r} column {name!r} = {text!r}: must be a finite number "
                    "(NaN and infinite rows are not dropped silently; remove or fix them)"
                )
            out.append(value)
    ctor = SampledProfile.from_speed if has_v else SampledProfile.from_displacement
    return ctor(t_vals, y_vals, smoothing, source=src, first_row=2, **options)


def load_profile_for_push(
    path: str | Path,
    p: Params,
    smoothing: str | None = None,
    **options: float,
) -> tuple[SampledProfile, Array, list[str]]:
    """The profile in ``path``, the sample times of its push and a report.

    The push runs from t = 0 (φ0) to where φ reaches φf or to the end of the file, whichever
    is first; the times are the file's sample times inside it. Samples after the push end
    are excluded and the report says how many and why. A sample out of the arm's reach
    raises :class:`ReachError` naming the file row.
    """
    prof = read_profile_csv(path, smoothing, **options)
    t = prof.t_samples
    src = str(path)
    report = [f"profile {src}: {t.size} samples; method: {prof.method}"]
    if prof.zero_offset_m:
        report.append(f"  x re-zeroed after smoothing: offset {prof.zero_offset_m:.6g} m removed")
    try:
        t_end = prof.end_time(p)
        why = f"phi reaches phi_f = {p.phi_f_deg:g} deg at t = {t_end:.6g} s"
    except ProfileError:
        t_end = prof.t_end
        phi_end = math.degrees(float(model.wheel_angle(prof.x_end, p)))
        why = (
            f"the file ends at t = {t_end:.6g} s at phi = {phi_end:.3f} deg, before phi_f = "
            f"{p.phi_f_deg:g} deg"
        )
    inside = t <= t_end * (1 + 1e-12)
    n_in = int(inside.sum())
    if n_in < 2:
        raise ProfileError(
            f"{src}: only {n_in} sample(s) lie inside the push (0 to {t_end:.6g} s); need >= 2"
        )
    times = t[inside]
    report.append(f"  push: t = 0 to {t_end:.6g} s ({why})")
    report.append(f"  used {n_in} samples (rows 2-{n_in + 1}, t = 0 to {times[-1]:.6g} s)")
    n_out = t.size - n_in
    if n_out:
        report.append(
            f"  excluded {n_out} samples (rows {n_in + 2}-{t.size + 1}, t = {t[n_in]:.6g} to "
            f"{t[-1]:.6g} s): after the push end ({why})"
        )
    else:
        report.append("  excluded 0 samples")
    x, _, _ = prof.evaluate(times)
    try:
        arm_angles(x, p)
    except ReachError:
        for i, xi in enumerate(x):
            try:
                arm_angles(np.array([xi]), p)
            except ReachError as exc:
                raise ReachError(f"{src}: row {i + 2} (t = {float(times[i])!r} s): {exc}") from None
        raise
    return prof, times, report


# --- a synthetic variable-speed push -------------------------------------------------------
def example_motion(t: ArrayLike, p: Params, variation: float = 0.1) -> tuple[Array, Array, Array]:
    """Exact x [m], ẋ [m/s], ẍ [m/s²] of the synthetic push of :func:`example_profile`.

    ẋ(t) = v̄·(1 − ε·cos(πt/T)) with v̄ = p.speed, ε = variation and T = R2·(φf − φ0)/v̄: the
    chair accelerates through the push, as measured pushes do, from v̄(1 − ε) at φ0 to
    v̄(1 + ε) at φf, with ẍ = ε·v̄·(π/T)·sin(πt/T) ≥ 0 a smooth bump that is zero at both ends
    (0.74 m/s² at its peak for ε = 0.1 at 1 m/s; the shipped SmartWheel recording's pushes
    reach 0.5–0.7 m/s²). The mean speed over the push is v̄ and φ reaches φf exactly at t = T.
    """
    _check_variation(variation)
    t = np.asarray(t, dtype=float)
    v, eps = p.speed, float(variation)
    T = p.push_distance / v
    w = math.pi / T
    x = v * t - eps * v / w * np.sin(w * t)
    xd = v * (1 - eps * np.cos(w * t))
    xdd = eps * v * w * np.sin(w * t)
    return x, xd, xdd


def _check_variation(variation: float) -> None:
    if not (math.isfinite(variation) and 0 <= variation < 1):
        raise ValueError(
            f"variation = {variation!r}: must lie in [0, 1) (a fraction of the mean speed; "
            "1 would stop the chair)"
        )


def example_profile(
    p: Params, variation: float = 0.1, samples: int = 241, overrun: float = 0.1
) -> SampledProfile:
    """A smooth synthetic variable-speed push, as a :class:`SampledProfile`.

    ``samples`` speed samples of :func:`example_motion` on [0, (1 + overrun)·T] (past φf so
    that ``end_time`` is interior), through the clean-speed method. Mean speed over the push
    (0 to T) p.speed; the speed rises from (1 − variation)·p.speed to (1 + variation)·p.speed;
    variation = 0 is the constant speed.
    """
    _check_variation(variation)
    if isinstance(samples, bool) or not isinstance(samples, (int, np.integer)):
        raise ValueError(f"samples = {samples!r}: must be an integer >= {MIN_SAMPLES}")
    if not 0 <= overrun <= 1:
        raise ValueError(f"overrun = {overrun!r}: must lie in [0, 1] (a fraction of T)")
    T = p.push_distance / p.speed
    t = np.linspace(0.0, (1 + overrun) * T, int(samples))
    _, v, _ = example_motion(t, p, variation)
    return SampledProfile.from_speed(
        t, v, source=f"example_profile(speed={p.speed:g} m/s, variation={variation:g})"
    )


def profile_to_csv(
    path: str | Path, t: Sequence[float], values: Sequence[float], column: str
) -> Path:
    """Write a profile CSV (``t_s`` and ``column``) that :func:`read_profile_csv` reads."""
    if column not in (SPEED_COLUMN, DISPLACEMENT_COLUMN):
        raise ValueError(
            f"column = {column!r}: expected {SPEED_COLUMN!r} or {DISPLACEMENT_COLUMN!r}"
        )
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow([TIME_COLUMN, column])
        for a, b in zip(t, values, strict=True):
            w.writerow([repr(float(a)), repr(float(b))])
    return path
