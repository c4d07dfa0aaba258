"""The 6-DOF kernel against physics: RK4 order, energy, symmetry, an independent RHS, bump stops."""

import numpy as np
import pytest

from batsusp.analysis.simulation import simulate
from batsusp.inputs.records import load_input, sine, zero
from batsusp.model import kernel
from batsusp.model.design import compile_design

from conftest import make_design
from reference_model import reference_rhs, reference_rk4


def asymmetric_stacked(**extra):
    """Stacked, isolators off-symmetric, silicone and linear stops on all four groups."""
    bumps = {
        "x": {"material": "HT-1250", "sheets": 3, "sheet_thickness_in": 0.125, "area_in2": 10, "points": [2, 9, 15], "engage_frac": 0.4},
        "y": {"material": "linear", "stiffness_n_m": 2.0e6, "zeta": 0.07, "points": [1, 12, 26], "engage_frac": 0.5},
        "top": {"material": "linear", "stiffness_n_m": 5.0e5, "points": [1, 5, 30], "engage_frac": 0.3},
        "bottom": {"material": "HT-820", "sheets": 2, "sheet_thickness_in": 0.25, "area_in2": 15, "points": [7, 14, 22, 25], "engage_frac": 0.6},
    }
    kw = dict(isolator={"part": "M6-130-10", "points": [1, 2, 5, 26, 28, 29, 30]}, bump_stops=bumps)
    kw.update(extra)
    return make_design(**kw)


def free_energy(design, res):
    """Spring energy (bilinear vertical spring about the unloaded point) plus kinetic energy."""
    a = res.arrays
    k = np.array([kernel.iso_mode(a.isolators, m)[0] for m in kernel.ISO_MODES])  # x, y, comp, tension
    d = design.d_static_m
    s = res.iso_defl_m[:, :, 2]
    dz = s - d
    vz = np.where(s >= 0, 0.5 * k[2] * dz**2, 0.5 * k[2] * d**2 + 0.5 * k[3] * s**2 - k[2] * d * s)
    v = (0.5 * k[0] * res.iso_defl_m[:, :, 0] ** 2 + 0.5 * k[1] * res.iso_defl_m[:, :, 1] ** 2 + vz).sum(axis=1)
    lx, ly, lz = design.size_m
    j = design.mass_kg / 12 * np.array([ly**2 + lz**2, lx**2 + lz**2, lx**2 + ly**2])
    t = 0.5 * design.mass_kg * (res.states[:, 6:9] ** 2).sum(1) + 0.5 * (j * res.states[:, 9:12] ** 2).sum(1)
    return t + v


def undamped_stacked(tension_lbf_in=None):
    part = {"kv_comp_lbf_in": 2500, "ks_comp_lbf_in": 1575, "ks_shear_lbf_in": 500, "kv_shear_lbf_in": 800,
            "max_comp_in": 0.55, "max_shear_in": 0.59, "load_min_lbf": 125, "load_max_lbf": 215}
    if tension_lbf_in is not None:
        part["ks_tension_lbf_in"] = tension_lbf_in
    return make_design(drop=("bump_stops",), isolator={"part": part, "points": [1, 2, 4, 5, 26, 27, 29, 30]},
                       damping={"constant_zeta": 0.0})


def test_energy_is_conserved_without_damping_stops_or_input():
    """Micro-amplitude translation and rotation: the small-angle kinematics (Eq 5-12, 5-21..23)
    satisfy Ṙ = R·[ω]× only to first order in the angles, so energy drifts in proportion to
    the amplitude; at 1e-7 m and 1e-6 rad that drift is far below 1e-6."""
    design = undamped_stacked()
    x0 = np.array([2e-7, -1e-7, 1e-7, 1e-6, -7e-7, 5e-7, 0, 0, 0, 0, 0, 0])
    res = simulate(design, zero(length_s=2.0, sample_rate_hz=2000.0), x0=x0)
    e = free_energy(design, res)
    assert np.abs(e - e[0]).max() / e[0] < 1e-6
    assert np.abs(res.states[:, 3:6]).max() > 1e-7  # it really rotates


