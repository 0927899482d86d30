"""Taylor-rod profiles: the reader, the slice radius and the profile error on synthetic
rods whose answers are known."""

from __future__ import annotations

import numpy as np
import pytest

from lammps_dsph.verify.taylor_profile import (
    Profile,
    load_measured,
    plot_profiles,
    profile_error,
    read_positions,
    simulated_profile,
)


def _lattice_rod(shape: Profile, dx: float) -> np.ndarray:
    """Cell centres (m) of a simple cubic lattice of spacing dx (m) whose cells lie in the
    solid of revolution r <= shape(z) (mm), rod from z = 0 to shape.length_mm."""
    rmax = 1e-3 * float(np.max(shape.r_mm))
    i = np.arange(-int(rmax / dx) - 1, int(rmax / dx) + 1) + 0.5
    k = np.arange(int(np.floor(1e-3 * shape.length_mm / dx))) + 0.5
    X, Y, Z = np.meshgrid(i * dx, i * dx, k * dx, indexing="ij")
    pts = np.column_stack([X.ravel(), Y.ravel(), Z.ravel()])
    r = np.hypot(pts[:, 0], pts[:, 1])
    inside = r <= 1e-3 * shape.radius(1e3 * pts[:, 2])
    return pts[inside]


def _write_dump(path, pts: np.ndarray) -> None:
    with open(path, "w") as fh:
        fh.write(f"ITEM: TIMESTEP\n820\nITEM: NUMBER OF ATOMS\n{len(pts)}\n")
        fh.write("ITEM: BOX BOUNDS ss ss ss\n-1 1\n-1 1\n0 1\n")
        fh.write("ITEM: ATOMS id x y z vx vy vz c_solid[8] c_solid[9] c_solid[10]\n")
        for n, (x, y, z) in enumerate(pts, start=1):
            fh.write(f"{n} {x:.10g} {y:.10g} {z:.10g} 0 0 0 1e8 0.5 300\n")


def test_measured_profiles_load():
    cu, st = load_measured("copper"), load_measured("steel")
    assert cu.length_mm == pytest.approx(16.205) and st.length_mm == pytest.approx(22.496)
    assert len(cu.z_mm) == 16 and len(st.z_mm) == 12
    assert cu.r_mm[0] == pytest.approx(6.842) and st.r_mm[-1] == pytest.approx(3.810)
    with pytest.raises(ValueError):
        load_measured("brass")


def test_error_of_analytic_profiles():
    """Known answers without any lattice: radius scaled by 1.1 -> E = 0.1; a cylinder
    cut shorter -> E = the missing fraction of the length."""
    cu = load_measured("copper")
    wide = Profile(cu.z_mm, 1.1 * cu.r_mm, cu.length_mm)
    assert profile_error(wide, cu).error == pytest.approx(0.1, rel=1e-9)
    assert profile_error(cu, cu).error == 0.0
    cyl = Profile(np.array([0.0, 20.0]), np.array([4.0, 4.0]), 20.0)
    short = Profile(np.array([0.0, 15.0]), np.array([4.0, 4.0]), 15.0)
    assert profile_error(short, cyl).error == pytest.approx(0.25, rel=1e-9)
    # a longer computed rod: the extra area over the measured area
    assert profile_error(cyl, short).error == pytest.approx(5.0 / 15.0, rel=1e-9)
    res = profile_error(wide, cu)
    assert res.radius_errors_mm[0.0] == pytest.approx(0.1 * 6.842)
    assert res.radius_rel_errors[5.0] == pytest.approx(0.1)


def test_lattice_rod_of_the_measured_shape(tmp_path):
    """A rod of the measured copper shape sampled on lattices (D0/dx = 8, 16, 30): the
    area method is within 0.03 at every dx; the envelope (max + dx/2, the default)
    overshoots by up to dx/2 and its error falls with dx."""
    cu = load_measured("copper")
    env = {}
    for dx in (9.525e-4, 4.7625e-4, 2.5e-4):
        pts = _lattice_rod(cu, dx)
        path = tmp_path / f"rod{dx}.dump"
        _write_dump(path, pts)
        got = read_positions(str(path))
        assert got.shape == pts.shape and np.allclose(got, pts)
        area = profile_error(simulated_profile(got, dx, method="area"), cu)
        assert area.error < 0.03
        # the lattice rod's length is that of the whole cells below L_f
        assert abs(area.length_computed_mm - cu.length_mm) <= 1e3 * dx
        assert abs(area.radius_errors_mm[10.0]) < 0.5e3 * dx
        envelope = profile_error(simulated_profile(got, dx, method="max"), cu)
        env[dx] = envelope
        assert 0.0 < envelope.radius_errors_mm[10.0] < 1e3 * dx
    assert env[2.5e-4].error < env[9.525e-4].error < 0.08


def test_scaled_lattice_rod_gives_the_scale_error():
    """The same rod with radii 20 % larger: E = 0.2 within the lattice error of the
    previous test."""
    cu = load_measured("copper")
    dx = 2.5e-4
    fat = Profile(cu.z_mm, 1.2 * cu.r_mm, cu.length_mm)
    pts = _lattice_rod(fat, dx)
    assert profile_error(simulated_profile(pts, dx, method="area"), cu).error == pytest.approx(0.2, abs=0.02)
    assert profile_error(simulated_profile(pts, dx, method="max"), cu).error == pytest.approx(0.2, abs=0.04)


def test_off_axis_rod_is_centred():
    cyl = Profile(np.array([0.0, 10.0]), np.array([3.0, 3.0]), 10.0)
    dx = 2.5e-4
    pts = _lattice_rod(cyl, dx) + np.array([2e-3, -1e-3, 0.0])
    prof = simulated_profile(pts, dx)
    assert profile_error(prof, cyl).error < 0.03
    with pytest.raises(ValueError):
        simulated_profile(pts, dx, method="mean")


def test_plot(tmp_path):
    cu = load_measured("copper")
    dx = 1e-3
    prof = simulated_profile(_lattice_rod(cu, dx), dx)
    out = tmp_path / "p.png"
    plot_profiles([prof], cu, str(out), title="lattice rod")
    assert out.stat().st_size > 1000
