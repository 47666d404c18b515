"""Files and other codes: a run as ParaView and CSV files (:mod:`.io`, which also holds the
file checks and the CSV and atomic writes of the rest of the package), and LAMMPS
(:mod:`.lammps`: the export of a scene, and running it)."""
