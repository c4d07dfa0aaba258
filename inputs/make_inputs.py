"""Regenerate the shipped synthetic inputs and their README.md: ``python inputs/make_inputs.py``.

Fixed seeds: the files are the same on every machine (tests/test_inputs.py checks it).
"""

from pathlib import Path

from batsusp.inputs.records.records import synthetic, write_parquet

HERE = Path(__file__).resolve().parent

HEADER = """# Shipped tray inputs — synthetic stand-ins, **not the thesis' data**

The thesis' accelerometer records (GE mining scoop tray, 2 kHz, chapter 6) are not public.
These three files are synthetic records made by `batsusp.inputs.records.synthetic` with fixed seeds
(`python inputs/make_inputs.py` rebuilds them and this page) to have what chapter 6
and [model §7](../../../../docs/model.md#7-inputs) say of the originals. Results computed from them
show what batsusp does; they do not reproduce the thesis' figures. Use your own records
(`read_record`, CSV/Parquet/.mat).

Each Parquet file has columns `t_s, x_g, y_g, z_g` (tray axes: X forward, Y right, Z down, in
g) and metadata `batsusp.kind` (vibration | shock: picks k_v or k_s), `batsusp.sample_rate_hz`,
`batsusp.core.units`, `batsusp.provenance` = synthetic, `batsusp.seed`.

| input | kind | length | axis | peak [g] | RMS [g] | dominant frequency [Hz] |
|---|---|---|---|---|---|---|
"""

FOOTER = """
What each one is built from:
- **vibration** (seed 20131): narrow-band random content at 1.5 Hz in X and Y and at 2.5 and
  5 Hz in Z; a flat floor of 2·10⁻⁵ g²/Hz from 5 to 300 Hz in every axis, so the response at
  35 Hz is measurable; four short bursts near 1 g. Almost everywhere |a| < 0.5 g, never ≥ 5 g.
- **typical_shock** (seed 20132): two 2-s events, peaks 7.5 g X / 3 g Y / 10 g Z, then
  21 g X / 6 g Y / 28 g Z.
- **severe_shock** (seed 20133): an event of 30 g X / 12 g Y / 62 g Z in the first second,
  0.5 s of zero acceleration, then 25 g X / 10 g Y / 55 g Z.

A shock event is a 1–2 ms half-sine impact, a 150–300 ms rebound pulse that returns the
tray's velocity to zero, decaying tray ringing near 45 and 110 Hz, a smaller secondary
impact, and a little road noise; it is high-passed at 5 Hz (2nd-order Butterworth, zero
phase), tapered to zero at the event's ends and scaled to the peaks above. The high-pass sets
how hard the events drive the suspension's 5–15 Hz band: at 5 Hz the thesis' isolator designs
bottom out under the severe shock without bump stops and can be kept within travel with them,
as chapter 7 found with the real records.
"""

if __name__ == "__main__":
    rows = []
    for name, make in synthetic.MAKERS.items():
        inp = make()
        write_parquet(inp, HERE / f"{name}.parquet")
        for ax, d in synthetic.summary(inp).items():
            rows.append(f"| {name} | {inp.kind} | {inp.duration_s:g} s | {ax.upper()} | {d['peak_g']:.2f} | "
                        f"{d['rms_g']:.3f} | {d['dominant_hz']:.2f} |")
        print("wrote", name)
    (HERE / "README.md").write_text(HEADER + "\n".join(rows) + "\n" + FOOTER)
