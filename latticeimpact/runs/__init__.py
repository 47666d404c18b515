"""What is done with a scene: one impact (:mod:`.simulate`), the statics of a lattice
(:mod:`.statics`), many impacts (:mod:`.sweep`), the calibration of the speed
(:mod:`.calibrate`) and the benchmark (:mod:`.bench`).  Library functions only: the command
line lives in :mod:`latticeimpact.cli`."""
