"""The dataset on disk: Parquet chunk files, the manifest, resuming.

Each chunk is written to ``part-<chunk>.parquet`` under a temporary name and renamed, and
``_manifest.json`` records the config, its hash, versions, catalogue and input hashes, and the
chunk list, so an interrupted run resumes with only the missing chunks.
"""

from __future__ import annotations

import hashlib
import json
import os
from pathlib import Path

import numpy as np

from .. import __version__
from ..core.errors import BatsuspError
from ..core.paths import catalog_dir
from ..inputs.records import TrayInput
from .batch import SRS_Q

#: the manifest's name: the leading underscore makes pyarrow (and so ``pandas.read_parquet(OUT)``)
#: skip it when reading OUT as a dataset
MANIFEST = "_manifest.json"


def sha256_file(path: Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def catalog_hashes() -> dict:
    root = catalog_dir()
    return {str(p.relative_to(root)): sha256_file(p) for p in sorted(root.rglob("*"))
            if p.is_file() and p.suffix in (".csv", ".yaml")}


def input_hashes(inputs: list[TrayInput]) -> dict:
    return {inp.name: hashlib.sha256(np.ascontiguousarray(inp.accel_m_s2).tobytes()).hexdigest() for inp in inputs}


def atomic_write_text(path: Path, text: str):
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    tmp.write_text(text)
    os.replace(tmp, path)


def rows_to_table(rows: list[dict], metadata: dict):
    """One Arrow table of metric rows; numpy-array values (the spectra) become list columns,
    built from one flat array rather than element by element."""
    import pyarrow as pa

    columns = {}
    for k in rows[0]:
        values = [r[k] for r in rows]
        if isinstance(values[0], np.ndarray):
            lengths = np.array([v.size for v in values])
            offsets = np.concatenate([[0], np.cumsum(lengths)]).astype(np.int32)
            columns[k] = pa.ListArray.from_arrays(pa.array(offsets), pa.array(np.concatenate(values)))
        else:
            columns[k] = pa.array(values)
    table = pa.table(columns)
    meta = {f"batsusp.{k}": json.dumps(v) for k, v in metadata.items()}
    return table.replace_schema_metadata(meta)


def write_chunk(out_dir: Path, index: int, rows: list[dict], metadata: dict) -> Path:
    """Write one chunk atomically: temporary name, then rename."""
    import pyarrow.parquet as pq

    final = out_dir / f"part-{index:05d}.parquet"
    tmp = out_dir / f".part-{index:05d}.parquet.{os.getpid()}.tmp"
    pq.write_table(rows_to_table(rows, metadata), tmp)
    os.replace(tmp, final)
    return final


def manifest(plan, done: dict) -> dict:
    """The manifest of ``plan`` with the chunks ``done`` ({index: rows}) marked done."""
    return {
        "config": plan.raw, "config_dir": plan.config_dir, "config_hash": plan.config_hash,
        "package_version": __version__,
        "catalog_hashes": plan.catalog_hashes, "input_hashes": plan.input_hashes,
        "input_scales": {i.name: float(i.meta.get("scale", 1.0)) for i in plan.inputs},
        "inputs": [i.name for i in plan.inputs], "srs_freqs_hz": plan.srs_freqs_hz, "srs_q": SRS_Q,
        "n_designs_total": plan.space.total, "n_designs": len(plan.space), "pruned": plan.space.pruned,
        "chunk_size": plan.chunk_size, "n_chunks": plan.n_chunks,
        "chunks": [{"index": i, "file": f"part-{i:05d}.parquet", "designs": list(plan.chunk_range(i)),
                    "status": "done" if i in done else "pending", **({"rows": done[i]} if i in done else {})}
                   for i in range(plan.n_chunks)],
    }


def chunk_metadata(plan) -> dict:
    """The metadata every chunk file carries (so a part file explains itself)."""
    return {"config_hash": plan.config_hash, "srs_freqs_hz": plan.srs_freqs_hz, "srs_q": SRS_Q,
            "package_version": __version__}


def prepare_out(plan, out_dir: Path, overwrite: bool) -> dict:
    """Create or reopen OUT; returns {chunk index: rows} already done. Refuses to mix configs."""
    out_dir.mkdir(parents=True, exist_ok=True)
    man_path = out_dir / MANIFEST
    if man_path.exists():
        old = json.loads(man_path.read_text())
        if old.get("config_hash") != plan.config_hash:
            if not overwrite:
                raise BatsuspError(f"{out_dir} holds a sweep of another config (or chunk size); "
                                   "use --overwrite to replace it, or another --out")
            for p in out_dir.glob("part-*.parquet"):
                p.unlink()
            man_path.unlink()
    for p in [*out_dir.glob(".part-*.tmp"), *out_dir.glob(f".{MANIFEST}.*.tmp")]:
        p.unlink()  # leftovers of a killed run (a chunk or the manifest caught mid-write)
    done = {}
    import pyarrow.parquet as pq

    for i in range(plan.n_chunks):
        f = out_dir / f"part-{i:05d}.parquet"
        if f.exists():
            done[i] = pq.read_metadata(f).num_rows
    for p in out_dir.glob("part-*.parquet"):
        if int(p.stem.split("-")[1]) >= plan.n_chunks:
            p.unlink()
    atomic_write_text(man_path, json.dumps(manifest(plan, done), indent=1))
    return done


def read_manifest(out_dir, purpose: str | None = None) -> dict:
    """The manifest (:data:`MANIFEST`) of a sweep's dataset folder.

    Parameters
    ----------
    out_dir : str or path
        A :func:`batsusp.sweep.run_sweep` output folder.
    purpose : str, optional
        What the caller makes of the sweep ("report", "explore"): given, a sweep with no
        designs left after static pruning is an error too ("…; nothing to <purpose>").

    Returns
    -------
    dict
        The manifest: config, inputs, design counts, chunks (:func:`manifest`).

    Raises
    ------
    batsusp.core.errors.BatsuspError
        ``out_dir`` holds no manifest (one line naming the command that writes one), or, with
        ``purpose``, a sweep with no designs.
    """
    out = Path(out_dir)
    path = out / MANIFEST
    if not path.exists():
        raise BatsuspError(f"{out} holds no sweep (no {MANIFEST}); run `batsusp sweep CONFIG --out {out}` first")
    man = json.loads(path.read_text())
    if purpose is not None and not man["n_designs"]:
        raise BatsuspError(f"{out}: the sweep has no designs left after static pruning "
                           f"({', '.join(f'{v} by {k}' for k, v in man['pruned'].items())}); nothing to {purpose}")
    return man


#: the key under ``DataFrame.attrs`` where :func:`read_results` leaves the dataset's folder
#: (for :func:`batsusp.tools.export.design_config`; pandas carries attrs into filtered copies)
ATTRS_KEY = "batsusp_out_dir"


def read_results(out_dir):
    """The whole dataset of a sweep as one pandas DataFrame.

    ``pandas.read_parquet(out_dir)`` does the same (the manifest's leading underscore keeps it
    out of the dataset); this frame also remembers its folder in ``df.attrs["batsusp_out_dir"]``
    (filtered copies too), so ``batsusp.design_config(df, design_id)`` turns any row back into
    its config.

    Parameters
    ----------
    out_dir : str or path
        A :func:`batsusp.sweep.run_sweep` output folder.

    Returns
    -------
    pandas.DataFrame
        One row per design × input: ``design_id``, the design's parameter columns (units in
        their names: ``clearance_y_in``, ``bump_top_area_in2``), ``input``, the metrics
        (``peak_accel_z_g``, ``max_iso_comp_frac``, spectra as list columns ``srs_z_g`` on the
        manifest's ``srs_freqs_hz``), ``feasible`` and ``reasons``; ``attrs`` holds the folder.

    Examples
    --------
    See :func:`batsusp.sweep.run_sweep`.
    """
    import pandas as pd
    import pyarrow as pa
    import pyarrow.parquet as pq

    # a column that is None in every row of one chunk (fragile_to when no sample failed) is
    # written as Arrow's null type there: read under the schema the chunks agree on
    parts = sorted(Path(out_dir).glob("part-*.parquet"))
    schema = pa.unify_schemas([pq.read_schema(p) for p in parts], promote_options="permissive") if parts else None
    df = pd.read_parquet(out_dir, schema=schema)
    df.attrs[ATTRS_KEY] = str(Path(out_dir).resolve())
    return df
