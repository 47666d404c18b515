"""The physics layer's pair formulas, compiled for the kernels (PySDM's backend compiles its
``physics`` formulae the same way): the same functions as :mod:`latticeimpact.physics`, with
the project's jit options.  ``f.py_func`` is the plain formula."""

from .. import physics
from .conf import kernel

spring_energy = kernel(physics.spring_energy)
spring_tension = kernel(physics.spring_tension)
bend_angle = kernel(physics.bend_angle)
bend_energy = kernel(physics.bend_energy)
contact_pair = kernel(physics.contact_pair)
