"""LAMMPS: a scene as a LAMMPS data file and input (``python -m latticeimpact export
--format lammps``), and running that input through LAMMPS's Python module.

The export runs the impact as this project does, with velocity Verlet (LAMMPS's ``fix nve``
is the same kick-drift-kick step):

- ``units lj``, ``dimension 2``, ``boundary s s p``, ``atom_style bond``; one atom per
  particle (id = system index + 1) with the same positions, velocities and masses;
- every spring as its own ``bond_style class2`` type with r0 its rest length, K2 = ka/2,
  K3 = 0 and K4 = kb/4: exactly V = ka x^2/2 + kb x^4/4;
- the contact as ``pair_style table spline`` between the disk-surface and wall-top atom types
  only (every other type pair is ``none`` and excluded from the neighbour list), tabulating
  the shifted-force exponential of :func:`latticeimpact.physics.contact_pair` at
  ``TABLE_POINTS`` points from half the closest approach that the initial energy allows up
  to r_c;
- fixed particles in no integrated group;
- the stop rule of :mod:`latticeimpact.impl_numba.driver` on the same clock, every ``record_every``
  steps: the run stops when no pair is inside r_c after a contact and the disk moves away
  (``separated``), when the disk has left the wall sideways (``slid_off``), when its centre
  of mass falls a radius below the wall's bottom (``punched_through``), or when the energy
  error passes the bound (``diverged``).  A rigid disk's separation is tested at every step,
  as the driver tests it.  The first and last steps with a pair inside r_c are found at
  every step, as here.

The last line LAMMPS prints is ``latticeimpact: status=... steps=... cor=... mu=...
contact_duration=...``, with this project's definitions.  A rigid disk is LAMMPS's
``fix rigid/nve single`` on the disk's atoms (which have no bonds then).
"""

from __future__ import annotations

import ctypes
import os
import re
import sys
import time
from pathlib import Path

import numpy as np

from latticeimpact.model.numerics import Numerics, plan
from latticeimpact.physics import closest_approach, contact_pair, exp_contact

TABLE_POINTS = 20000
"""Points of the contact table (a spline in LAMMPS).  The COR agrees with this project's to
~1e-13 at 20000 (measured by ``python -m validation.against_lammps``)."""

# atom types
DISK, DISK_SURFACE, WALL, WALL_TOP, FIXED, FIXED_TOP = 1, 2, 3, 4, 5, 6


def atom_types(system) -> np.ndarray:
    """The LAMMPS atom type of every particle (1-based, see the module constants)."""
    t = np.full(system.n, WALL, dtype=np.int64)
    t[: system.nd] = DISK
    t[system.surf_d] = DISK_SURFACE
    fixed = np.ones(system.n, dtype=bool)
    fixed[system.mobile] = False
    t[fixed] = FIXED
    top = np.zeros(system.n, dtype=bool)
    top[system.surf_w] = True
    t[top & ~fixed] = WALL_TOP
    t[top & fixed] = FIXED_TOP
    return t


def _g(x) -> str:
    return repr(float(x))


