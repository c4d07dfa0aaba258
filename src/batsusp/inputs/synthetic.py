"""Synthetic stand-ins for the thesis' tray records (docs/model.md §7).

The GE mining scoop records are not public. These generators build records, with fixed
seeds, that have what chapter 6 says of them; they are **not** the thesis' data.

- vibration (60 s): narrow-band content at 1.5 Hz in X and Y and at 2.5 and 5 Hz in Z, a
  broadband floor 5–300 Hz (so the response at 35 Hz is measurable), four spikes near 1 g.
- typical shock (4 s): two 2-s events, the first in the lower part of 5–30 g, the second
  near 30 g, in X and Z.
- severe shock (2.5 s): two events with |Z| over 50 g, 0.5 s of zero acceleration after the first.

Shock events are an impact pulse (half-sine), a rebound pulse that returns the tray velocity
to zero, and decaying tray ringing; every axis of every event is scaled to its target peak.
"""

from __future__ import annotations

import numpy as np

from ..core.units import G_M_S2
from .records import TrayInput, psd_noise

_SAMPLE_RATE_HZ = 2000.0


def _narrowband(fc_hz, rms_g, n, fs, rng):
    f = [fc_hz / 1.35, fc_hz / 1.06, fc_hz * 1.06, fc_hz * 1.35]
    x = psd_noise(f, [1e-4, 1.0, 1.0, 1e-4], n, fs, rng)
    return x * (rms_g / x.std())


def _vibration(seed: int = 20131, length_s: float = 60.0, fs: float = _SAMPLE_RATE_HZ) -> TrayInput:
    """The vibration stand-in (section 6.2)."""
    rng = np.random.default_rng(seed)
    n = int(round(length_s * fs))
    t = np.arange(n) / fs
    acc = np.zeros((n, 3))
    acc[:, 0] = _narrowband(1.5, 0.13, n, fs, rng)
    acc[:, 1] = _narrowband(1.5, 0.10, n, fs, rng)
    acc[:, 2] = _narrowband(2.5, 0.11, n, fs, rng) + _narrowband(5.0, 0.08, n, fs, rng)
    floor_g2_hz = 2e-5  # broadband floor, flat 5–300 Hz
    for i in range(3):
        acc[:, i] += psd_noise([5.0, 300.0], [floor_g2_hz, floor_g2_hz], n, fs, rng)
    for _ in range(4):  # a few spikes near 1 g: short decaying bursts
        t0 = rng.uniform(2.0, length_s - 2.0)
        axis = rng.integers(0, 3)
        f = rng.uniform(15.0, 40.0)
        tau = t - t0
        burst = np.where(tau >= 0, np.exp(-np.clip(tau, 0, None) * 2 * np.pi * f * 0.15) * np.sin(2 * np.pi * f * tau), 0.0)
        target = rng.uniform(0.85, 1.1)
        base_peak = np.abs(acc[:, axis][np.abs(tau) < 0.2]).max()
        acc[:, axis] += burst / np.abs(burst).max() * max(target - base_peak, 0.3)
    return TrayInput("vibration", acc * G_M_S2, fs, "vibration", provenance="synthetic",
                     description="synthetic stand-in for the thesis' 60 s vibration record (section 6.2)",
                     meta={"seed": seed})


def _event(t, t_impact, peak_g, rng, ring_hz=(45.0, 110.0), pulse_ms=(1.0, 2.0)):
    """One shock event on one axis: impact, rebound (zero net Δv), ringing, then scaled to peak_g."""
    tau = t - t_impact
    t1 = rng.uniform(*pulse_ms) * 1e-3
    pulse = np.where((tau >= 0) & (tau <= t1), np.sin(np.pi * np.clip(tau, 0, t1) / t1), 0.0)
    gap, t2 = rng.uniform(0.02, 0.05), rng.uniform(0.15, 0.3)
    tr = tau - t1 - gap
    rebound = np.where((tr >= 0) & (tr <= t2), np.sin(np.pi * np.clip(tr, 0, t2) / t2), 0.0) * (t1 / t2)
    sign = rng.choice([-1.0, 1.0])
    x = sign * (pulse - rebound)
    for f in ring_hz:
        f = f * rng.uniform(0.85, 1.15)
        x += np.where(tau >= 0, 0.35 * np.exp(-np.clip(tau, 0, None) * 2 * np.pi * f * 0.04) *
                      np.sin(2 * np.pi * f * tau + rng.uniform(0, 2 * np.pi)), 0.0)
    # a smaller secondary impact
    t3 = t_impact + rng.uniform(0.25, 0.5)
    tau3 = t - t3
    x += np.where((tau3 >= 0) & (tau3 <= t1), -0.3 * sign * np.sin(np.pi * np.clip(tau3, 0, t1) / t1), 0.0)
    return x / np.abs(x).max() * peak_g


