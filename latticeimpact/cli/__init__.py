"""The command line: ``latticeimpact COMMAND ...`` (or ``python -m latticeimpact``).

Each command is a module of this package with its parser (``add_parser``) and its main
(``run``): :mod:`.impact`, :mod:`.band`, :mod:`.bench`, :mod:`.sweep`, :mod:`.export` and
:mod:`.calibrate`; :mod:`.options` holds the shared options and the one mapping from options
to a scene, :mod:`.commands` the parser and the dispatch.  The libraries below know nothing
of argparse.

Exit codes: 0 done; 2 bad input, or a run refused before it starts (one line naming the
parameter and its bound), a missing optional extra included; 3 a run that diverged (one line
naming the step); 4 a Dask cluster that cannot be reached or fails; 130 Ctrl-C (one line
saying what is kept, :mod:`.interrupt`).

This module imports nothing heavy, so that :func:`entry` handles Ctrl-C before the commands
(numba, SciPy) are loaded.
"""

from __future__ import annotations

from . import interrupt


def main(argv=None) -> int:
    """Run ``latticeimpact`` with ``argv`` (default ``sys.argv[1:]``); returns the exit code."""
    from .commands import build_parser, dispatch
    return interrupt.run(lambda args: dispatch(build_parser(), args), argv)


def entry():
    """The ``latticeimpact`` command (and ``python -m latticeimpact``): Ctrl-C handled from
    the first import on (:func:`.interrupt.install`), :func:`main`, the process's end."""
    interrupt.install()
    interrupt.exit(main())