def test_energy_conserved_across_the_bilinear_knee():
    """Tension stiffness ≠ compression: the energy conserved is that of the continuous bilinear
    spring about the unloaded point (docs/model.md §3); the printed Eq 5-26 jumps at s = 0 and
    would conserve another potential. RK4 loses order at the knee, hence 32 substeps."""
    design = undamped_stacked(tension_lbf_in=800)
    design.substeps = 32
    x0 = np.zeros(12)
    x0[2] = -3 * design.d_static_m  # starts deep in tension
    res = simulate(design, zero(length_s=2.0, sample_rate_hz=2000.0), x0=x0)
    assert res.iso_defl_m[:, :, 2].min() < 0 < res.iso_defl_m[:, :, 2].max()
    e = free_energy(design, res)
    assert np.abs(e - e[0]).max() / e[0] < 1e-6


def test_rk4_error_falls_sixteenfold_when_the_step_halves():
    design = asymmetric_stacked(bump_stops={}, damping={"constant_zeta": 0.03})
    x0 = np.array([4e-4, -3e-4, 2e-4, 2e-3, -1e-3, 1.5e-3, 0, 0, 0, 0, 0, 0])
    inp = zero(length_s=0.5, sample_rate_hz=400.0)
    runs = {}
    for sub in (1, 2, 64):
        design.substeps = sub
        runs[sub] = simulate(design, inp, x0=x0).states
    err1 = np.abs(runs[1] - runs[64]).max()
    err2 = np.abs(runs[2] - runs[64]).max()
    assert 14.0 <= err1 / err2 <= 18.0


def test_symmetric_single_battery_never_rotates_under_three_axis_input():
    design = make_design("single_F.yaml")
    inp = load_input("severe_shock")
    assert (np.abs(inp.accel_g).max(axis=0) > 5).all()
    res = simulate(design, inp)
    assert (res.bump_pen_m > 0).any()  # stops engaged too
    assert np.abs(res.states[:, 3:6]).max() < 1e-12
    assert np.abs(res.states[:, 9:12]).max() < 1e-10


def _states(design, rng, n=40):
    eng = design.travel_m()
    xs = []
    for _ in range(n):
        x = np.zeros(12)
        x[0:3] = rng.uniform(-1.3, 1.3, 3) * eng[:3]
        x[3:6] = rng.uniform(-0.02, 0.02, 3)
        x[6:9] = rng.uniform(-0.5, 0.5, 3)
        x[9:12] = rng.uniform(-2, 2, 3)
        xs.append(x)
    return xs


@pytest.mark.parametrize("stiffness_set", ["shock", "vibration"])
def test_kernel_rhs_equals_independent_numpy_rhs(stiffness_set):
    design = asymmetric_stacked()
    arrays = compile_design(design, stiffness_set)
    rng = np.random.default_rng(7)
    engaged = 0
    xdot = np.empty(12)
    force = np.empty(3)
    nobump = compile_design(asymmetric_stacked(bump_stops={}), stiffness_set)
    for x in _states(design, rng):
        u = rng.uniform(-300, 300, 3)
        kernel.rhs(x, u, *arrays.kernel_args(), xdot, force)
        ref, ref_force = reference_rhs(x, u, design, stiffness_set)
        scale = np.abs(ref).max()
        assert np.abs(xdot - ref).max() <= 1e-10 * scale
        assert np.abs(force - ref_force).max() <= 1e-10 * np.abs(ref_force).max()
        f0 = np.empty(3)
        kernel.rhs(x, u, *nobump.kernel_args(), np.empty(12), f0)
        engaged += not np.allclose(f0, force)
    assert engaged >= 20  # the comparison really exercised the stops


