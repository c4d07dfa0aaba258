"""Designs in SIMD lanes: a prototype of the right-hand side and RK4 step for L designs at once
(issue 18's lane route), timed against the kernel's own scalar path by ``benchmarks/kernel.py``.

Test support, like ``kernel_parts.py``: it calls the kernel's internals on purpose. Not used by
the package; what it measured, and why it was not carried into the kernel, is in
benchmarks/README.md and docs/performance.md. Its states differ from the scalar path's in the
last bits through LLVM's multiply-add fusion alone: with ``fastmath={"contract"}`` removed from
both (``benchmarks/kernel.py``'s ``contract_off`` loads edited copies of this file and of the
kernel), they are bit-identical, and fusion off costs the kernel more than the lanes would win.

Layout: one flat float array ``W`` holds, for L = 8 lanes, row after row of L values (row r,
lane l at ``W[r * L + l]``): the state, the RK4 stage state, derivative and sum, the force and
moment accumulators, R − I and Ṙ, the travel maxima, the input, four isolators' points, then
the designs' constants. Every loop over the lanes reads and writes that one array at constant
offsets, the one form in which numba's LLVM vectorises a loop of 8 (it refuses run-time alias
checks below 16 iterations, and gathers any index it cannot prove affine). The isolators' points
live in ``P`` (4 rows per isolator: x, y, z, 1 for a real one, 0 for padding), copied four
isolators at a time into ``W`` (a copy of ≥ 16 elements may check aliasing at run time).
The regimes are selects, so every lane runs the same instructions; the isolator loop runs when
any lane needs it, and padded isolators add exactly nothing. The six stop faces' boxes sit at
fixed rows of ``W``; all six are checked in every lane in one loop, and a face that may touch
runs lane by lane with the kernel's scalar arithmetic. Not here: the per-sample metrics, the SRS
bank, probes, divergence, the block carry (what :func:`batsusp.model.kernel.sweep_batch` adds).
"""
import numpy as np
from numba import njit

from batsusp.model import kernel as K

#: designs per call (lanes): 8 doubles fill an AVX-512 register
L = 8
FAST = K.FAST
M = K.BOUND_MARGIN_M

# constant rows (per lane)
(C_DSTAT, C_INVM, C_INVJX, C_INVJY, C_INVJZ, C_JX, C_JY, C_JZ,
 C_KX, C_KY, C_KC, C_KT, C_CX, C_CY, C_CC, C_CTLO, C_CTHI, C_DCX, C_DCY, C_DCC, C_BX, C_BY, C_BC, C_BT,
 C_N, C_SX, C_SY, C_SZ, C_SXX, C_SXY, C_SXZ, C_SYY, C_SYZ, C_SZZ, C_CEX, C_CEY, C_CEZ, C_HX, C_HY, C_HZ) = range(161, 161 + 40)
N_C = 40

# work rows
R_X, R_TMP, R_K, R_ACC = 0, 12, 24, 36
R_F = 48  # fx fy fz wxx wxy wxz wyx wyy wyz wzx wzy wzz
R_ROT = 60  # 9 rows rot
R_DR = 69  # 9 rows rate
R_TR = 78  # travel maxima 4
R_U = 82  # input 3
R_PI = 85  # 16 rows: four isolators' points and weights
R_FC = 101  # 10 rows per stop face, six faces: box centre and half sizes, axis, sigma, engage distance, may touch
N_W = 161


#: isolators per pass of the lane loop (their accumulators stay in registers over the four)
G = 4


