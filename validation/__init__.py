"""validation: compares the lattice with the FEM, the theory and the paper.

``python -m validation.report`` writes the report; the cases in ``validation.cases`` are
importable and named after what they reproduce.
"""
