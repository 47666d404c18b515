"""Validation cases, each named after what it reproduces (``paper_fig2``: the paper's Fig. 2)."""