@njit(cache=True, inline="always", fastmath=FAST)
def iso_one(x, a, d, c, px, py, pz, real, acc, tr):
    """One isolator's departure from the common regime, branch free, the scalar kernel's arithmetic."""
    x0, x1, x2, x6, x7, x8 = x
    a00, r01, r02, r10, a11, r12, r20, r21, a22 = a
    d00, d01, d02, d10, d11, d12, d20, d21, d22 = d
    dstat, bx, by, bc, bt, dcx, dcy, dcc, cc, ctlo, cthi, dk = c
    fx, fy, fz, wxx, wxy, wxz, wyx, wyy, wyz, wzx, wzy, wzz = acc
    t0, t1, t2, t3 = tr
    dx = x0 + a00 * px + r01 * py + r02 * pz
    dy = x1 + r10 * px + a11 * py + r12 * pz
    s = x2 + r20 * px + r21 * py + a22 * pz + dstat
    adx, ady, ms = abs(dx), abs(dy), -s
    t0 = adx if real & (adx > t0) else t0
    t1 = ady if real & (ady > t1) else t1
    t2 = s if real & (s > t2) else t2
    t3 = ms if real & (ms > t3) else t3
    h = -dcx * (x6 + d00 * px + d01 * py + d02 * pz)
    on = real & (adx >= bx)
    fx, wxx, wxy, wxz = (fx + h if on else fx), (wxx + h * px if on else wxx), (wxy + h * py if on else wxy), (wxz + h * pz if on else wxz)
    h = -dcy * (x7 + d10 * px + d11 * py + d12 * pz)
    on = real & (ady >= by)
    fy, wyx, wyy, wyz = (fy + h if on else fy), (wyx + h * px if on else wyx), (wyy + h * py if on else wyy), (wyz + h * pz if on else wyz)
    vz = x8 + d20 * px + d21 * py + d22 * pz
    ct = ctlo if ms < bt else cthi
    hc = -dcc * vz
    ht = dk * s - (ct - cc) * vz
    h = hc if s >= 0.0 else ht
    on = real & ((s >= bc) | (s < 0.0))
    fz, wzx, wzy, wzz = (fz + h if on else fz), (wzx + h * px if on else wzx), (wzy + h * py if on else wzy), (wzz + h * pz if on else wzz)
    return (fx, fy, fz, wxx, wxy, wxz, wyx, wyy, wyz, wzx, wzy, wzz), (t0, t1, t2, t3)


@njit(cache=True, inline="always", fastmath=FAST)
def face_lane(W, xo, l, bumps, start, stop):
    """Lane ``l``'s stop elements ``start:stop`` (one face), the kernel's arithmetic, added to
    the lane's force and moment accumulators."""
    x0, x1, x2 = W[(xo + 0) * L + l], W[(xo + 1) * L + l], W[(xo + 2) * L + l]
    x6, x7, x8 = W[(xo + 6) * L + l], W[(xo + 7) * L + l], W[(xo + 8) * L + l]
    a_mat = (W[(R_ROT + 0) * L + l], W[(R_ROT + 1) * L + l], W[(R_ROT + 2) * L + l], W[(R_ROT + 3) * L + l],
             W[(R_ROT + 4) * L + l], W[(R_ROT + 5) * L + l], W[(R_ROT + 6) * L + l], W[(R_ROT + 7) * L + l],
             W[(R_ROT + 8) * L + l])
    d_mat = (W[(R_DR + 0) * L + l], W[(R_DR + 1) * L + l], W[(R_DR + 2) * L + l], W[(R_DR + 3) * L + l],
             W[(R_DR + 4) * L + l], W[(R_DR + 5) * L + l], W[(R_DR + 6) * L + l], W[(R_DR + 7) * L + l],
             W[(R_DR + 8) * L + l])
    for j in range(start, stop):
        bump = bumps[j]
        px, py, pz = bump.x_m, bump.y_m, bump.z_m
        axis = bump.axis
        sigma = bump.sigma
        e = sigma * K._along(x0, x1, x2, a_mat, px, py, pz, axis) - bump.engage_m
        if e <= 0.0:
            continue
        va = K._along(x6, x7, x8, d_mat, px, py, pz, axis)
        mag = e * (bump.a1_n_m + e * (bump.a2_n_m2 + e * bump.a3_n_m3))
        mag += bump.c_n_s_m * sigma * va
        if mag <= 0.0:
            continue
        g = -sigma * mag
        r = R_F + axis  # fx, fy or fz; its moment rows follow the nine w rows by axis
        W[r * L + l] += g
        W[(R_F + 3 + 3 * axis) * L + l] += g * px
        W[(R_F + 4 + 3 * axis) * L + l] += g * py
        W[(R_F + 5 + 3 * axis) * L + l] += g * pz


#: the stop faces a lane may carry (a box has six; :func:`lane_arrays` pads with faces that never touch)
N_FACES = 6


