"""SPH-DSPH: discontinuous SPH for solids, as a LAMMPS plugin.

The package for users:

- ``lammps_dsph.plugin``: where dsphplugin.so is (the ``lammps.plugins`` entry point,
  so ``import lammps`` and ``lmp`` find the styles with no ``plugin load``);
- ``lammps_dsph.session``: ``open_lammps()``, a LAMMPS with the styles in this process,
  and ``run_lmp()``, a child ``lmp`` (under mpiexec for several ranks);
- ``lammps_dsph.runs``: ``run_deck()``, a deck run to a ``Run`` (log, thermo tables,
  result lines, history, dumps; a stopped run is a record, never an exception), and
  ``lammps_dsph.inprocess``: ``run_inprocess()``, a deck in this process with a
  measurement of the live state;
- ``lammps_dsph.dumps``: reading dumps and fix ave/time histories;
- ``lammps_dsph.schemes``: the named schemes of examples/common/in.schemes.

The verification jobs are in ``lammps_dsph.verify``; ``python -m lammps_dsph --help``
lists every job.  Importing this package is cheap: ``import lammps`` imports it
through the entry point.
"""

__version__ = "0.1.0"
