"""``python -m harness sweep``: the per-push summary at several constant speeds."""

from __future__ import annotations

import argparse

HELP = "per-push summary at several constant speeds (CSV)"


def speeds_arg(text: str) -> list[float]:
    """Parse a comma-separated list of positive speeds [m/s]."""
    try:
        speeds = [float(s) for s in text.split(",") if s.strip()]
    except ValueError as exc:
        raise argparse.ArgumentTypeError(
            f"--speeds {text!r}: not a comma-separated list of numbers"
        ) from exc
    bad = [s for s in speeds if not s > 0 or s != s]
    if not speeds or bad:
        raise argparse.ArgumentTypeError(f"--speeds {text!r}: every speed must be > 0 m/s")
    return speeds


def configure(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--speeds", type=speeds_arg, default=[0.5, 1.0, 1.5, 2.0], help="m/s, comma-separated"
    )
    p.add_argument("--samples", type=int, default=161)
    p.add_argument("--out", default="results/sweep.csv")


def run(args: argparse.Namespace) -> int:
    from harness.analytic.analysis import SWEEP_COLUMNS, sweep, write_csv
    from harness.cli import load_params

    rows = sweep(args.speeds, load_params(args.params), args.samples)
    write_csv(args.out, SWEEP_COLUMNS, rows)
    for row in rows:
        print("  ".join(f"{c}={v:.4g}" for c, v in zip(SWEEP_COLUMNS, row, strict=True)))
    print(f"wrote {args.out}")
    return 0