def write_data(system, path):
    """The LAMMPS data file: atoms, velocities, masses and one class2 bond type per spring."""
    types = atom_types(system)
    nb = len(system.bi)
    lo, hi = system.pos0.min(axis=0) - 1.0, system.pos0.max(axis=0) + 1.0
    mass = {t: float(system.mass[types == t][0]) for t in range(1, 7) if np.any(types == t)}
    lines = [f"latticeimpact export: {system.scene.name}, seed {system.scene.seed}", "",
             f"{system.n} atoms", f"{nb} bonds", "6 atom types", f"{max(nb, 1)} bond types", "",
             f"{_g(lo[0])} {_g(hi[0])} xlo xhi", f"{_g(lo[1])} {_g(hi[1])} ylo yhi",
             "-0.5 0.5 zlo zhi", "", "Masses", ""]
    lines += [f"{t} {_g(mass.get(t, 1.0))}" for t in range(1, 7)]
    lines += ["", "Bond Coeffs # class2", ""]
    lines += [f"{k + 1} {_g(system.rest[k])} {_g(system.ka[k] / 2)} 0.0 {_g(system.kb[k] / 4)}"
              for k in range(nb)]
    lines += ["", "Atoms # bond", ""]
    body = (np.arange(system.n) >= system.nd).astype(int) + 1     # molecule: 1 disk, 2 wall
    lines += [f"{i + 1} {body[i]} {types[i]} {_g(x)} {_g(y)} 0.0"
              for i, (x, y) in enumerate(system.pos0)]
    lines += ["", "Velocities", ""]
    lines += [f"{i + 1} {_g(vx)} {_g(vy)} 0.0" for i, (vx, vy) in enumerate(system.vel0)]
    lines += ["", "Bonds", ""]
    lines += [f"{k + 1} {k + 1} {system.bi[k] + 1} {system.bj[k] + 1}" for k in range(nb)]
    Path(path).write_text("\n".join(lines) + "\n")


def write_table(system, path, points=TABLE_POINTS):
    """The contact pair ``U_s(r)``, ``-dU_s/dr`` on ``points`` points up to r_c."""
    c = system.scene.contact
    law = exp_contact(c.A, c.lam, c.rc)
    r_lo = 0.5 * closest_approach(system.kinetic_energy0, law) or 0.05 * c.lam
    r = np.linspace(r_lo, c.rc, points)
    u, f = contact_pair(r, law)
    u[-1] = f[-1] = 0.0                  # exactly 0 at the cutoff
    rows = "\n".join(f"{k + 1} {_g(r[k])} {_g(u[k])} {_g(f[k])}" for k in range(points))
    Path(path).write_text(f"# latticeimpact contact: shifted-force A exp(-r/lam), A = "
                          f"{_g(c.A)}, lam = {_g(c.lam)}, rc = {_g(c.rc)}\n\nCONTACT\n"
                          f"N {points} R {_g(r_lo)} {_g(c.rc)}\n\n{rows}\n")
    return r_lo


def _setup(system, numerics, table_points) -> str:
    """The input's set-up: the system, the contact, the groups, the integration and dt."""
    scene = system.scene
    rc = scene.contact.rc
    skin = numerics.skin if numerics.skin is not None else 0.3 * rc
    pairs = [(a, b) for a in range(1, 7) for b in range(a, 7)]
    keep = {(DISK_SURFACE, WALL_TOP), (DISK_SURFACE, FIXED_TOP)}
    exclude = " ".join(f"exclude type {a} {b}" for a, b in pairs if (a, b) not in keep)
    angle = scene.impact.angle_deg
    if system.rigid:        # the disk as one body (its bonds are not in the data file)
        fixes = (f"group wmobile type {WALL} {WALL_TOP}\nfix step wmobile nve\n"
                 "fix body disk rigid/nve single")
    else:
        fixes = "fix step mobile nve"
    return f"""# latticeimpact export: {scene.name}, seed {scene.seed}, angle {angle:g} deg,
# speed {scene.impact.speed:g} c, {scene.disk.model} disk, velocity Verlet at
# dt = {numerics.dt!r} R/c; units: R, m, c
units lj
dimension 2
boundary s s p
atom_style bond
atom_modify map array
bond_style class2
read_data data.impact
pair_style hybrid table spline {table_points}
pair_coeff * * none
pair_coeff {DISK_SURFACE} {WALL_TOP} table contact.table CONTACT {rc!r}
pair_coeff {DISK_SURFACE} {FIXED_TOP} table contact.table CONTACT {rc!r}
neighbor {skin!r} bin
neigh_modify every 1 delay 0 check yes {exclude}
group disk type {DISK} {DISK_SURFACE}
group dsurf type {DISK_SURFACE}
group wtop type {WALL_TOP} {FIXED_TOP}
group mobile type {DISK} {DISK_SURFACE} {WALL} {WALL_TOP}
{fixes}
fix flat all enforce2d
timestep {numerics.dt!r}
"""


