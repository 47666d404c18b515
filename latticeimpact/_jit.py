"""The one place that holds the numba options of every kernel.

Kernels are compiled with ``cache=True`` so that a second process (a test worker, a sweep
worker) loads machine code from ``__pycache__`` instead of compiling again.  ``fastmath`` stays
off: the kernels must give the same bits as the straightforward reference and across runs.

Thread count: this project parallelises across impacts (processes), never inside one, so the
kernels are serial and ``NUMBA_NUM_THREADS`` defaults to 1 when the user has not set it.
"""

import os

os.environ.setdefault("NUMBA_NUM_THREADS", "1")

from numba import njit  # noqa: E402  (the environment must be set first)

JIT_OPTIONS = dict(cache=True, fastmath=False, nogil=True, error_model="numpy")


def kernel(fn):
    """Compile ``fn`` with the project's jit options."""
    return njit(**JIT_OPTIONS)(fn)
