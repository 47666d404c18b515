"""The import graph: no circle, imports that point down the layers, and no private names.

Every module's imports are parsed (top-level and inside functions), resolved to modules of
this repository, and checked:

- no circle of imports between modules;
- ``latticeimpact`` never imports ``validation``, and ``fem_reference`` never imports
  ``latticeimpact`` (or ``validation``);
- no module imports a private name (``_x``) of another package;
- inside ``latticeimpact``, an import points down the layers of :data:`LAYERS`, and the code
  above the numba layer sees only its named interface, the package
  ``latticeimpact.impl_numba`` itself, never its modules.
"""

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
PACKAGES = ("latticeimpact", "fem_reference", "validation", "tests")

LAYERS = ("latticeimpact.physics", "latticeimpact.impl_numba", "latticeimpact.model",
          "latticeimpact.interop", "latticeimpact.runs", "latticeimpact.cli",
          "latticeimpact")
"""``latticeimpact``'s layers, bottom first: the formulas; the numba layer that compiles
them into kernels; the model (scenes, lattices, systems, numerics); interop (files, LAMMPS);
the runs (one impact, statics, sweeps, calibration, benchmarks); the command line; the
package's public face (``__init__``, ``__main__``)."""


def modules(root=ROOT):
    """``{dotted name: path}`` of every module of :data:`PACKAGES`."""
    out = {}
    for pkg in PACKAGES:
        for path in (root / pkg).rglob("*.py"):
            parts = list(path.relative_to(root).with_suffix("").parts)
            if parts[-1] == "__init__":
                parts.pop()
            out[".".join(parts)] = path
    return out


def imports(name, path, known):
    """``[(target module, imported names, line)]`` of module ``name``: every import, top
    level or local, resolved to a module in ``known`` (the others are third-party)."""
    tree = ast.parse(path.read_text(), filename=str(path))
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                target = _known_prefix(alias.name, known)
                if target:
                    found.append((target, [], node.lineno))
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[: len(base) - node.level + 1]
                source = ".".join(base + ([node.module] if node.module else []))
            else:
                source = node.module
            for alias in node.names:
                sub = f"{source}.{alias.name}"
                if sub in known:                      # ``from pkg import module``
                    found.append((sub, [], node.lineno))
                elif _known_prefix(source, known):
                    found.append((_known_prefix(source, known), [alias.name], node.lineno))
    return found


def _known_prefix(dotted, known):
    parts = dotted.split(".")
    for k in range(len(parts), 0, -1):
        if ".".join(parts[:k]) in known:
            return ".".join(parts[:k])
    return None


def graph(root=ROOT):
    known = modules(root)
    return {name: imports(name, path, known) for name, path in known.items()}


def circles(g) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan), and modules that
    import themselves."""
    index, low, stack, on, out = {}, {}, [], set(), []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w, _, _ in g.get(v, ()):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1 or any(t == v for t, _, _ in g.get(v, ())):
                out.append(sorted(comp))

    for v in sorted(g):
        if v not in index:
            visit(v)
    return out


def top(name):
    return name.split(".")[0]


def layer(name):
    """The index in :data:`LAYERS` of a ``latticeimpact`` module."""
    for k, prefix in enumerate(LAYERS):
        if name == prefix or name.startswith(prefix + "."):
            return k
    raise AssertionError(f"{name} is in no layer")


def violations(g) -> list[str]:
    """Every breach of the rules above but circles, as one line each."""
    out = []
    for source, targets in sorted(g.items()):
        for target, names, line in targets:
            where = f"{source}:{line} imports {target}"
            if top(source) == "latticeimpact" and top(target) == "validation":
                out.append(f"{where}: the simulator never imports validation")
            if top(source) == "fem_reference" and top(target) in ("latticeimpact", "validation"):
                out.append(f"{where}: fem_reference stays lattice-free")
            if top(source) != top(target):
                for n in names:
                    if n.startswith("_") and not n.startswith("__"):
                        out.append(f"{where}.{n}: a private name of another package")
            if top(source) == top(target) == "latticeimpact" and source != "latticeimpact":
                if layer(target) > layer(source):
                    out.append(f"{where}: an import up the layers ({LAYERS[layer(source)]} "
                               f"below {LAYERS[layer(target)]})")
            inside = source.startswith("latticeimpact.impl_numba")
            if (not inside and top(source) in ("latticeimpact", "validation")
                    and target.startswith("latticeimpact.impl_numba.")):
                out.append(f"{where}: past the numba layer's interface "
                           "(import from latticeimpact.impl_numba)")
    return out


def test_there_is_no_import_circle():
    assert circles(graph()) == []


def test_imports_point_down_the_layers_and_take_no_private_names():
    assert violations(graph()) == []


def test_every_latticeimpact_module_is_in_a_layer():
    for name in modules():
        if top(name) == "latticeimpact":
            layer(name)


def test_the_checks_find_a_circle_and_each_breach(tmp_path):
    """The checks fail on a circle and on each breach, added on purpose to a copy."""
    pkg = tmp_path / "latticeimpact"
    (pkg / "model").mkdir(parents=True)
    (pkg / "impl_numba").mkdir()
    (pkg / "__init__.py").write_text("")
    (pkg / "physics.py").write_text("from latticeimpact.model import scene\n")
    (pkg / "model" / "__init__.py").write_text("")
    (pkg / "model" / "scene.py").write_text(
        "def f():\n    from latticeimpact import physics\n"      # a local import closes it
        "from latticeimpact.impl_numba.kernels import k\nfrom validation import _x\n")
    (pkg / "impl_numba" / "__init__.py").write_text("")
    (pkg / "impl_numba" / "kernels.py").write_text("k = 1\n")
    (tmp_path / "validation").mkdir()
    (tmp_path / "validation" / "__init__.py").write_text("_x = 1\n")
    (tmp_path / "fem_reference").mkdir()
    (tmp_path / "fem_reference" / "__init__.py").write_text("import latticeimpact\n")
    (tmp_path / "tests").mkdir()
    g = graph(tmp_path)
    assert circles(g) == [["latticeimpact.model.scene", "latticeimpact.physics"]]
    found = "\n".join(violations(g))
    for breach in ("never imports validation", "lattice-free", "private name",
                   "up the layers", "interface"):
        assert breach in found, breach


@pytest.mark.parametrize("name", ["latticeimpact.cli", "latticeimpact.runs.sweep"])
def test_the_graph_sees_local_imports(name):
    """Imports inside functions count as much as those at the top."""
    g = graph()
    assert name in g and g[name], name


def test_blas_runs_on_one_thread_unless_the_user_says_otherwise():
    """The packages' impacts and FEM solves run side by side in processes: importing either
    sets BLAS to one thread before NumPy loads it, and a user's own setting stands."""
    import os
    import subprocess
    import sys
    code = ("import {pkg}, numpy, os; print(os.environ['OPENBLAS_NUM_THREADS'], "
            "os.environ['OMP_NUM_THREADS'])")
    env = {k: v for k, v in os.environ.items()
           if k not in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")}
    for pkg in ("latticeimpact", "fem_reference", "validation.report"):
        out = subprocess.run([sys.executable, "-c", code.format(pkg=pkg)], env=env,
                             capture_output=True, text=True, timeout=120)
        assert out.stdout.split() == ["1", "1"], (pkg, out.stderr)
    out = subprocess.run([sys.executable, "-c", code.format(pkg="latticeimpact")],
                         env={**env, "OPENBLAS_NUM_THREADS": "2"}, capture_output=True,
                         text=True, timeout=120)
    assert out.stdout.split() == ["2", "1"], out.stderr
