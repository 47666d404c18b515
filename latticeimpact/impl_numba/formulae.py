"""The physics layer's pair formulas, compiled for the kernels (PySDM's backend compiles its
``physics`` formulae the same way): the same functions as :mod:`latticeimpact.physics`, with
the project's jit options.  ``f.py_func`` is the plain formula."""

import types

from .. import physics
from .conf import kernel


def _bound(fn, **compiled):
    """``fn`` compiled, with its calls to the formulae named in ``compiled`` going to their
    compiled versions (the plain ones are Python functions, which numba cannot call)."""
    return kernel(types.FunctionType(fn.__code__, {**fn.__globals__, **compiled},
                                     fn.__name__, fn.__defaults__, fn.__closure__))


spring_energy = kernel(physics.spring_energy)
spring_tension = kernel(physics.spring_tension)
atan2 = kernel(physics.atan2)
bend_angle = _bound(physics.bend_angle, atan2=atan2)
bend_energy = kernel(physics.bend_energy)
contact_pair = kernel(physics.contact_pair)
