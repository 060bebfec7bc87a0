"""``python -m harness compare``: analytic and simulated Fx, Fy, Ft, Fr over φ (CSV + PNG)."""

from __future__ import annotations

import argparse

HELP = "analytic and simulated rim forces side by side (CSV + PNG)"


def configure(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--speed", type=float, default=None, help="constant speed [m/s] (default: params)"
    )
    p.add_argument(
        "--torques",
        choices=("optimal", "tangential"),
        default="optimal",
        help="joint moments replayed and compared: optimal (Eq. 6) or the F_r = 0 solution",
    )
    p.add_argument(
        "--out",
        default=None,
        help="CSV (default results/compare_v<speed>.csv); the plot goes beside it (.png, .svg)",
    )
    p.add_argument("--png", default=None, help="plot path (default: the CSV's with .png)")


def run(args: argparse.Namespace) -> int:
    from harness.cli import load_params
    from harness.commands import speed_tag
    from harness.sim.compare import write_compare
    from harness.sim.replay import replay
    from harness.sim.validate import force_errors

    p = load_params(args.params)
    if args.speed is not None:
        p = p.replace(speed=args.speed)
    rep = replay(p, torques=args.torques)
    out = args.out or f"results/compare_v{speed_tag(p.speed)}.csv"
    csv_path, png_path = write_compare(rep, out, args.png)
    rms, mx = force_errors(rep)
    print(
        f"wrote {csv_path} ({len(rep.trajectory.t)} steps) and {png_path}: "
        f"|F_sim - F| RMS {rms:.2e}, max {mx:.2e} of peak |F|"
    )
    return 0