def test_rhs_shortcuts_change_nothing():
    """Near rest every isolator is in its common regime and no stop is near: the kernel skips
    the per-isolator loop and whole faces of stops on the strength of bounding boxes. The
    result must equal the independent RHS there, and the bounds must hold for every point."""
    design = asymmetric_stacked()
    arrays = compile_design(design, "shock")
    sums, faces = kernel.design_aux(arrays.body, arrays.iso_pos_m, arrays.bumps)
    assert faces.shape[0] == 6  # one per face carrying stops
    rng = np.random.default_rng(11)
    eng = design.travel_m()
    xdot, force = np.empty(12), np.empty(3)
    skipped = faces_skipped = 0
    for scale in (0.02, 0.2, 0.6, 1.2):
        for _ in range(25):
            x = np.zeros(12)
            x[0:3] = rng.uniform(-scale, scale, 3) * eng[:3]
            x[3:6] = rng.uniform(-0.02, 0.02, 3) * scale
            x[6:12] = rng.uniform(-0.5, 0.5, 6) * scale
            u = rng.uniform(-300, 300, 3)
            kernel.rhs(x, u, *arrays.kernel_args(), xdot, force)
            ref, ref_force = reference_rhs(x, u, design, "shock")
            assert np.abs(xdot - ref).max() <= 1e-10 * np.abs(ref).max()
            rot = kernel.rotation(x[3], x[4], x[5])
            lim_x, lim_y, s_lo, s_hi = kernel.isolator_bounds(x, rot, arrays.body, sums[0])
            defl = np.empty((1, arrays.iso_pos_m.shape[0], 3))
            kernel.point_deflections(x[None], arrays.iso_pos_m, defl)
            s_iso = defl[0, :, 2] + design.d_static_m
            tol = kernel.BOUND_MARGIN_M  # a bound can be tight (a corner of the box is a point)
            assert np.abs(defl[0, :, 0]).max() <= lim_x + tol and np.abs(defl[0, :, 1]).max() <= lim_y + tol
            assert s_lo - tol <= s_iso.min() and s_iso.max() <= s_hi + tol
            brk = arrays.body["breakpoint_frac"] * np.array([kernel.iso_mode(arrays.isolators, m)[3]
                                                             for m in kernel.ISO_MODES])
            skipped += bool(lim_x < brk[0] and lim_y < brk[1] and 0 <= s_lo and s_hi < brk[2])
            bumps = arrays.bumps
            bd = np.empty((1, bumps.shape[0], 3))
            kernel.point_deflections(x[None], arrays.bump_pos_m, bd)
            axis = bumps["axis"]
            pen = bumps["sigma"] * bd[0, np.arange(axis.size), axis] - bumps["engage_m"]
            for face in faces:
                if kernel.face_clear(x, rot, face):
                    faces_skipped += 1
                    assert (pen[face["start"]:face["stop"]] <= 0).all()
    assert skipped >= 20 and faces_skipped > 100  # both shortcuts were taken


def test_trajectory_equals_independent_rk4():
    design = asymmetric_stacked()
    inp = load_input("severe_shock")
    n = 500  # 0.25 s, through the first impact
    u = inp.accel_m_s2[100:100 + n]
    from batsusp.inputs.records import TrayInput

    short = TrayInput("cut", u, inp.sample_rate_hz, "shock")
    res = simulate(design, short)
    ref = reference_rk4(np.zeros(12), u, inp.dt_s, design, "shock")
    assert (res.bump_pen_m > 0).any()
    scale = np.abs(ref).max(axis=0)
    assert (np.abs(res.states - ref) <= 1e-9 * scale + 1e-18).all()


# --------------------------------------------------------------------------- bump stops

def _one_group_design(group, **spec):
    base = {"points": [1, 5, 26, 30] if group in ("top", "bottom", "y") else [1, 5, 11, 15], "engage_frac": 0.5}
    base.update(spec)
    return make_design(bump_stops={group: base})


def _bump_force(design, x):
    arrays = compile_design(design, "shock")
    with_f, without_f = np.empty(3), np.empty(3)
    kernel.rhs(x, np.zeros(3), *arrays.kernel_args(), np.empty(12), with_f)
    bare = compile_design(make_design(bump_stops={}), "shock")
    kernel.rhs(x, np.zeros(3), *bare.kernel_args(), np.empty(12), without_f)
    return with_f - without_f


