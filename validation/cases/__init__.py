"""Validation cases, each named after what it reproduces (``seed_fig2``: the seed's Fig. 2)."""
