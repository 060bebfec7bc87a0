"""One module per CLI command, found by ``harness.cli``: ``HELP`` is its one-line help,
``configure(parser)`` adds its options, ``run(args) -> int`` runs it.

Command modules import MuJoCo (and the rest of the heavy stack) inside ``run`` only.
"""
