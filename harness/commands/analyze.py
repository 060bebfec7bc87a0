"""``python -m harness analyze``: one push, one CSV row per sample."""

from __future__ import annotations

import argparse
import sys

HELP = "analytic inverse dynamics and decomposition over one push (CSV)"


def configure(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--speed", type=float, default=None, help="constant speed [m/s] (default: params)"
    )
    p.add_argument(
        "--samples", type=int, default=161, help="wheel angles from phi0 to phi_f inclusive"
    )
    p.add_argument(
        "--profile",
        metavar="FILE.csv",
        default=None,
        help="measured speed profile: header with t_s and v_mps or x_m (see README)",
    )
    p.add_argument("--solver", choices=("closed_form", "osqp"), default="closed_form")
    p.add_argument("--out", default="results/analysis_v1.0.csv", help="output CSV")


def run(args: argparse.Namespace) -> int:
    from harness.analytic import ReachError, analyze, summarize
    from harness.analytic.profiles import ProfileError
    from harness.cli import load_params

    p = load_params(args.params)
    if args.speed is not None:
        p = p.replace(speed=args.speed)
    try:
        if args.profile:
            from harness.analytic.profiles import load_profile_for_push

            profile, times, report = load_profile_for_push(args.profile, p)
            for line in report:
                print(line)
            result = analyze(p, profile=profile, times=times, solver=args.solver)
        else:
            result = analyze(p, samples=args.samples, solver=args.solver)
    except (ReachError, ProfileError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    result.to_csv(args.out)
    s = summarize(result)
    print(
        f"wrote {args.out}: {len(result)} samples, mean FEF {100 * s['FEF_mean']:.1f} %, "
        f"peak |F| {s['F_peak_N']:.1f} N"
    )
    return 0
