"""Where the compiled plugin lives (the ``lammps.plugins`` entry point)."""

from __future__ import annotations

import os
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    import argparse

PLUGIN_FILE = "dsphplugin.so"


def plugin_dir() -> str:
    """Directory holding dsphplugin.so; LAMMPS auto-loads ``*plugin.so`` from it."""
    override = os.environ.get("DSPH_PLUGIN_DIR")
    if override:
        return override
    return os.path.join(os.path.dirname(os.path.abspath(__file__)), "plugin")


def plugin_path() -> str:
    """Full path of dsphplugin.so, for ``plugin load``."""
    return os.path.join(plugin_dir(), PLUGIN_FILE)


def job(args: argparse.Namespace) -> int:
    """Print the plugin directory (python -m lammps_dsph plugin-dir)."""
    print(plugin_dir())
    return 0
