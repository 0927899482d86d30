#!/usr/bin/env python3
"""The benchmark (lammps_dsph.verify.bench): ``python bench/bench.py [options]`` is
``python -m lammps_dsph bench [options]``; see ``--help``."""

from __future__ import annotations

import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "python"))

from lammps_dsph.__main__ import main

if __name__ == "__main__":
    sys.exit(main(["bench", *sys.argv[1:]]))