@njit(cache=True, inline="always", fastmath=FAST)
def face_clear_lane(W, l, x0, x1, x2, a00, r01, r02, r10, a11, r12, r20, r21, a22, fr):
    """:func:`batsusp.model.kernel.face_clear` in lane ``l`` for the face in rows ``fr`` … ``fr + 8``
    of ``W`` (box centre and half sizes, axis, sigma, engage distance); row ``fr + 9`` set to 1
    where the face may touch. Returns whether it may."""
    fcx, fcy, fcz = W[(fr + 0) * L + l], W[(fr + 1) * L + l], W[(fr + 2) * L + l]
    fhx, fhy, fhz = W[(fr + 3) * L + l], W[(fr + 4) * L + l], W[(fr + 5) * L + l]
    axis, sigma, engage = W[(fr + 6) * L + l], W[(fr + 7) * L + l], W[(fr + 8) * L + l]
    c0 = x0 + a00 * fcx + r01 * fcy + r02 * fcz
    c1 = x1 + r10 * fcx + a11 * fcy + r12 * fcz
    c2 = x2 + r20 * fcx + r21 * fcy + a22 * fcz
    e0 = 0.0 + abs(a00) * fhx + abs(r01) * fhy + abs(r02) * fhz
    e1 = 0.0 + abs(r10) * fhx + abs(a11) * fhy + abs(r12) * fhz
    e2 = 0.0 + abs(r20) * fhx + abs(r21) * fhy + abs(a22) * fhz
    centre = c0 if axis == 0.0 else (c1 if axis == 1.0 else c2)
    reach = e0 if axis == 0.0 else (e1 if axis == 1.0 else e2)
    touch = not (sigma * centre + reach + M < engage)
    W[(fr + 9) * L + l] = 1.0 if touch else 0.0
    return touch


@njit(cache=True, inline="always", fastmath=FAST)
def face_checks(W, xo):
    """:func:`face_clear_lane` for the six faces in every lane, in one loop (a loop per face is
    small enough that LLVM unrolls it before it could vectorise it); which faces any lane may touch."""
    h0 = h1 = h2 = h3 = h4 = h5 = False
    for l in range(L):
        x0, x1, x2 = W[(xo + 0) * L + l], W[(xo + 1) * L + l], W[(xo + 2) * L + l]
        a00, r01, r02 = W[(R_ROT + 0) * L + l], W[(R_ROT + 1) * L + l], W[(R_ROT + 2) * L + l]
        r10, a11, r12 = W[(R_ROT + 3) * L + l], W[(R_ROT + 4) * L + l], W[(R_ROT + 5) * L + l]
        r20, r21, a22 = W[(R_ROT + 6) * L + l], W[(R_ROT + 7) * L + l], W[(R_ROT + 8) * L + l]
        h0 |= face_clear_lane(W, l, x0, x1, x2, a00, r01, r02, r10, a11, r12, r20, r21, a22, R_FC)
        h1 |= face_clear_lane(W, l, x0, x1, x2, a00, r01, r02, r10, a11, r12, r20, r21, a22, R_FC + 10)
        h2 |= face_clear_lane(W, l, x0, x1, x2, a00, r01, r02, r10, a11, r12, r20, r21, a22, R_FC + 20)
        h3 |= face_clear_lane(W, l, x0, x1, x2, a00, r01, r02, r10, a11, r12, r20, r21, a22, R_FC + 30)
        h4 |= face_clear_lane(W, l, x0, x1, x2, a00, r01, r02, r10, a11, r12, r20, r21, a22, R_FC + 40)
        h5 |= face_clear_lane(W, l, x0, x1, x2, a00, r01, r02, r10, a11, r12, r20, r21, a22, R_FC + 50)
    return h0, h1, h2, h3, h4, h5


