"""Shared test set-up: hypothesis profiles and small scenes.

Profiles: ``ci`` (used by .ci/run), ``dev`` (default), ``thorough`` (many more examples);
choose with ``HYPOTHESIS_PROFILE``.  Kernels are compiled once per machine (numba cache=True)
and shared by every test.
"""

import os

os.environ.setdefault("NUMBA_NUM_THREADS", "1")

import pytest  # noqa: E402
from hypothesis import HealthCheck, settings  # noqa: E402

_common = dict(deadline=None, suppress_health_check=[HealthCheck.too_slow,
                                                     HealthCheck.data_too_large])
settings.register_profile("ci", max_examples=15, derandomize=True, **_common)
settings.register_profile("dev", max_examples=10, **_common)
settings.register_profile("thorough", max_examples=300, **_common)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "dev"))


@pytest.fixture(scope="session")
def tiny():
    from latticeimpact import preset
    from latticeimpact.model.scene import LITERAL_SPEED
    return preset("tiny", speed=LITERAL_SPEED)     # the tests' fast regime