SILICONE = {"material": "HT-1250", "sheets": 2, "sheet_thickness_in": 0.125, "area_in2": 10}


@pytest.mark.parametrize("group,axis,sign", [("x", 0, 1), ("x", 0, -1), ("y", 1, 1), ("y", 1, -1), ("bottom", 2, 1), ("top", 2, -1)])
def test_no_force_before_engage_and_push_after(group, axis, sign):
    design = _one_group_design(group, **SILICONE)
    engage = design.engage_m(group)
    x = np.zeros(12)
    x[axis] = sign * engage * 0.999
    x[6 + axis] = sign * 0.3  # moving toward the stop
    assert np.all(_bump_force(design, x) == 0.0)
    x[axis] = sign * engage * 1.2
    f = _bump_force(design, x)
    assert -sign * f[axis] > 0  # pushes back toward equilibrium
    assert np.all(np.delete(f, axis) == 0.0)


@pytest.mark.parametrize("spec", [SILICONE, {"material": "linear", "stiffness_n_m": 1e6}])
def test_a_stop_never_pulls(spec):
    design = _one_group_design("bottom", **spec)
    x = np.zeros(12)
    x[2] = design.engage_m("bottom") * 1.05  # just engaged…
    x[8] = -5.0  # …and leaving fast: the damper alone would pull
    assert np.all(_bump_force(design, x) == 0.0)
    x[8] = -0.001
    assert _bump_force(design, x)[2] < 0


def test_force_scales_with_area_and_strain_with_sheets():
    x = np.zeros(12)
    base = _one_group_design("bottom", **SILICONE)
    e = 0.004  # m past engage
    x[2] = base.engage_m("bottom") + e
    f1 = _bump_force(base, x)[2]
    f2 = _bump_force(_one_group_design("bottom", **{**SILICONE, "area_in2": 20}), x)[2]
    assert f2 == pytest.approx(2 * f1, rel=1e-12)
    # two sheets at penetration e strain like one sheet at e/2 (Eq 4-12..4-15)
    one = _one_group_design("bottom", **{**SILICONE, "sheets": 1})
    x1 = x.copy()
    x1[2] = one.engage_m("bottom") + e / 2
    assert _bump_force(one, x1)[2] == pytest.approx(f1, rel=1e-12)
    # and with velocity the damper of a 2-sheet stack is that of one sheet over 2 (Eq 4-16)
    xv, xv1 = x.copy(), x1.copy()
    xv[8] = xv1[8] = 0.2
    damp2 = _bump_force(base, xv)[2] - f1
    damp1 = _bump_force(one, xv1)[2] - f1
    assert damp2 == pytest.approx(damp1 / 2, rel=1e-9)


def test_sine_steady_state_is_periodic():
    """A linear design driven by a sine settles to the forcing period (sanity of the input path)."""
    design = make_design("single_F.yaml", drop=("bump_stops",), damping={"constant_zeta": 0.1})
    inp = sine(axis="x", amplitude_g=0.2, freq_hz=20.0, length_s=3.0, sample_rate_hz=2000.0)
    res = simulate(design, inp)
    x = res.states[:, 0]
    period = 100  # samples
    assert np.abs(x[-period:] - x[-2 * period:-period]).max() < 1e-4 * np.abs(x[-period:]).max()


def test_design_values_hold_every_record_field_in_order():
    """The kernel's integration loop reads a design's constants from value tuples built by hand
    from its records (kernel._values): every field, by name, in the records' order."""
    from numba import njit

    arrays = compile_design(asymmetric_stacked(), "shock")
    sums, _ = kernel.design_aux(arrays.body, arrays.iso_pos_m, arrays.bumps)
    values = njit(lambda b, i, s: kernel._values(b, i, s))(arrays.body, arrays.isolators, sums[0])
    for record, vals in zip((arrays.body, arrays.isolators, sums[0]), values):
        assert vals._fields == record.dtype.names
        assert tuple(vals) == tuple(record[f] for f in record.dtype.names)
