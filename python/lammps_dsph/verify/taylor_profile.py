"""Final profiles r(z) of Taylor rods: measured (examples/taylor-bar/measured-profiles.csv), computed from a
dump (slices of thickness dz, radius the outer envelope max |(x, y) - axis| + dx/2 or sqrt(V / (pi dz))), and the
profile error E = int |r_c - r_m| dz / int r_m dz over [0, max(L_c, L_m)].  Lengths in mm, dumps in m."""

from __future__ import annotations

import argparse
import csv
import os
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from ..dumps import read_frame
from ..session import repo_root
from .common import decorate, pyplot, save

PROBE_HEIGHTS_MM: tuple[float, ...] = (0.0, 2.0, 5.0, 10.0)


@dataclass(frozen=True)
class Profile:
    """A rod profile: radius r_mm at heights z_mm above the impact face; the rod ends at
    length_mm (the rear face)."""

    z_mm: np.ndarray
    r_mm: np.ndarray
    length_mm: float
    label: str = ""

    def radius(self, z_mm: np.ndarray) -> np.ndarray:
        """r(z): linear between points, constant to the face and to the rear, 0 beyond."""
        z = np.asarray(z_mm, dtype=float)
        r = np.interp(z, self.z_mm, self.r_mm)  # np.interp holds the end values
        return np.where((z < 0.0) | (z > self.length_mm), 0.0, r)


def load_measured(material: str, path: str | None = None) -> Profile:
    """The measured profile of a material ('copper' or 'steel') from the CSV file."""
    z: list[float] = []
    r: list[float] = []
    with open(path or os.path.join(repo_root(), "examples", "taylor-bar", "measured-profiles.csv")) as fh:
        rows = csv.DictReader(line for line in fh if not line.startswith("#"))
        for row in rows:
            if row["material"] == material:
                z.append(float(row["z_mm"]))
                r.append(float(row["r_mm"]))
    if not z:
        raise ValueError(f"no measured profile for {material!r}")
    zz, rr = np.array(z), np.array(r)
    if np.any(np.diff(zz) <= 0):
        raise ValueError(f"measured z of {material!r} must increase")
    return Profile(z_mm=zz, r_mm=rr, length_mm=float(zz[-1]), label=f"measured ({material})")


def read_positions(path: str) -> np.ndarray:
    """x, y, z of the last frame of a LAMMPS text dump (dump/write_dump custom)."""
    frame = read_frame(path)
    missing = [c for c in ("x", "y", "z") if c not in frame]
    if missing:
        raise ValueError(f"{path}: the dump needs columns x y z, has {list(frame)}")
    return np.column_stack([frame[c] for c in ("x", "y", "z")])


def simulated_profile(positions: np.ndarray, dx: float, method: str = "max", dz: float | None = None,
                      axis: tuple[float, float] | None = None, scale: float = 1e3,
                      label: str = "computed") -> Profile:
    """The profile of a rod of particles of spacing dx (positions and dx in the dump's
    units; ``scale`` converts them to mm)."""
    if method not in ("max", "area"):
        raise ValueError(f"method must be 'max' or 'area', got {method!r}")
    pos = np.asarray(positions, dtype=float)
    dz = dx if dz is None else dz
    cx, cy = (float(np.mean(pos[:, 0])), float(np.mean(pos[:, 1]))) if axis is None else axis
    rad = np.hypot(pos[:, 0] - cx, pos[:, 1] - cy)
    face = float(np.min(pos[:, 2])) - 0.5 * dx
    length = float(np.max(pos[:, 2])) + 0.5 * dx - face
    nslice = max(1, int(np.ceil(length / dz - 1e-9)))
    k = np.minimum(((pos[:, 2] - face) / dz).astype(int), nslice - 1)
    lo_cell, hi_cell = pos[:, 2] - face - 0.5 * dx, pos[:, 2] - face + 0.5 * dx
    z_mid, r_out = [], []
    for s in range(nslice):
        bottom, top = s * dz, min((s + 1) * dz, length)
        mine = k == s
        if not np.any(mine):
            continue
        z_mid.append(0.5 * (bottom + top))
        if method == "max":
            r_out.append(float(np.max(rad[mine])) + 0.5 * dx)
        else:
            overlap = np.clip(np.minimum(hi_cell, top) - np.maximum(lo_cell, bottom), 0.0, None)
            r_out.append(float(np.sqrt(np.sum(overlap) * dx * dx / (np.pi * (top - bottom)))))
    return Profile(z_mm=scale * np.array(z_mid), r_mm=scale * np.array(r_out), length_mm=scale * length,
                   label=label)


