"""The one place that holds the numba options of every kernel (PySDM's
``backends/impl_numba/conf.py``).

Kernels are compiled with ``cache=True`` so that a second process (a test worker, a sweep
worker) loads machine code from ``__pycache__`` instead of compiling again.  ``fastmath`` stays
off: the kernels must give the same bits as the straightforward reference and across runs.

numba invalidates a cached kernel only when its own file changes, not when a kernel it calls
(in another file) does; a stale caller then runs old code on new data layouts.  So on import
the package's numba cache (every ``__pycache__`` under it) is dropped whenever any of its
source files differs from the ones it was compiled from (a hash kept in the top
``__pycache__/numba-sources``).  This covers the in-tree
cache; a cache under a user's ``NUMBA_CACHE_DIR`` is left alone.

Thread count: this project parallelises across impacts (processes), never inside one, so the
kernels are serial and ``NUMBA_NUM_THREADS`` defaults to 1 when the user has not set it.
"""

import hashlib
import os
from pathlib import Path

os.environ.setdefault("NUMBA_NUM_THREADS", "1")

from numba import njit  # noqa: E402  (the environment must be set first)

JIT_OPTIONS = dict(cache=True, fastmath=False, nogil=True, error_model="numpy")


PACKAGE = Path(__file__).resolve().parent.parent
"""The ``latticeimpact`` package, whose sources the cache depends on."""


def drop_stale_cache(package=PACKAGE):
    """Drop every numba cache file under ``package`` unless its ``*.py`` files (in every
    subfolder) are the ones the cache was compiled from."""
    digest = hashlib.sha1()
    for src in sorted(package.rglob("*.py")):
        digest.update(src.relative_to(package).as_posix().encode() + src.read_bytes())
    cache = package / "__pycache__"
    stamp = cache / "numba-sources"
    try:
        if stamp.exists() and stamp.read_text() == digest.hexdigest():
            return
        for pattern in ("*.nbi", "*.nbc"):
            for f in list(package.rglob(f"__pycache__/{pattern}")):
                f.unlink(missing_ok=True)
        cache.mkdir(exist_ok=True)
        stamp.write_text(digest.hexdigest())
    except OSError:         # a read-only install: numba then caches elsewhere, per file
        pass


drop_stale_cache()


def kernel(fn):
    """Compile ``fn`` with the project's jit options.  ``kernel(fn).py_func`` is the plain
    Python function, also under ``NUMBA_DISABLE_JIT=1``."""
    compiled = njit(**JIT_OPTIONS)(fn)
    if not hasattr(compiled, "py_func"):       # NUMBA_DISABLE_JIT: njit returns fn itself
        compiled.py_func = fn
    return compiled
