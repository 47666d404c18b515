"""Ctrl-C at any moment of a command: exit code 130 and one line that says what is kept.

A command's process installs :func:`install` before its imports (numba, SciPy, scikit-fem):
from then on Ctrl-C ends the process at once, by a signal handler and not by an exception,
so that nothing can swallow it (an import's ``except BaseException``) and no object left
half-built by an interrupted compile is finalized on the way out.  The handler ends the
worker processes, closes the progress bars, writes the line and exits with 130.  What the
line says comes from the innermost :func:`keeping` block: a command that keeps something (a
store, a file) says what there.

In a process without the handler (a library call, a test calling ``main``), Ctrl-C is the
usual ``KeyboardInterrupt``: :func:`keeping` turns it into :class:`Interrupted`, and
:func:`run` into the same line and code.  This module imports nothing heavy.
"""

from __future__ import annotations

import contextlib
import os
import signal
import sys

EXIT_INTERRUPTED = 130
"""128 + SIGINT, the shells' code for a command ended by Ctrl-C."""
NOTHING_KEPT = "nothing was written"

_kept = []
"""The describers of the open :func:`keeping` blocks, innermost last."""


class Interrupted(KeyboardInterrupt):
    """A ``KeyboardInterrupt`` that knows what the interrupted work kept (``kept``)."""

    def __init__(self, kept: str):
        super().__init__(kept)
        self.kept = kept


@contextlib.contextmanager
def keeping(describe):
    """While the block runs, an interruption's line is ``describe()``: what the work has kept
    so far (e.g. ``"12 of 40 impacts are saved in runs/; resume with ..."``).  A
    ``KeyboardInterrupt`` raised inside becomes :class:`Interrupted` with it."""
    _kept.append(describe)
    try:
        yield
    except Interrupted:
        raise
    except KeyboardInterrupt:
        raise Interrupted(_describe(describe)) from None
    finally:
        _kept.remove(describe)


def _describe(describe) -> str:
    try:
        return describe()
    except Exception as exc:              # the line must still be written
        return f"(what was kept could not be read: {exc})"


def report(exc: KeyboardInterrupt | None = None) -> int:
    """Write the one line of an interruption; return :data:`EXIT_INTERRUPTED`."""
    if isinstance(exc, Interrupted):
        kept = exc.kept
    else:
        kept = _describe(_kept[-1]) if _kept else NOTHING_KEPT
    sys.stderr.write(f"interrupted: {kept}\n")
    sys.stderr.flush()
    return EXIT_INTERRUPTED


def run(main, argv=None) -> int:
    """``main(argv)``, with a ``KeyboardInterrupt`` as one line and exit code 130."""
    try:
        return main(argv)
    except KeyboardInterrupt as exc:
        return report(exc)


def install(module_name: str = "__main__") -> None:
    """Make Ctrl-C end this process at once with one line and code 130 (:func:`_end`).
    Called first by a command's module (``module_name`` is its ``__name__``: only a module
    run as the program installs it); a process that ignores SIGINT (a background job) keeps
    ignoring it."""
    if module_name == "__main__" and \
            signal.getsignal(signal.SIGINT) is signal.default_int_handler:
        signal.signal(signal.SIGINT, _end)


def _end(signum, frame):
    """The SIGINT handler: the workers ended, the one line written, the process gone.  It takes
    no lock the interrupted code may hold: no tqdm call (a progress bar's lock is shared with
    the worker processes, and a worker killed while holding it would keep it forever) and no
    buffered write to stderr (the line goes to its file descriptor)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)          # a second Ctrl-C waits for the line
    _stop_children()
    with contextlib.suppress(Exception):
        sys.stdout.flush()
    tqdm = sys.modules.get("tqdm")
    bars = getattr(getattr(tqdm, "tqdm", None), "_instances", ())
    kept = _describe(_kept[-1]) if _kept else NOTHING_KEPT
    line = ("\n" if bars else "") + f"interrupted: {kept}\n"   # a bar's line ends; ours follows
    with contextlib.suppress(OSError):
        os.write(2, line.encode())
    os._exit(EXIT_INTERRUPTED)


def _stop_children():
    """End this process's worker processes (they ignore Ctrl-C, and would finish their
    impacts first)."""
    mp = sys.modules.get("multiprocessing")
    if mp is None:
        return
    for child in mp.active_children():
        with contextlib.suppress(Exception):
            child.kill()


def exit(code: int):
    """End the process with ``code``; an interruption at once (``os._exit``, the streams
    flushed), as :func:`_end` does."""
    if code == EXIT_INTERRUPTED:
        for stream in (sys.stdout, sys.stderr):
            with contextlib.suppress(Exception):
                stream.flush()
        os._exit(code)
    sys.exit(code)
