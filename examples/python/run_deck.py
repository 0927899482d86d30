#!/usr/bin/env python3
"""The user-facing Python package in one page: the plugin, a LAMMPS with the styles in
this process, the scheme table, and the run layer (a deck in a child ``lmp``, its log,
thermo table, time history and final dump).

    .venv/bin/python examples/python/run_deck.py [--out DIR]

Runs case 1 of the paper (examples/steel-aluminium-140: steel onto aluminium at
140 m/s, 1400 steps) with two named schemes and prints what each run returned.
"""

from __future__ import annotations

import argparse
import os
import tempfile

import numpy as np

from lammps_dsph import schemes
from lammps_dsph.dumps import read_frame
from lammps_dsph.inprocess import Session, run_inprocess
from lammps_dsph.plugin import plugin_path
from lammps_dsph.runs import run_deck
from lammps_dsph.session import open_lammps

HERE = os.path.dirname(os.path.abspath(__file__))
DECK = os.path.join(HERE, os.pardir, "steel-aluminium-140", "in.steel-aluminium-140")
BARS = os.path.join(HERE, os.pardir, "bars", "in.bars")
# the columns of the deck's fix ave/time history.txt
HISTORY = ("step", "v_striker", "v_target", "gap", "A_sxx", "A_exx", "A_p", "A_Y", "A_e", "etotal")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=tempfile.mkdtemp(prefix="dsph-example-"), help="folder of the runs' files")
    args = parser.parse_args()

    # 1. the plugin: `import lammps` finds it through the lammps.plugins entry point
    print(f"plugin: {plugin_path()}")
    lmp = open_lammps()            # a lammps.lammps in this process, MPICH loaded first
    print(f"pair_style sph/solid available: {bool(lmp.has_style('pair', 'sph/solid'))}")
    lmp.close()

    # 2. the scheme table of examples/common/in.schemes (-var scheme NAME of the decks)
    table = schemes.load()
    for name in ("paper_sph", "dsph"):
        print(f"scheme {name}: {table.label(name)}: {table[name].keywords or '(the package defaults)'}")

    # 3. the run layer: the deck in a child lmp, its files in --out/<scheme>
    for name in ("paper_sph", "dsph", "nonesuch"):
        run = run_deck(DECK, {"scheme": name}, out_dir=os.path.join(args.out, name), history=HISTORY,
                       label=table.label(name) if name in table else name)
        if not run.completed:        # a stopped run is a record, never an exception
            print(f"{name}: stopped: {run.error}")
            continue
        thermo = run.thermo[-1]      # the last thermo table of the log, columns by header
        final = read_frame(os.path.join(run.out_dir, "final.dump"))   # the same frame as run.final
        striker = final["type"] == 1
        print(f"{run.label}: {run.steps} steps of {run.atoms} atoms in {run.time:.2f} s (loop time); "
              f"last thermo step {int(thermo['Step'][-1])}; steel velocity {run.last('v_striker'):.2f} m/s; "
              f"steel max |rho/rho0 - 1| {np.max(np.abs(final['c_solid[20]'][striker])):.2e}; log {run.log}")

    # 4. a deck in this process (examples/bars: it sets the bars up, the measurement runs
    #    them), with a measurement of the live state: the striker's mean velocity
    def striker_velocity(session: Session) -> float:
        session.run(300)
        return float(np.mean(session.atoms("v")[session.atoms("type") == 1, 0]))

    bars = run_inprocess(BARS, {"n": 50, "scheme": "dsph"}, striker_velocity, label="bars")
    print(f"in process: {bars.atoms} atoms, {bars.steps} steps in {bars.time:.2f} s, striker at "
          f"{bars.value():.3f} m/s")

if __name__ == "__main__":
    main()
