"""The verification jobs of SPH-DSPH: the paper's cases, the exact problems, the
stability table, the Taylor bar, the report and the benchmarks (``python -m lammps_dsph
JOB``; ``python -m lammps_dsph --help`` lists them)."""
