"""The kernel's parts, each alone in a compiled loop (``benchmarks/kernel.py``'s profile by parts).

Test support, like ``reference_model.py``: these loops call the kernel's internals (its
right-hand side, SRS push, per-sample metrics) on purpose, which only tests may do
(tests/test_private_names.py).
"""

import numpy as np
from numba import njit

from batsusp.model import kernel as K


@njit(cache=True, fastmath=K.FAST)
def srs_alone(g, coef, reps):
    acc = 0.0
    for _ in range(reps):
        w = np.empty((K.SRS_STATE + 9, coef.shape[1]))
        w[:] = K.srs_work(coef, 3)
        xb = np.zeros((2 + K.SRS_BLOCK, 3))
        nb = 0
        for k in range(g.shape[0]):
            nb = K.srs_push(w, xb, nb, (g[k, 0], g[k, 1], g[k, 2]))
        acc += w[K.SRS_STATE + 2, 0]
    return acc


@njit(cache=True, fastmath=K.FAST)
def rhs_alone(states, u, body, iso, iso_pos, bumps, reps, per_sample, iso_loop=True, faces_on=True):
    """``per_sample`` right-hand sides per state of ``states``; ``iso_loop=False`` drops the
    per-isolator loop (the closed-form sums still hold every isolator) and ``faces_on=False`` the
    stop faces, so that the differences time those parts of the right-hand side."""
    sums, faces = K.design_aux(body, iso_pos, bumps)
    b, i, s = K._values(body, iso, sums[0])
    if not faces_on:
        faces = faces[:0]
    if not iso_loop:
        iso_pos = iso_pos[:0]
    no_pen = np.zeros(0)
    acc = 0.0
    for _ in range(reps):
        for k in range(states.shape[0]):
            x = K._as_state(states[k])
            for _ in range(per_sample):
                xd, _, _, _ = K._rhs_core(x, u[k, 0], u[k, 1], u[k, 2], b, i, iso_pos, bumps, s, faces, K._NO_TRAVEL,
                                          no_pen)
                acc += xd[6]
                x = K._axpy(x, 1e-300, xd)  # the next call depends on this one, as RK4's stages do
    return acc


@njit(cache=True, fastmath=K.FAST)
def metrics_alone(states, forces, body, iso, iso_pos, bumps, reps):
    sums, faces = K.design_aux(body, iso_pos, bumps)
    b, _, s = K._values(body, iso, sums[0])
    met = np.zeros(1, K.METRICS)
    acc = 0.0
    for _ in range(reps):
        K._reset_metrics(met[0])
        for k in range(states.shape[0]):
            g = K._sample_metrics(K._as_state(states[k]), (forces[k, 0], forces[k, 1], forces[k, 2]),
                                  (0.0, 0.0, 0.0, 0.0), False, b, s, met[0])
            acc += g[0]
    return acc
