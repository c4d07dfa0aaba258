"""A vibration run's record statistics from one response PSD (:mod:`batsusp.sweep.vibration`):
the isolation at every requirement's frequency equals, bit for bit, a PSD made for each
frequency (:func:`batsusp.analysis.signals.isolation_at`, which the sweep called per frequency)."""

import numpy as np

from batsusp.analysis import signals
from batsusp.sweep import plan_sweep, vibration as vib

from conftest import TESTS


def test_one_response_psd_gives_each_frequencys_isolation_exactly():
    plan = plan_sweep(TESTS / "data" / "sweep_small.yaml")
    [inp] = [i for i in plan.inputs if i.kind == "vibration"]
    rng = np.random.default_rng(3)
    hist = inp.accel_g * 0.3 + 0.01 * rng.normal(size=inp.accel_g.shape)  # a response, g
    f_in, p_in = signals.psd(inp.accel_g, inp.sample_rate_hz)
    _, p_out = signals.psd(hist, inp.sample_rate_hz)
    freqs = [20.0, 35.0, 80.0]
    st = vib._record_stats(hist, inp, f_in, p_in, p_out, freqs, inp.duration_s, False)
    for f in freqs:
        ref = signals.isolation_at(f, None, hist, inp.sample_rate_hz, input_psd=(f_in, p_in)).db
        assert np.array_equal(st["isolation_db"][f], ref)
        assert np.all(ref < -5)  # a third of the input's amplitude: about -10 dB, not a vacuous match