def input_script(system, numerics, every, max_steps, table_points=TABLE_POINTS,
                 lean=False) -> str:
    """The LAMMPS input that runs the impact with this project's stop rule.  ``lean``: look
    for contact pairs on the record clock only, not at every step (the contact duration is
    then resolved to ``every`` steps; the COR, mu and the step count are unchanged); a rigid
    disk's separation is tested at every step, so its pairs are looked for at every step."""
    scene = system.scene
    contact_every = every if lean and scene.disk.model != "rigid" else 1
    rc = scene.contact.rc
    floor = -scene.disk.radius
    end_test = ("# a rigid disk's separation, at every step as in the driver\n"
                "fix end all halt 1 v_separated != 0 error continue\n"
                if scene.disk.model == "rigid" else "")
    return _setup(system, numerics, table_points) + f"""
# the contact: the closest disk-wall pair inside rc, every {contact_every} step(s)
compute pl all pair/local dist
compute dmin all reduce min c_pl inputs local
variable first equal "(c_dmin < {rc!r}) * step + (c_dmin >= {rc!r}) * 1e15"
variable last equal "(c_dmin < {rc!r}) * step - (c_dmin >= {rc!r})"
compute pe all pe
compute ke all ke
variable etot equal "c_pe + c_ke"
thermo {every}
thermo_style custom step c_pe c_ke c_dmin
thermo_modify norm no
run 0
variable e0 equal $(v_etot:%.17g)
variable ke0 equal $(c_ke:%.17g)
variable vx0 equal $(vcm(disk,x):%.17g)
variable vy0 equal $(vcm(disk,y):%.17g)
fix cfirst all vector {contact_every} v_first
fix clast all vector {contact_every} v_last
# the stop rule, on the record clock: 4 diverged, 3 punched through, 1 separated, 2 slid off
variable away equal "(max(f_clast) >= 0) && (c_dmin >= {rc!r})"
variable beyond equal "(bound(dsurf,xmin) > bound(wtop,xmax) + {rc!r}) || &
                       (bound(dsurf,xmax) < bound(wtop,xmin) - {rc!r})"
variable separated equal "v_away && vcm(disk,y) > 0"
variable code equal "ternary(abs(v_etot - v_e0) > {numerics.energy_bound!r} * v_ke0, 4, &
                     ternary(xcm(disk,y) < {floor!r}, 3, &
                     ternary(v_away && vcm(disk,y) > 0, 1, ternary(v_away && v_beyond, 2, 0))))"
fix stop all halt {every} v_code != 0 error continue
{end_test}run {max_steps}
variable final equal $(v_code)
variable steps equal step
variable cor equal "-vcm(disk,y) / v_vy0"
variable mu equal "abs(vcm(disk,x) - v_vx0) / abs(vcm(disk,y) - v_vy0)"
variable duration equal "(max(f_clast) - min(f_cfirst)) * dt"
print "latticeimpact: status=${{final}} steps=${{steps}} cor=$(v_cor:%.17g) &
mu=$(v_mu:%.17g) contact_duration=$(v_duration:%.17g)"
"""


def bare_script(system, numerics, steps, table_points=TABLE_POINTS) -> str:
    """The LAMMPS input for timing: ``steps`` steps with the stop known in advance, no
    per-step compute, thermo output only at the run's ends, LAMMPS's default atom sorting;
    then the disk's COR and mu after those steps."""
    return _setup(system, numerics, table_points) + f"""thermo 0
variable vx0 equal $(vcm(disk,x):%.17g)
variable vy0 equal $(vcm(disk,y):%.17g)
run {int(steps)}
variable cor equal "-vcm(disk,y) / v_vy0"
variable mu equal "abs(vcm(disk,x) - v_vx0) / abs(vcm(disk,y) - v_vy0)"
print "latticeimpact: status=0 steps={int(steps)} cor=$(v_cor:%.17g) mu=$(v_mu:%.17g) &
contact_duration=nan"
"""


