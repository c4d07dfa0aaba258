"""Regenerate the shipped synthetic inputs: ``python inputs/make_inputs.py``.

Fixed seeds: the files are the same on every machine (tests/test_inputs.py checks it).
"""

from pathlib import Path

from batsusp import synthetic
from batsusp.inputs import write_parquet

HERE = Path(__file__).resolve().parent

if __name__ == "__main__":
    for name, make in synthetic.MAKERS.items():
        inp = make()
        write_parquet(inp, HERE / f"{name}.parquet")
        s = synthetic.summary(inp)
        print(name, f"{inp.duration_s:g} s", {ax: {k: round(v, 3) for k, v in d.items()} for ax, d in s.items()})