@njit(cache=True, inline="always", fastmath=FAST)
def rhs_lanes(W, P, FR, BM, xo, ko, n_iso, use_travel):
    """ẋ at the state in rows xo..xo+12 of W, written to rows ko..ko+12; input in R_U rows;
    the stop faces' boxes in rows ``R_FC`` on, their element runs in ``FR`` (L, n_faces, 2)
    of the lanes' :data:`~batsusp.model.kernel.BUMP` arrays ``BM`` (L, n_bump)."""
    need = False
    for l in range(L):
        x0, x1, x2 = W[(xo + 0) * L + l], W[(xo + 1) * L + l], W[(xo + 2) * L + l]
        phi, th, psi = W[(xo + 3) * L + l], W[(xo + 4) * L + l], W[(xo + 5) * L + l]
        x6, x7, x8 = W[(xo + 6) * L + l], W[(xo + 7) * L + l], W[(xo + 8) * L + l]
        p, q, r = W[(xo + 9) * L + l], W[(xo + 10) * L + l], W[(xo + 11) * L + l]
        dphi, dth, dpsi = K._euler_rates(phi, th, p, q, r)
        rot = K.rotation(phi, th, psi)
        r00, r01, r02, r10, r11, r12, r20, r21, r22 = rot
        a00, a11, a22 = r00 - 1.0, r11 - 1.0, r22 - 1.0
        d00, d01, d02, d10, d11, d12, d20, d21, d22 = K._rotation_rate(phi, th, psi, dphi, dth, dpsi)
        kx, ky, kc = W[C_KX * L + l], W[C_KY * L + l], W[C_KC * L + l]
        cx, cy, cc = W[C_CX * L + l], W[C_CY * L + l], W[C_CC * L + l]
        g0x = -kx * x0 - cx * x6
        g0y = -ky * x1 - cy * x7
        g0z = -kc * x2 - cc * x8
        m00, m01, m02 = -kx * a00 - cx * d00, -kx * r01 - cx * d01, -kx * r02 - cx * d02
        m10, m11, m12 = -ky * r10 - cy * d10, -ky * a11 - cy * d11, -ky * r12 - cy * d12
        m20, m21, m22 = -kc * r20 - cc * d20, -kc * r21 - cc * d21, -kc * a22 - cc * d22
        n, sx, sy, sz = W[C_N * L + l], W[C_SX * L + l], W[C_SY * L + l], W[C_SZ * L + l]
        sxx, sxy, sxz = W[C_SXX * L + l], W[C_SXY * L + l], W[C_SXZ * L + l]
        syy, syz, szz = W[C_SYY * L + l], W[C_SYZ * L + l], W[C_SZZ * L + l]
        W[(R_F + 0) * L + l] = n * g0x + m00 * sx + m01 * sy + m02 * sz
        W[(R_F + 1) * L + l] = n * g0y + m10 * sx + m11 * sy + m12 * sz
        W[(R_F + 2) * L + l] = n * g0z + m20 * sx + m21 * sy + m22 * sz
        W[(R_F + 3) * L + l] = g0x * sx + m00 * sxx + m01 * sxy + m02 * sxz
        W[(R_F + 4) * L + l] = g0x * sy + m00 * sxy + m01 * syy + m02 * syz
        W[(R_F + 5) * L + l] = g0x * sz + m00 * sxz + m01 * syz + m02 * szz
        W[(R_F + 6) * L + l] = g0y * sx + m10 * sxx + m11 * sxy + m12 * sxz
        W[(R_F + 7) * L + l] = g0y * sy + m10 * sxy + m11 * syy + m12 * syz
        W[(R_F + 8) * L + l] = g0y * sz + m10 * sxz + m11 * syz + m12 * szz
        W[(R_F + 9) * L + l] = g0z * sx + m20 * sxx + m21 * sxy + m22 * sxz
        W[(R_F + 10) * L + l] = g0z * sy + m20 * sxy + m21 * syy + m22 * syz
        W[(R_F + 11) * L + l] = g0z * sz + m20 * sxz + m21 * syz + m22 * szz
        W[(R_ROT + 0) * L + l] = a00
        W[(R_ROT + 1) * L + l] = r01
        W[(R_ROT + 2) * L + l] = r02
        W[(R_ROT + 3) * L + l] = r10
        W[(R_ROT + 4) * L + l] = a11
        W[(R_ROT + 5) * L + l] = r12
        W[(R_ROT + 6) * L + l] = r20
        W[(R_ROT + 7) * L + l] = r21
        W[(R_ROT + 8) * L + l] = a22
        W[(R_DR + 0) * L + l] = d00
        W[(R_DR + 1) * L + l] = d01
        W[(R_DR + 2) * L + l] = d02
        W[(R_DR + 3) * L + l] = d10
        W[(R_DR + 4) * L + l] = d11
        W[(R_DR + 5) * L + l] = d12
        W[(R_DR + 6) * L + l] = d20
        W[(R_DR + 7) * L + l] = d21
        W[(R_DR + 8) * L + l] = d22
        # isolator_bounds, same arithmetic
        cex, cey, cez = W[C_CEX * L + l], W[C_CEY * L + l], W[C_CEZ * L + l]
        hx, hy, hz = W[C_HX * L + l], W[C_HY * L + l], W[C_HZ * L + l]
        ex = x0 + a00 * cex + r01 * cey + r02 * cez
        rx = 0.0 + abs(a00) * hx + abs(r01) * hy + abs(r02) * hz
        ey = x1 + r10 * cex + a11 * cey + r12 * cez
        ry = 0.0 + abs(r10) * hx + abs(a11) * hy + abs(r12) * hz
        ez = x2 + r20 * cex + r21 * cey + a22 * cez
        rz = 0.0 + abs(r20) * hx + abs(r21) * hy + abs(a22) * hz
        szc = ez + W[C_DSTAT * L + l]
        lim_x, lim_y, s_lo, s_hi = abs(ex) + rx, abs(ey) + ry, szc - rz, szc + rz
        common = ((lim_x + M < W[C_BX * L + l]) & (lim_y + M < W[C_BY * L + l])
                  & (s_lo - M >= 0.0) & (s_hi + M < W[C_BC * L + l]))
        if use_travel:
            covered = ((lim_x + M <= W[(R_TR + 0) * L + l]) & (lim_y + M <= W[(R_TR + 1) * L + l])
                       & (s_hi + M <= W[(R_TR + 2) * L + l]) & (M - s_lo <= W[(R_TR + 3) * L + l]))
            common &= covered
        need |= not common
    if need:
        for g in range(n_iso // G):
            pb = 4 * G * g * L
            for j in range(4 * G * L):
                W[R_PI * L + j] = P[pb + j]
            for l in range(L):
                x = (W[(xo + 0) * L + l], W[(xo + 1) * L + l], W[(xo + 2) * L + l],
                     W[(xo + 6) * L + l], W[(xo + 7) * L + l], W[(xo + 8) * L + l])
                a = (W[(R_ROT + 0) * L + l], W[(R_ROT + 1) * L + l], W[(R_ROT + 2) * L + l],
                     W[(R_ROT + 3) * L + l], W[(R_ROT + 4) * L + l], W[(R_ROT + 5) * L + l],
                     W[(R_ROT + 6) * L + l], W[(R_ROT + 7) * L + l], W[(R_ROT + 8) * L + l])
                d = (W[(R_DR + 0) * L + l], W[(R_DR + 1) * L + l], W[(R_DR + 2) * L + l],
                     W[(R_DR + 3) * L + l], W[(R_DR + 4) * L + l], W[(R_DR + 5) * L + l],
                     W[(R_DR + 6) * L + l], W[(R_DR + 7) * L + l], W[(R_DR + 8) * L + l])
                c = (W[C_DSTAT * L + l], W[C_BX * L + l], W[C_BY * L + l], W[C_BC * L + l], W[C_BT * L + l],
                     W[C_DCX * L + l], W[C_DCY * L + l], W[C_DCC * L + l], W[C_CC * L + l], W[C_CTLO * L + l],
                     W[C_CTHI * L + l], W[C_KC * L + l] - W[C_KT * L + l])
                acc = (W[(R_F + 0) * L + l], W[(R_F + 1) * L + l], W[(R_F + 2) * L + l], W[(R_F + 3) * L + l],
                       W[(R_F + 4) * L + l], W[(R_F + 5) * L + l], W[(R_F + 6) * L + l], W[(R_F + 7) * L + l],
                       W[(R_F + 8) * L + l], W[(R_F + 9) * L + l], W[(R_F + 10) * L + l], W[(R_F + 11) * L + l])
                tr = (W[(R_TR + 0) * L + l], W[(R_TR + 1) * L + l], W[(R_TR + 2) * L + l], W[(R_TR + 3) * L + l])
                o = (R_PI + 0) * L + l
                acc, tr = iso_one(x, a, d, c, W[o], W[o + L], W[o + 2 * L], W[o + 3 * L] > 0.0, acc, tr)
                o = (R_PI + 4) * L + l
                acc, tr = iso_one(x, a, d, c, W[o], W[o + L], W[o + 2 * L], W[o + 3 * L] > 0.0, acc, tr)
                o = (R_PI + 8) * L + l
                acc, tr = iso_one(x, a, d, c, W[o], W[o + L], W[o + 2 * L], W[o + 3 * L] > 0.0, acc, tr)
                o = (R_PI + 12) * L + l
                acc, tr = iso_one(x, a, d, c, W[o], W[o + L], W[o + 2 * L], W[o + 3 * L] > 0.0, acc, tr)
                W[(R_F + 0) * L + l] = acc[0]
                W[(R_F + 1) * L + l] = acc[1]
                W[(R_F + 2) * L + l] = acc[2]
                W[(R_F + 3) * L + l] = acc[3]
                W[(R_F + 4) * L + l] = acc[4]
                W[(R_F + 5) * L + l] = acc[5]
                W[(R_F + 6) * L + l] = acc[6]
                W[(R_F + 7) * L + l] = acc[7]
                W[(R_F + 8) * L + l] = acc[8]
                W[(R_F + 9) * L + l] = acc[9]
                W[(R_F + 10) * L + l] = acc[10]
                W[(R_F + 11) * L + l] = acc[11]
                W[(R_TR + 0) * L + l] = tr[0]
                W[(R_TR + 1) * L + l] = tr[1]
                W[(R_TR + 2) * L + l] = tr[2]
                W[(R_TR + 3) * L + l] = tr[3]
    # face_clear in every lane, face by face at fixed rows (a face loop would index them by a
    # variable, which the vectoriser refuses), then the faces that may touch, lane by lane
    for f, hit in enumerate(face_checks(W, xo)):
        if hit:
            for l in range(L):
                if W[(R_FC + 10 * f + 9) * L + l] > 0.0:
                    face_lane(W, xo, l, BM[l], FR[l, f, 0], FR[l, f, 1])
    for l in range(L):
        a00, r01, r02 = W[(R_ROT + 0) * L + l], W[(R_ROT + 1) * L + l], W[(R_ROT + 2) * L + l]
        r10, a11, r12 = W[(R_ROT + 3) * L + l], W[(R_ROT + 4) * L + l], W[(R_ROT + 5) * L + l]
        r20, r21, a22 = W[(R_ROT + 6) * L + l], W[(R_ROT + 7) * L + l], W[(R_ROT + 8) * L + l]
        r00, r11, r22 = a00 + 1.0, a11 + 1.0, a22 + 1.0
        fx, fy, fz = W[(R_F + 0) * L + l], W[(R_F + 1) * L + l], W[(R_F + 2) * L + l]
        wxx, wxy, wxz = W[(R_F + 3) * L + l], W[(R_F + 4) * L + l], W[(R_F + 5) * L + l]
        wyx, wyy, wyz = W[(R_F + 6) * L + l], W[(R_F + 7) * L + l], W[(R_F + 8) * L + l]
        wzx, wzy, wzz = W[(R_F + 9) * L + l], W[(R_F + 10) * L + l], W[(R_F + 11) * L + l]
        tx = (wxy * r02 - wxz * r01) + (wyy * r12 - wyz * r11) + (wzy * r22 - wzz * r21)
        ty = (wxz * r00 - wxx * r02) + (wyz * r10 - wyx * r12) + (wzz * r20 - wzx * r22)
        tz = (wxx * r01 - wxy * r00) + (wyx * r11 - wyy * r10) + (wzx * r21 - wzy * r20)
        jx, jy, jz = W[C_JX * L + l], W[C_JY * L + l], W[C_JZ * L + l]
        inv_m = W[C_INVM * L + l]
        phi, th = W[(xo + 3) * L + l], W[(xo + 4) * L + l]
        p, q, r = W[(xo + 9) * L + l], W[(xo + 10) * L + l], W[(xo + 11) * L + l]
        dphi, dth, dpsi = K._euler_rates(phi, th, p, q, r)
        W[(ko + 0) * L + l] = W[(xo + 6) * L + l]
        W[(ko + 1) * L + l] = W[(xo + 7) * L + l]
        W[(ko + 2) * L + l] = W[(xo + 8) * L + l]
        W[(ko + 3) * L + l] = dphi
        W[(ko + 4) * L + l] = dth
        W[(ko + 5) * L + l] = dpsi
        W[(ko + 6) * L + l] = fx * inv_m - W[(R_U + 0) * L + l]
        W[(ko + 7) * L + l] = fy * inv_m - W[(R_U + 1) * L + l]
        W[(ko + 8) * L + l] = fz * inv_m - W[(R_U + 2) * L + l]
        W[(ko + 9) * L + l] = ((jy - jz) * q * r + tx) * W[C_INVJX * L + l]
        W[(ko + 10) * L + l] = ((jz - jx) * p * r + ty) * W[C_INVJY * L + l]
        W[(ko + 11) * L + l] = ((jx - jy) * p * q + tz) * W[C_INVJZ * L + l]


@njit(cache=True, fastmath=FAST)
def run_lanes(W, P, FR, BM, n_iso, u, dt, substeps, out_x):
    """Integrate the L lanes of ``W`` (from :func:`lane_arrays`) over the input ``u`` as
    :func:`batsusp.model.kernel.integrate` does (a right-hand side per sample, then ``substeps``
    RK4 steps); the last states into ``out_x`` (L, 12)."""
    n = u.shape[0]
    hs = dt / substeps
    for k in range(n):
        for l in range(L):
            W[(R_U + 0) * L + l] = u[k, 0]
            W[(R_U + 1) * L + l] = u[k, 1]
            W[(R_U + 2) * L + l] = u[k, 2]
        rhs_lanes(W, P, FR, BM, R_X, R_ACC, n_iso, True)  # k1 into ACC... then copy to K
        for j in range(12 * L):
            W[R_K * L + j] = W[R_ACC * L + j]
        if k == n - 1:
            break
        ua0, ua1, ua2 = u[k, 0], u[k, 1], u[k, 2]
        du0, du1, du2 = u[k + 1, 0] - ua0, u[k + 1, 1] - ua1, u[k + 1, 2] - ua2
        for s in range(substeps):
            if s > 0:
                a = s / substeps
                for l in range(L):
                    W[(R_U + 0) * L + l] = ua0 + a * du0
                    W[(R_U + 1) * L + l] = ua1 + a * du1
                    W[(R_U + 2) * L + l] = ua2 + a * du2
                rhs_lanes(W, P, FR, BM, R_X, R_K, n_iso, False)
                for j in range(12 * L):
                    W[R_ACC * L + j] = W[R_K * L + j]
            for stage in range(1, 4):
                c = 0.5 if stage < 3 else 1.0
                ch = c * hs
                for j in range(12 * L):
                    W[R_TMP * L + j] = W[R_X * L + j] + ch * W[R_K * L + j]
                a = (s + c) / substeps
                for l in range(L):
                    W[(R_U + 0) * L + l] = ua0 + a * du0
                    W[(R_U + 1) * L + l] = ua1 + a * du1
                    W[(R_U + 2) * L + l] = ua2 + a * du2
                rhs_lanes(W, P, FR, BM, R_TMP, R_K, n_iso, False)
                wgt = 2.0 if stage < 3 else 1.0
                for j in range(12 * L):
                    W[R_ACC * L + j] = W[R_ACC * L + j] + wgt * W[R_K * L + j]
            h6 = hs / 6.0
            for j in range(12 * L):
                W[R_X * L + j] = W[R_X * L + j] + h6 * W[R_ACC * L + j]
    for i in range(12):
        for l in range(L):
            out_x[l, i] = W[(R_X + i) * L + l]


@njit(cache=True, fastmath=FAST)
def run_scalar(x0, u, dt, substeps, body, iso, iso_pos, bumps, out_x, reps, with_faces):
    """The same work by the kernel's own ``_rhs_core`` and ``_rk4_step``, ``reps`` times (once per
    lane), the last states into ``out_x``."""
    sums_arr, faces = K.design_aux(body, iso_pos, bumps)
    b, i_, s_ = K._values(body, iso, sums_arr[0])
    if not with_faces:
        faces = faces[:0]
    no_pen = np.zeros(0)
    no_probes = np.zeros(0, K.PROBE)
    n = u.shape[0]
    for rr in range(reps):
        x = K._as_state(x0)
        travel = (0.0, 0.0, -np.inf, -np.inf)
        for k in range(n):
            k1, f, travel, touching = K._rhs_core(x, u[k, 0], u[k, 1], u[k, 2], b, i_, iso_pos, bumps, s_, faces,
                                                  travel, no_pen)
            if k < n - 1:
                x, t = K._rk4_step(x, k1, u, k, dt, substeps, b, i_, iso_pos, bumps, s_, faces, no_pen, no_probes,
                                   no_pen)
        K._store(x, out_x[rr])


def lane_arrays(body, iso, iso_pos, bumps, x0, with_faces):
    """``(W, P, FR, BM, n_iso_padded)``, the arguments of :func:`run_lanes`, for one
    design copied into every lane, at state ``x0`` (its stop faces when ``with_faces``)."""
    sums, faces = K.design_aux(body, iso_pos, bumps)
    s = sums[0]
    brk = body["breakpoint_frac"]
    vals = [body["d_static_m"], s["inv_m"], s["inv_jx"], s["inv_jy"], s["inv_jz"], body["jx_kg_m2"], body["jy_kg_m2"],
            body["jz_kg_m2"], iso["k_x_n_m"], iso["k_y_n_m"], iso["k_comp_n_m"], iso["k_tension_n_m"],
            iso["c_low_x_n_s_m"], iso["c_low_y_n_s_m"], iso["c_low_comp_n_s_m"], iso["c_low_tension_n_s_m"],
            iso["c_high_tension_n_s_m"], iso["c_high_x_n_s_m"] - iso["c_low_x_n_s_m"],
            iso["c_high_y_n_s_m"] - iso["c_low_y_n_s_m"], iso["c_high_comp_n_s_m"] - iso["c_low_comp_n_s_m"],
            brk * iso["travel_x_m"], brk * iso["travel_y_m"], brk * iso["travel_comp_m"], brk * iso["travel_tension_m"],
            *[s[f] for f in ("n", "sx", "sy", "sz", "sxx", "sxy", "sxz", "syy", "syz", "szz", "centre_x_m", "centre_y_m",
                             "centre_z_m", "half_x_m", "half_y_m", "half_z_m")]]
    assert len(vals) == N_C
    C = np.repeat(np.array(vals, float)[:, None], L, 1).ravel()
    ni = iso_pos.shape[0]
    npad = -(-ni // G) * G
    blk = np.zeros((npad, 4))
    blk[:ni, :3] = iso_pos
    blk[:ni, 3] = 1.0
    P = np.repeat(blk.reshape(-1)[:, None], L, 1).ravel()
    W = np.zeros((N_W + N_C) * L)
    W[(C_DSTAT) * L:] = C
    for i in range(12):
        W[(R_X + i) * L:(R_X + i + 1) * L] = x0[i]
    W[(R_TR + 2) * L:(R_TR + 4) * L] = -np.inf
    faces = faces if with_faces else faces[:0]
    assert faces.shape[0] <= N_FACES
    fr = np.zeros((N_FACES, 2), np.int64)
    for f in range(N_FACES):
        rows = [0.0] * 6 + [2.0, 1.0, np.inf, 0.0]  # a padded face: an engage distance nothing reaches
        if f < faces.shape[0]:
            rows = [faces[f][k] for k in ("centre_x_m", "centre_y_m", "centre_z_m", "half_x_m", "half_y_m", "half_z_m",
                                          "axis", "sigma", "engage_m")] + [0.0]
            fr[f] = faces[f]["start"], faces[f]["stop"]
        W[(R_FC + 10 * f) * L:(R_FC + 10 * f + 10) * L] = np.repeat(np.array(rows, float), L)
    return W, P, np.repeat(fr[None], L, 0), np.repeat(bumps[None], L, 0), npad