def export_plan(scene, numerics):
    """The run :func:`export` writes, or ``ValueError`` if LAMMPS cannot run it (bond-bending
    springs, a scheme other than Verlet) or it is refused anyway (an unstable dt, a run past
    its budget): checked before anything is written."""
    if scene.disk.material.k_theta or scene.wall.material.k_theta:
        raise ValueError("bond-bending springs cannot be exported to LAMMPS: its angle styles "
                         "take the natural angle per angle type, and each angle of a random "
                         "lattice has its own; use --angular-ratio 0")
    numerics = numerics or Numerics()
    if numerics.integrator != "verlet":
        raise ValueError(f"LAMMPS runs velocity Verlet only (fix nve); got integrator "
                         f"{numerics.integrator!r}: use --integrator verlet")
    return plan(scene, numerics)


def export(scene, numerics, out, lean=False, bare_steps=None) -> dict:
    """Write ``data.impact``, ``contact.table`` and ``in.impact`` into ``out``; return what
    was written and the numbers the run uses (``lean``: see :func:`input_script`;
    ``bare_steps``: the timing input of :func:`bare_script` instead).  A rigid disk becomes
    LAMMPS's ``fix rigid/nve single`` (the same body: its particles' mass and moment of
    inertia, no springs)."""
    p = export_plan(scene, numerics)
    system, numerics = p.system, p.numerics
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    every, max_steps = numerics.record_every, p.max_steps
    write_data(system, out / "data.impact")
    r_lo = write_table(system, out / "contact.table")
    (out / "in.impact").write_text(
        bare_script(system, numerics, bare_steps) if bare_steps is not None
        else input_script(system, numerics, every, max_steps, lean=lean))
    return {"directory": str(out), "files": ["data.impact", "contact.table", "in.impact"],
            "dt": numerics.dt, "check_every": every, "max_steps": max_steps,
            "table_points": TABLE_POINTS, "table_r_min": r_lo, "atoms": system.n,
            "bonds": len(system.bi)}


def lammps_module():
    """LAMMPS's Python module, or None.  The PyPI wheel links MPICH, which its ``mpi`` extra
    installs into the environment's ``lib``; it is loaded first so that the module finds it."""
    lib = Path(sys.prefix) / "lib" / "libmpi.so.12"
    if lib.exists():
        ctypes.CDLL(str(lib), mode=ctypes.RTLD_GLOBAL)
    try:
        import lammps                 # the optional 'lammps' extra
    except (ImportError, OSError):
        return None
    return lammps


def run_lammps(directory) -> dict:
    """Run ``in.impact`` in ``directory``; return its result line as a dict, and the time."""
    lammps = lammps_module()
    if lammps is None:
        raise RuntimeError("LAMMPS's Python module is not importable: pip install -e "
                           "'.[lammps]'")
    log = Path(directory) / "log.lammps"
    cwd = os.getcwd()
    try:
        os.chdir(directory)
        lmp = lammps.lammps(cmdargs=["-log", str(log), "-screen", "none", "-nocite"])
        t = time.perf_counter()
        lmp.file("in.impact")
        elapsed = time.perf_counter() - t
        lmp.close()
    finally:
        os.chdir(cwd)
    line = [x for x in log.read_text().splitlines() if x.startswith("latticeimpact:")][-1]
    out = dict(re.findall(r"(\w+)=(\S+)", line))
    status = {0: "capped", 1: "separated", 2: "slid_off", 3: "punched_through", 4: "diverged"}
    return {"status": status[int(float(out["status"]))], "steps": int(out["steps"]),
            "cor": float(out["cor"]), "mu": float(out["mu"]),
            "contact_duration": float(out["contact_duration"]), "time_s": elapsed}