_HIGHPASS_HZ = 5.0


def _highpass(x, fs):
    """Zero-phase 2nd-order Butterworth high-pass: the impacts carry their energy above the
    suspension's band, as the ringing of a stiff tray does (the design is then bump-stop-limited,
    not isolator-limited, under the severe shock; see inputs/README.md)."""
    from scipy.signal import butter, sosfiltfilt

    return sosfiltfilt(butter(2, _HIGHPASS_HZ, "highpass", fs=fs, output="sos"), x)


def _taper(t, start, end, ramp=0.1):
    """1 inside [start, end], cosine ramps of ``ramp`` s inside the ends, 0 outside."""
    w = np.zeros_like(t)
    inside = (t >= start) & (t <= end)
    w[inside] = 1.0
    up = inside & (t < start + ramp)
    w[up] = 0.5 - 0.5 * np.cos(np.pi * (t[up] - start) / ramp)
    down = inside & (t > end - ramp)
    w[down] = 0.5 - 0.5 * np.cos(np.pi * (end - t[down]) / ramp)
    return w


def _shock(name, description, seed, length_s, events, fs=_SAMPLE_RATE_HZ) -> TrayInput:
    """events: list of (start_s, end_s, t_impact_s, (peak_x_g, peak_y_g, peak_z_g))."""
    rng = np.random.default_rng(seed)
    n = int(round(length_s * fs))
    t = np.arange(n) / fs
    acc = np.zeros((n, 3))
    for start, end, t_imp, peaks in events:
        w = _taper(t, start, end, ramp=0.3)
        for axis, peak in enumerate(peaks):
            x = _highpass(_event(t, t_imp + rng.uniform(0, 0.01), 1.0, rng), fs) * w
            x += 0.02 * w * rng.standard_normal(n)  # road noise under the event
            acc[:, axis] += x / np.abs(x).max() * peak
    return TrayInput(name, acc * G_M_S2, fs, "shock", provenance="synthetic", description=description,
                     meta={"seed": seed})


def _typical_shock(seed: int = 20132) -> TrayInput:
    """The typical shock stand-in (section 6.3): 4 s, two 2-s events, ~10 g then ~28 g."""
    return _shock("typical_shock",
                  "synthetic stand-in for the thesis' 4 s typical shock record (section 6.3)", seed, 4.0,
                  [(0.0, 2.0, 0.4, (7.5, 3.0, 10.0)), (2.0, 4.0, 2.4, (21.0, 6.0, 28.0))])


def _severe_shock(seed: int = 20133) -> TrayInput:
    """The severe shock stand-in (section 6.4): 2.5 s, two events with |Z| > 50 g, 0.5 s of zeros."""
    return _shock("severe_shock",
                  "synthetic stand-in for the thesis' 2.5 s severe shock record (section 6.4)", seed, 2.5,
                  [(0.0, 1.0, 0.2, (30.0, 12.0, 62.0)), (1.5, 2.5, 1.65, (25.0, 10.0, 55.0))])


MAKERS = {"vibration": _vibration, "typical_shock": _typical_shock, "severe_shock": _severe_shock}


def summary(inp: TrayInput) -> dict:
    """Peak and RMS per axis (g), and the dominant frequency per axis (Hz) from the FFT."""
    g = inp.accel_g
    f = np.fft.rfftfreq(inp.n, inp.dt_s)
    out = {}
    for i, ax in enumerate("xyz"):
        amp = np.abs(np.fft.rfft(g[:, i]))
        amp[0] = 0
        out[ax] = {"peak_g": float(np.abs(g[:, i]).max()), "rms_g": float(np.sqrt(np.mean(g[:, i] ** 2))),
                   "dominant_hz": float(f[np.argmax(amp)])}
    return out