@dataclass
class ProfileError:
    """The profile error and the radius errors (computed - measured, mm) at probe heights."""

    error: float
    length_computed_mm: float
    length_measured_mm: float
    radius_errors_mm: dict[float, float] = field(default_factory=dict)
    radius_rel_errors: dict[float, float] = field(default_factory=dict)

    def summary(self) -> dict[str, object]:
        return {"profile_error": self.error, "length_computed_mm": self.length_computed_mm,
                "length_measured_mm": self.length_measured_mm,
                "radius_errors_mm": {f"{z:g}": v for z, v in self.radius_errors_mm.items()},
                "radius_rel_errors": {f"{z:g}": v for z, v in self.radius_rel_errors.items()}}


def profile_error(computed: Profile, measured: Profile, cells: int = 40000,
                  probes: Sequence[float] = PROBE_HEIGHTS_MM) -> ProfileError:
    """E on a grid of 'cells' panels plus every profile point and both rod ends."""
    top = max(computed.length_mm, measured.length_mm)
    nodes = np.concatenate([np.linspace(0.0, top, cells + 1), computed.z_mm, measured.z_mm,
                            [computed.length_mm, measured.length_mm]])
    z = np.unique(nodes[(nodes >= 0.0) & (nodes <= top)])
    # both curves are linear inside each panel and each rod end is a node, so the
    # midpoint rule is exact except in the few panels where r_c - r_m changes sign
    mid, width = 0.5 * (z[1:] + z[:-1]), np.diff(z)
    rc, rm = computed.radius(mid), measured.radius(mid)
    err = float(np.sum(np.abs(rc - rm) * width) / np.sum(rm * width))
    res = ProfileError(error=err, length_computed_mm=computed.length_mm, length_measured_mm=measured.length_mm)
    for zp in probes:
        rc_z, rm_z = float(computed.radius(np.array(zp))), float(measured.radius(np.array(zp)))
        res.radius_errors_mm[zp] = rc_z - rm_z
        res.radius_rel_errors[zp] = (rc_z - rm_z) / rm_z if rm_z > 0 else float("nan")
    return res


def compare_dump(dump: str, material: str, dx: float, method: str = "max",
                 measured_path: str | None = None) -> tuple[Profile, Profile, ProfileError]:
    """Read a final dump, build its profile and compare it with the measured one."""
    measured = load_measured(material, measured_path)
    computed = simulated_profile(read_positions(dump), dx, method=method,
                                 label=f"computed ({method}, dx {1e3 * dx:g} mm)")
    return computed, measured, profile_error(computed, measured)


def plot_profiles(computed: Sequence[Profile], measured: Profile, path: str, title: str = "") -> None:
    """Computed profiles (steps at their slice radii) over the measured one (points and line)."""
    fig, ax = pyplot().subplots(figsize=(5.5, 6.5))
    zm = np.linspace(0.0, measured.length_mm, 400)
    ax.plot(measured.radius(zm), zm, "k-", lw=1.4, label=measured.label)
    ax.plot(measured.r_mm, measured.z_mm, "ko", ms=4)
    for prof in computed:
        z = np.concatenate([[0.0], prof.z_mm, [prof.length_mm]])
        r = np.concatenate([[prof.r_mm[0]], prof.r_mm, [prof.r_mm[-1]]])
        ax.plot(r, z, "-", lw=1.1, label=prof.label)
    decorate(ax, "r (mm)", "z above the impact face (mm)", title, fontsize=9)
    ax.set_xlim(left=0.0)
    ax.set_ylim(bottom=0.0)
    ax.set_aspect("equal")
    ax.legend(fontsize=7, loc="upper right")
    fig.tight_layout()
    save(fig, path, 130)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("dump")
    parser.add_argument("--material", required=True, choices=("copper", "steel"))
    parser.add_argument("--dx", type=float, required=True, help="particle spacing of the run (m)")
    parser.add_argument("--method", default="max", choices=("max", "area"))
    parser.add_argument("--plot", default="")


def job(args: argparse.Namespace) -> int:
    computed, measured, err = compare_dump(args.dump, args.material, args.dx, args.method)
    print(f"L_f computed {err.length_computed_mm:.3f} mm, measured {err.length_measured_mm:.3f} mm")
    print(f"profile error {err.error:.4f}")
    for z, d in err.radius_errors_mm.items():
        print(f"  r(z = {z:g} mm): computed - measured = {d:+.3f} mm ({100 * err.radius_rel_errors[z]:+.1f} %)")
    if args.plot:
        plot_profiles([computed], measured, args.plot)
    return 0
