"""One module per CLI command, found by ``harness.cli``: ``HELP`` is its one-line help,
``configure(parser)`` adds its options, ``run(args) -> int`` runs it.

Command modules import MuJoCo (and the rest of the heavy stack) inside ``run`` only.
"""


def speed_tag(speed: float) -> str:
    """The speed in default file names: ``1.0`` → ``"1.0"``, ``1.25`` → ``"1.25"`` [m/s]."""
    return f"{speed:.1f}" if round(speed, 1) == speed else f"{speed:g}"
