"""The model: what exists in an impact, as immutable values, and its arrays.

- :mod:`.scene`: scenes (bodies, materials, contact, initial conditions, seeds) as frozen
  dataclasses, the presets and their calibrated regimes;
- :mod:`.lattice`: the random lattices;
- :mod:`.system`: a scene as the kernels' arrays, and the frequency estimate ``omega_max``;
- :mod:`.stiffness`: a lattice's harmonic stiffness;
- :mod:`.numerics`: how to integrate (:class:`~.numerics.Numerics`) and the checks made
  before a run (:func:`~.numerics.plan`).
"""
