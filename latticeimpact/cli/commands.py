"""The parser of every command and the dispatch to it (``latticeimpact COMMAND ...``); the
exit codes are :mod:`latticeimpact.cli`'s."""

from __future__ import annotations

import argparse
import logging
import sys

from latticeimpact.runs.simulate import DivergenceError
from latticeimpact.runs.sweep import ClusterError

from . import band, bench, calibrate, export, impact, sweep
from .options import EXIT_BAD_INPUT, OneLineParser

EXIT_DIVERGED = 3
EXIT_CLUSTER = 4
COMMANDS = (impact, band, bench, sweep, export, calibrate)


def build_parser() -> argparse.ArgumentParser:
    parser = OneLineParser(prog="python -m latticeimpact",
                           description="Random-lattice simulation of an inelastic oblique impact.")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=OneLineParser)
    for command in COMMANDS:
        command.add_parser(sub)
    return parser


def dispatch(parser, argv=None) -> int:
    """Parse ``argv`` and run the chosen subcommand; bad input (ValueError) and divergence
    become one line on stderr and exit codes 2 and 3, a failed cluster exit code 4.
    (``fem_reference`` has its own, smaller one: it imports nothing of this package.)"""
    logging.basicConfig(level=logging.WARNING, format="%(levelname)s %(name)s: %(message)s")
    args = parser.parse_args(argv)
    codes = ((ValueError, EXIT_BAD_INPUT), (DivergenceError, EXIT_DIVERGED),
             (ClusterError, EXIT_CLUSTER))
    try:
        return args.func(args)
    except tuple(kind for kind, _ in codes) as exc:
        sys.stderr.write(f"{parser.prog} {args.command}: error: {exc}\n")
        return next(code for kind, code in codes if isinstance(exc, kind))
