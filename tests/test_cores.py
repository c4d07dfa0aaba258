"""Every core busy on a few runs (issue 18): :func:`batsusp.sweep.batch.run_batch` interleaves
the blocks of a batch whose runs do not divide evenly over numba's threads, and a run continued
block by block is the run in one call, bit for bit, so the outputs never depend on the threads."""

import dataclasses

import pytest

from batsusp import design_from_config, load_config, load_input
from batsusp.sweep.batch import _interleaved, make_batch, run_batch, snapshot


@pytest.mark.parametrize("n_runs, threads", [(3, 2), (5, 2), (5, 4), (6, 4), (7, 4), (3, 8)])
def test_the_interleaved_calls_cover_every_run_once_in_order_and_fill_every_thread(n_runs, threads):
    n = 1001
    calls = _interleaved(n_runs, n, threads)
    if n_runs <= threads:
        assert calls is None  # each run has a thread of its own already
        return
    covered = {r: [] for r in range(n_runs)}
    for call in calls:
        runs = [r for r, _, _ in call]
        assert len(runs) == len(set(runs)) <= threads
        for r, lo, hi in call:
            covered[r].append((lo, hi))
    for blocks in covered.values():  # each run's blocks tile [0, n) in order
        assert blocks[0][0] == 0 and blocks[-1][1] == n
        assert all(a[1] == b[0] for a, b in zip(blocks, blocks[1:]))
    parts = len(covered[0])
    # the calls hold n_runs · parts blocks, every call but possibly the last one full: the
    # threads idle for less than one block in all (one call over the runs idles for more)
    assert len(calls) == -(-n_runs * parts // threads)
    assert all(len(c) == threads for c in calls[:-1])
    one_call_blocks = -(-n_runs // threads) * parts  # the longest thread of one call, in blocks
    assert len(calls) < one_call_blocks


def test_interleaving_keeps_one_call_where_it_cannot_help():
    assert _interleaved(4, 1000, 2) is None  # divides evenly
    assert _interleaved(9, 1000, 2) is None  # many runs per thread
    assert _interleaved(3, 1000, 1) is None
    assert _interleaved(3, 3, 2) is None  # fewer samples than blocks need


@pytest.fixture(scope="module")
def three():
    """configs/stacked_standards.yaml's design at three isolator damping ratios (they engage
    the stops under the CWV record) and a 2-s CWV z record."""
    d = dataclasses.replace(design_from_config(load_config("stacked_standards")), requirements=None)
    designs = [dataclasses.replace(d, damping=dataclasses.replace(d.damping, zeta_low=z)) for z in (0.04, 0.05, 0.06)]
    inp = load_input({"standard": "mil-std-810h-514.8-cwv", "axis": "z", "length_s": 2, "method": "time"},
                     mass_kg=724)
    return designs, inp


def _same(a, b):
    for name in a._fields:
        assert getattr(a, name).tobytes() == getattr(b, name).tobytes(), name


@pytest.mark.parametrize("threads, n", [(2, 3), (4, 3), (4, 5)])
def test_an_interleaved_batch_is_the_one_call_batch_bit_for_bit(three, threads, n):
    designs, inp = three
    designs = (designs * 2)[:n]
    if n > 3:  # a run of its own substeps beside them
        designs[3] = dataclasses.replace(designs[3], substeps=2)
    batch = make_batch(designs, ["vibration"] * n)
    one = run_batch(batch, inp, keep_history=True, window=333, threads=1)
    assert _interleaved(n, inp.n, threads) is not None or n <= threads
    many = run_batch(batch, inp, keep_history=True, window=333, threads=threads)
    _same(one, many)
    assert one.metrics["stop_touched"].all() and one.hist_g.shape[1] == inp.n and one.win_met.shape[1] == -(-inp.n // 333)


def test_an_interleaved_resume_is_the_one_call_resume(three):
    designs, inp = three
    batch = make_batch(designs, ["vibration"] * 3)
    whole = run_batch(batch, inp, window=100, threads=1)
    snaps = [snapshot(whole, k) for k in range(3)]
    start = {int(s[3]["samples_done"]) for s in snaps}
    assert len(start) == 1 and 0 < start.pop() < inp.n  # all three first touch a stop in one window
    one = run_batch(batch, inp, window=100, resume=snaps, threads=1)
    many = run_batch(batch, inp, window=100, resume=snaps, threads=2)
    _same(one, many)
    assert one.metrics.tobytes() == whole.metrics.tobytes()


def test_a_streamed_batch_interleaves_within_each_block_bit_for_bit(three):
    from batsusp.sweep.batch import stream_batch

    designs, inp = three
    batch = make_batch(designs, ["vibration"] * 3)
    cuts = [0, 1, 2, 777, 4000, 4001, inp.n]  # blocks of 1 sample (too short to cut), odd lengths

    def blocks():
        return (inp.accel_m_s2[a:b] for a, b in zip(cuts, cuts[1:]))

    one = stream_batch(batch, blocks(), inp.sample_rate_hz, threads=1)
    many = stream_batch(batch, blocks(), inp.sample_rate_hz, threads=2)
    _same(one, many)
    whole = run_batch(batch, inp, threads=1)
    assert one.metrics.tobytes() == whole.metrics.tobytes()
