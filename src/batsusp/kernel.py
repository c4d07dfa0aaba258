"""The numba kernels: the 6-DOF right-hand side and the fixed-step RK4 integrator.

Knows nothing of YAML, catalogues or pandas: it takes flat arrays built by
:func:`batsusp.design.compile_design` and returns arrays. Layout (SI):

``params`` (6,)
    ``[m, Jx, Jy, Jz, D_static, breakpoint_frac]``
``iso_pos`` (n_iso, 3)
    isolator attachment points, body frame.
``iso_props`` (4, 4)
    rows ``x, y, comp, tension``; columns ``k, c_low, c_high, rated travel``.
``bump_pos`` (n_bump, 3)
    bump stop element points, body frame.
``bump_props`` (n_bump, 8)
    ``[axis, sigma, engage, a1, a2, a3, c, stack_thickness]``: spring force
    ``a1·e + a2·e² + a3·e³`` at penetration ``e`` (silicone Eq 4-7 rewritten in metres; linear
    stop a1 = k), damper ``c``; stack thickness 0 marks a linear stop.

State ``x = [Dx, Dy, Dz, φ, θ, ψ, Ḋx, Ḋy, Ḋz, p, q, r]`` (MODEL_NOTES §1).
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange

#: let LLVM fuse multiply-adds (and nothing else): the same code runs simulate and the sweep,
#: so both give the same numbers; results move by rounding only (~1e-16 relative per operation)
FAST = {"contract"}

P_MASS, P_JX, P_JY, P_JZ, P_DSTATIC, P_BREAK = range(6)
I_K, I_CLO, I_CHI, I_TRAVEL = range(4)
B_AXIS, B_SIGMA, B_ENGAGE, B_A1, B_A2, B_A3, B_C, B_THICK = range(8)
N_PARAMS, N_ISO_PROPS, N_BUMP_PROPS = 6, 4, 8


@njit(cache=True, inline="always", fastmath=FAST)
def rotation(phi, th, psi):
    """Small-angle 3-2-1 rotation body→tray, Eq 5-12, as its nine entries (row major)."""
    return (1.0, phi * th - psi, th + phi * psi,
            psi, phi * th * psi + 1.0, th * psi - phi,
            -th, phi, 1.0)


@njit(cache=True, inline="always", fastmath=FAST)
def rotation_rate(phi, th, psi, dphi, dth, dpsi):
    """Time derivative of Eq 5-12, Eq 5-18, row major."""
    return (0.0, phi * dth + th * dphi - dpsi, dth + phi * dpsi + psi * dphi,
            dpsi, phi * psi * dth + phi * th * dpsi + th * psi * dphi, th * dpsi + psi * dth - dphi,
            -dth, dphi, 0.0)


@njit(cache=True, inline="always", fastmath=FAST)
def euler_rates(phi, th, p, q, r):
    """Eq 5-21..5-23 (small-angle Euler kinematics)."""
    return p + q * phi * th + r * th, q - r * phi, q * phi + r


@njit(cache=True, inline="always", fastmath=FAST)
def body_moment(rot, px, py, pz, gx, gy, gz):
    """Moment r × (Rᵀ·F) of a tray-axis force F at body point r (Eq 5-47)."""
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = rot
    bx = r00 * gx + r10 * gy + r20 * gz
    by = r01 * gx + r11 * gy + r21 * gz
    bz = r02 * gx + r12 * gy + r22 * gz
    return py * bz - pz * by, pz * bx - px * bz, px * by - py * bx


@njit(cache=True, inline="always", fastmath=FAST)
def rhs(x, u, params, iso_pos, iso_props, bump_pos, bump_props, xdot, force):
    """ẋ of the 6-DOF model at state ``x`` and tray acceleration ``u`` (m/s², tray axes).

    Writes ``xdot`` (12,) and ``force`` (3,): the total suspension force on the battery in tray
    axes, so that ``force / m`` is the battery's absolute acceleration (Eq 5-48).
    """
    m = params[P_MASS]
    jx = params[P_JX]
    jy = params[P_JY]
    jz = params[P_JZ]
    dstat = params[P_DSTATIC]
    brk = params[P_BREAK]
    phi, th, psi = x[3], x[4], x[5]
    p, q, r = x[9], x[10], x[11]
    dphi, dth, dpsi = euler_rates(phi, th, p, q, r)
    rot = rotation(phi, th, psi)
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = rot
    d00, d01, d02, d10, d11, d12, d20, d21, d22 = rotation_rate(phi, th, psi, dphi, dth, dpsi)
    fx = 0.0
    fy = 0.0
    fz = 0.0
    tx = 0.0
    ty = 0.0
    tz = 0.0
    for i in range(iso_pos.shape[0]):
        px, py, pz = iso_pos[i, 0], iso_pos[i, 1], iso_pos[i, 2]
        # δ = D + (R − I)·r_i, δ̇ = Ḋ + Ṙ·r_i  (Eq 5-13..5-20)
        dx = x[0] + (r00 - 1.0) * px + r01 * py + r02 * pz
        dy = x[1] + r10 * px + (r11 - 1.0) * py + r12 * pz
        dz = x[2] + r20 * px + r21 * py + (r22 - 1.0) * pz
        vx = x[6] + d00 * px + d01 * py + d02 * pz
        vy = x[7] + d10 * px + d11 * py + d12 * pz
        vz = x[8] + d20 * px + d21 * py + d22 * pz
        # lateral pairs, Eq 5-24/5-25/5-28/5-29; ζ by |δ| against the mode's rated travel (Fig 4-5)
        c = iso_props[0, I_CLO] if abs(dx) < brk * iso_props[0, I_TRAVEL] else iso_props[0, I_CHI]
        gx = -iso_props[0, I_K] * dx - c * vx
        c = iso_props[1, I_CLO] if abs(dy) < brk * iso_props[1, I_TRAVEL] else iso_props[1, I_CHI]
        gy = -iso_props[1, I_K] * dy - c * vy
        # vertical: bilinear about the unloaded point, s = δz + D_static (MODEL_NOTES §3)
        s = dz + dstat
        if s >= 0.0:
            c = iso_props[2, I_CLO] if s < brk * iso_props[2, I_TRAVEL] else iso_props[2, I_CHI]
            gz = -iso_props[2, I_K] * dz - c * vz
        else:
            c = iso_props[3, I_CLO] if -s < brk * iso_props[3, I_TRAVEL] else iso_props[3, I_CHI]
            gz = -iso_props[3, I_K] * s + iso_props[2, I_K] * dstat - c * vz
        fx += gx
        fy += gy
        fz += gz
        mx, my, mz = body_moment(rot, px, py, pz, gx, gy, gz)
        tx += mx
        ty += my
        tz += mz
    for j in range(bump_pos.shape[0]):
        px, py, pz = bump_pos[j, 0], bump_pos[j, 1], bump_pos[j, 2]
        axis = int(bump_props[j, B_AXIS])
        sigma = bump_props[j, B_SIGMA]
        if axis == 0:
            da = x[0] + (r00 - 1.0) * px + r01 * py + r02 * pz
            va = x[6] + d00 * px + d01 * py + d02 * pz
        elif axis == 1:
            da = x[1] + r10 * px + (r11 - 1.0) * py + r12 * pz
            va = x[7] + d10 * px + d11 * py + d12 * pz
        else:
            da = x[2] + r20 * px + r21 * py + (r22 - 1.0) * pz
            va = x[8] + d20 * px + d21 * py + d22 * pz
        e = sigma * da - bump_props[j, B_ENGAGE]  # penetration, MODEL_NOTES §4
        if e <= 0.0:
            continue
        mag = e * (bump_props[j, B_A1] + e * (bump_props[j, B_A2] + e * bump_props[j, B_A3]))
        mag += bump_props[j, B_C] * sigma * va
        if mag <= 0.0:
            continue  # a stop pushes, never pulls
        g = -sigma * mag
        gx = g if axis == 0 else 0.0
        gy = g if axis == 1 else 0.0
        gz = g if axis == 2 else 0.0
        fx += gx
        fy += gy
        fz += gz
        mx, my, mz = body_moment(rot, px, py, pz, gx, gy, gz)
        tx += mx
        ty += my
        tz += mz
    xdot[0] = x[6]
    xdot[1] = x[7]
    xdot[2] = x[8]
    xdot[3] = dphi
    xdot[4] = dth
    xdot[5] = dpsi
    xdot[6] = fx / m - u[0]  # Eq 5-43 without the printed extra m
    xdot[7] = fy / m - u[1]
    xdot[8] = fz / m - u[2]
    xdot[9] = ((jy - jz) * q * r + tx) / jx  # Eq 5-44..5-46
    xdot[10] = ((jz - jx) * p * r + ty) / jy
    xdot[11] = ((jx - jy) * p * q + tz) / jz
    force[0] = fx
    force[1] = fy
    force[2] = fz


@njit(cache=True, inline="always", fastmath=FAST)
def deflection_along(x, rot, px, py, pz, axis):
    """Component ``axis`` of δ = D + (R − I)·r at body point r."""
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = rot
    if axis == 0:
        return x[0] + (r00 - 1.0) * px + r01 * py + r02 * pz
    if axis == 1:
        return x[1] + r10 * px + (r11 - 1.0) * py + r12 * pz
    return x[2] + r20 * px + r21 * py + (r22 - 1.0) * pz


@njit(cache=True, inline="always", fastmath=FAST)
def update_probes(x, probe_pos, probe_as, probe_max):
    """Track max σ·δ_axis of probe points over every state the integrator evaluates.

    Probes let a stops-free run prove that a stop would never have engaged (vibration reuse):
    ``probe_as[j] = (axis, sigma)``.
    """
    if probe_pos.shape[0] == 0:
        return
    rot = rotation(x[3], x[4], x[5])
    for j in range(probe_pos.shape[0]):
        v = probe_as[j, 1] * deflection_along(x, rot, probe_pos[j, 0], probe_pos[j, 1], probe_pos[j, 2],
                                              int(probe_as[j, 0]))
        if v > probe_max[j]:
            probe_max[j] = v


@njit(cache=True, inline="always", fastmath=FAST)
def rk4_step(x, u0, u1, h, substeps, params, iso_pos, iso_props, bump_pos, bump_props,
             k1, k2, k3, k4, tmp, um, fscratch, probe_pos, probe_as, probe_max):
    """Advance ``x`` in place over one input sample interval with ``substeps`` RK4 steps.

    On entry ``k1`` must hold ``rhs(x, u0)`` (the caller needs that force for its outputs).
    The input is linearly interpolated between the samples ``u0`` and ``u1`` (MODEL_NOTES §6).
    """
    hs = h / substeps
    for s in range(substeps):
        am = (s + 0.5) / substeps
        a1 = (s + 1.0) / substeps
        if s > 0:
            a0 = s / substeps
            for i in range(3):
                um[i] = u0[i] + a0 * (u1[i] - u0[i])
            rhs(x, um, params, iso_pos, iso_props, bump_pos, bump_props, k1, fscratch)
        update_probes(x, probe_pos, probe_as, probe_max)
        for i in range(3):
            um[i] = u0[i] + am * (u1[i] - u0[i])
        for i in range(12):
            tmp[i] = x[i] + 0.5 * hs * k1[i]
        update_probes(tmp, probe_pos, probe_as, probe_max)
        rhs(tmp, um, params, iso_pos, iso_props, bump_pos, bump_props, k2, fscratch)
        for i in range(12):
            tmp[i] = x[i] + 0.5 * hs * k2[i]
        update_probes(tmp, probe_pos, probe_as, probe_max)
        rhs(tmp, um, params, iso_pos, iso_props, bump_pos, bump_props, k3, fscratch)
        for i in range(3):
            um[i] = u0[i] + a1 * (u1[i] - u0[i])
        for i in range(12):
            tmp[i] = x[i] + hs * k3[i]
        update_probes(tmp, probe_pos, probe_as, probe_max)
        rhs(tmp, um, params, iso_pos, iso_props, bump_pos, bump_props, k4, fscratch)
        for i in range(12):
            x[i] += hs / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])


@njit(cache=True, inline="always")
def _rk4_scratch():
    """k1..k4, the stage state, the interpolated input and two force vectors."""
    return (np.empty(12), np.empty(12), np.empty(12), np.empty(12), np.empty(12), np.empty(3), np.empty(3),
            np.empty(3))


@njit(cache=True, fastmath=FAST)
def integrate(x0, u, dt, substeps, params, iso_pos, iso_props, bump_pos, bump_props, states, forces):
    """Integrate over every sample of ``u`` (n, 3); fills ``states`` (n, 12) and ``forces`` (n, 3).

    Row k holds the state at sample k and the suspension force there. ``x0`` is the state at
    sample 0; call again with the last state to continue (blocks for a progress bar).
    """
    n = u.shape[0]
    x = x0.copy()
    k1, k2, k3, k4, tmp, um, f, fs = _rk4_scratch()
    no_pos = np.zeros((0, 3))
    no_as = np.zeros((0, 2))
    no_max = np.zeros(0)
    for k in range(n):
        rhs(x, u[k], params, iso_pos, iso_props, bump_pos, bump_props, k1, f)
        states[k, :] = x
        forces[k, :] = f
        if k < n - 1:
            rk4_step(x, u[k], u[k + 1], dt, substeps, params, iso_pos, iso_props, bump_pos, bump_props,
                     k1, k2, k3, k4, tmp, um, fs, no_pos, no_as, no_max)
    return x


@njit(cache=True, fastmath=FAST)
def point_deflections(states, pts, out):
    """Deflection δ = D + (R − I)·r (tray axes) of body points ``pts`` (p, 3) for every state.

    ``out`` has shape (n, p, 3).
    """
    for k in range(states.shape[0]):
        r00, r01, r02, r10, r11, r12, r20, r21, r22 = rotation(states[k, 3], states[k, 4], states[k, 5])
        for i in range(pts.shape[0]):
            px, py, pz = pts[i, 0], pts[i, 1], pts[i, 2]
            out[k, i, 0] = states[k, 0] + (r00 - 1.0) * px + r01 * py + r02 * pz
            out[k, i, 1] = states[k, 1] + r10 * px + (r11 - 1.0) * py + r12 * pz
            out[k, i, 2] = states[k, 2] + r20 * px + r21 * py + (r22 - 1.0) * pz


@njit(cache=True, fastmath=FAST)
def body_accel(states, accel_tray, out):
    """Battery acceleration in body axes, Rᵀ·a (MODEL_NOTES §5, Eq 5-49 with Rᵀ)."""
    for k in range(states.shape[0]):
        r00, r01, r02, r10, r11, r12, r20, r21, r22 = rotation(states[k, 3], states[k, 4], states[k, 5])
        ax, ay, az = accel_tray[k, 0], accel_tray[k, 1], accel_tray[k, 2]
        out[k, 0] = r00 * ax + r10 * ay + r20 * az
        out[k, 1] = r01 * ax + r11 * ay + r21 * az
        out[k, 2] = r02 * ax + r12 * ay + r22 * az


# --------------------------------------------------------------------------- batched sweep kernel

G_M_S2 = 9.81  # the same g as batsusp.units, for outputs in g

#: indices of the per-design metric vector ``scalars`` of :func:`sweep_batch`
(M_PEAK_X, M_PEAK_Y, M_PEAK_Z, M_ISO_X, M_ISO_Y, M_ISO_COMP, M_ISO_TENS,
 M_CX_MAX, M_CX_MIN, M_CY_MAX, M_CY_MIN, M_CZ_MAX, M_CZ_MIN, M_CONTACT) = range(14)
N_SCALARS = 14


@njit(cache=True, inline="always", fastmath=FAST)
def _srs_axis(x0, x1, x2, b0, b1, b2, a1, a2, y1, y2, peak):
    """One sample of the ramp-invariant SRS recursion ``y0 = b0 x0 + b1 x1 + b2 x2 - a1 y1 - a2 y2``
    for every natural frequency of one axis, tracking max |y|; a plain loop over frequencies."""
    for j in range(b0.shape[0]):
        y0 = b0[j] * x0 + b1[j] * x1 + b2[j] * x2 - a1[j] * y1[j] - a2[j] * y2[j]
        y2[j] = y1[j]
        y1[j] = y0
        peak[j] = max(peak[j], abs(y0))


@njit(cache=True, inline="always", fastmath=FAST)
def _srs_sample(g, coef, xs, ys, peak):
    """Advance the SRS filters of the three axes by one sample of ``g`` (3,), tracking peaks.

    ``coef`` (5, nf) holds b0, b1, b2, a1, a2 (:func:`batsusp.analysis.srs_coefficients`);
    ``xs`` (3, 2) the last two inputs per axis, ``ys`` (3, 2, nf) the last two outputs.
    """
    for c in range(3):
        _srs_axis(g[c], xs[c, 0], xs[c, 1], coef[0], coef[1], coef[2], coef[3], coef[4], ys[c, 0], ys[c, 1], peak[c])
        xs[c, 1] = xs[c, 0]
        xs[c, 0] = g[c]


@njit(cache=True, inline="always", fastmath=FAST)
def _sample_metrics(x, force, params, iso_pos, bump_pos, bump_props, corners, scalars, pen_max, g):
    """Fold the outputs at one sample into the running metrics (the same formulas as simulate)."""
    rot = rotation(x[3], x[4], x[5])
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = rot
    m = params[P_MASS]
    ax, ay, az = force[0] / m, force[1] / m, force[2] / m
    g[0] = (r00 * ax + r10 * ay + r20 * az) / G_M_S2  # body axes, Rᵀ·F/m
    g[1] = (r01 * ax + r11 * ay + r21 * az) / G_M_S2
    g[2] = (r02 * ax + r12 * ay + r22 * az) / G_M_S2
    for c in range(3):
        if abs(g[c]) > scalars[M_PEAK_X + c]:
            scalars[M_PEAK_X + c] = abs(g[c])
    dstat = params[P_DSTATIC]
    for i in range(iso_pos.shape[0]):
        px, py, pz = iso_pos[i, 0], iso_pos[i, 1], iso_pos[i, 2]
        dx = x[0] + (r00 - 1.0) * px + r01 * py + r02 * pz
        dy = x[1] + r10 * px + (r11 - 1.0) * py + r12 * pz
        s = x[2] + r20 * px + r21 * py + (r22 - 1.0) * pz + dstat
        scalars[M_ISO_X] = max(scalars[M_ISO_X], abs(dx))
        scalars[M_ISO_Y] = max(scalars[M_ISO_Y], abs(dy))
        scalars[M_ISO_COMP] = max(scalars[M_ISO_COMP], s)
        scalars[M_ISO_TENS] = max(scalars[M_ISO_TENS], -s)
    for i in range(8):
        px, py, pz = corners[i, 0], corners[i, 1], corners[i, 2]
        dx = x[0] + (r00 - 1.0) * px + r01 * py + r02 * pz
        dy = x[1] + r10 * px + (r11 - 1.0) * py + r12 * pz
        dz = x[2] + r20 * px + r21 * py + (r22 - 1.0) * pz
        scalars[M_CX_MAX] = max(scalars[M_CX_MAX], dx)
        scalars[M_CX_MIN] = min(scalars[M_CX_MIN], dx)
        scalars[M_CY_MAX] = max(scalars[M_CY_MAX], dy)
        scalars[M_CY_MIN] = min(scalars[M_CY_MIN], dy)
        scalars[M_CZ_MAX] = max(scalars[M_CZ_MAX], dz)
        scalars[M_CZ_MIN] = min(scalars[M_CZ_MIN], dz)
    touching = False
    for j in range(bump_pos.shape[0]):
        e = bump_props[j, B_SIGMA] * deflection_along(x, rot, bump_pos[j, 0], bump_pos[j, 1], bump_pos[j, 2],
                                                      int(bump_props[j, B_AXIS])) - bump_props[j, B_ENGAGE]
        pen = max(e, 0.0)
        if pen > pen_max[j]:
            pen_max[j] = pen
        if pen > 0.0:
            touching = True
    if touching:
        scalars[M_CONTACT] += 1.0


@njit(cache=True, fastmath=FAST)
def run_design(u, dt, substeps, x0, params, iso_pos, iso_props, bump_pos, bump_props, corners,
               srs_coef, n_pad, probe_pos, probe_as,
               scalars, srs_peak, pen_max, probe_max, hist):
    """Integrate one design over the whole input, folding every metric in as it goes.

    No time history is stored unless ``hist`` has a row per sample (vibration isolation).
    """
    n = u.shape[0]
    x = x0.copy()
    k1, k2, k3, k4, tmp, um, f, fs = _rk4_scratch()
    g = np.empty(3)
    xs = np.zeros((3, 2))
    ys = np.zeros((3, 2, srs_coef.shape[1]))
    for c in range(scalars.shape[0]):
        scalars[c] = 0.0
    scalars[M_ISO_COMP] = -np.inf
    scalars[M_ISO_TENS] = -np.inf
    for c in range(3):
        scalars[M_CX_MAX + 2 * c] = -np.inf
        scalars[M_CX_MIN + 2 * c] = np.inf
    srs_peak[:, :] = 0.0
    pen_max[:] = 0.0
    probe_max[:] = -np.inf
    keep = hist.shape[0] == n
    for k in range(n):
        rhs(x, u[k], params, iso_pos, iso_props, bump_pos, bump_props, k1, f)
        _sample_metrics(x, f, params, iso_pos, bump_pos, bump_props, corners, scalars, pen_max, g)
        _srs_sample(g, srs_coef, xs, ys, srs_peak)
        if keep:
            hist[k, 0] = g[0]
            hist[k, 1] = g[1]
            hist[k, 2] = g[2]
        if k < n - 1:
            rk4_step(x, u[k], u[k + 1], dt, substeps, params, iso_pos, iso_props, bump_pos, bump_props,
                     k1, k2, k3, k4, tmp, um, fs, probe_pos, probe_as, probe_max)
    update_probes(x, probe_pos, probe_as, probe_max)
    g[0] = 0.0
    g[1] = 0.0
    g[2] = 0.0
    for k in range(n_pad):  # residual SRS: zeros after the record (analysis.srs, "total")
        _srs_sample(g, srs_coef, xs, ys, srs_peak)


@njit(cache=True, parallel=True, fastmath=FAST)
def sweep_batch(u, dt, substeps, x0, params, iso_pos, n_iso, iso_props, bump_pos, n_bump, bump_props, corners,
                srs_coef, n_pad, probe_pos, n_probe, probe_as,
                scalars, srs_peak, pen_max, probe_max, hist):
    """:func:`run_design` for every design of a padded batch, designs spread over threads.

    Per design d: ``x0[d]``, ``params[d]``, the first ``n_iso[d]`` rows of ``iso_pos[d]``, the
    first ``n_bump[d]`` of ``bump_pos[d]``/``bump_props[d]``, ``corners[d]``; outputs
    ``scalars[d]`` (see ``M_*``), ``srs_peak[d]`` (3, nf), ``pen_max[d]`` (n_bump), ``probe_max[d]``
    and, when ``hist.shape[1] == len(u)``, ``hist[d]`` (n, 3) body accelerations in g.
    """
    for d in prange(x0.shape[0]):
        run_design(u, dt, substeps, x0[d], params[d], iso_pos[d, :n_iso[d]], iso_props[d],
                   bump_pos[d, :n_bump[d]], bump_props[d, :n_bump[d]], corners[d],
                   srs_coef, n_pad, probe_pos[d, :n_probe[d]], probe_as[d, :n_probe[d]],
                   scalars[d], srs_peak[d], pen_max[d, :n_bump[d]], probe_max[d, :n_probe[d]], hist[d])
