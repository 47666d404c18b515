"""Results of the report's deterministic solves, kept in its store so that a rerun reads them.

The impacts are kept by :class:`latticeimpact.runs.sweep.Store`; the FEM's static tilts and
the quasi-static lattice tilts are not impacts, but they too are fixed by their inputs and cost
most of a rerun.  :class:`Kept` keeps each one as a JSON line keyed by the solve's name and
inputs, in ``OUT/store/kept``, as the FEM impacts are kept in ``OUT/store/fem``.  Like the
impacts, a kept result is keyed by its inputs, not by the code: after changing the code of a
solve, start from an empty store (or delete ``kept``).
"""

from __future__ import annotations

import hashlib
import json

from latticeimpact.runs.sweep import Store


class Kept:
    """Solves kept in ``directory`` (a :class:`~latticeimpact.runs.sweep.Store`) by name and
    inputs (a JSON-able dict): :meth:`solved`, or :meth:`holds`, :meth:`put` and
    :meth:`value` where the solves run elsewhere (side by side in a pool).
    ``Kept(None)`` keeps them in memory only."""

    def __init__(self, directory=None):
        self.store = Store(directory) if directory is not None else None
        self.rows = self.store.load() if self.store is not None else {}

    @staticmethod
    def key(name: str, inputs: dict) -> str:
        text = json.dumps([name, inputs], sort_keys=True)
        return hashlib.sha1(text.encode()).hexdigest()[:16]

    def value(self, name: str, inputs: dict):
        """The kept value (``KeyError`` if it is not kept)."""
        return self.rows[self.key(name, inputs)]["value"]

    def solved(self, name: str, inputs: dict, solve):
        """The kept value, ``solve()``'s (kept first) where it is not kept yet."""
        if not self.holds(name, inputs):
            self.put(name, inputs, solve())
        return self.value(name, inputs)

    def holds(self, name: str, inputs: dict) -> bool:
        return self.key(name, inputs) in self.rows

    def put(self, name: str, inputs: dict, value) -> None:
        """Keep ``value`` as a rerun will read it back (through JSON)."""
        key = self.key(name, inputs)
        row = {"key": key, "name": name, "inputs": inputs,
               "value": json.loads(json.dumps(value))}
        if self.store is not None:
            self.store.append(row)
        self.rows[key] = row

    def __len__(self):
        return len(self.rows)
