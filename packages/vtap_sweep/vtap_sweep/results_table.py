"""The sweep's tidy table: one row per finished point, its inputs (one column per varied path, plus the seed) and
its scalar figures (pour.*, report.* of a tap test; hourglass.* of an hourglass run), written as Parquet and CSV
(results.parquet, results.csv)."""
from __future__ import annotations

from pathlib import Path
from typing import Any, Dict, List, Sequence

SCALARS = (int, float, str, bool)


def _scalar(value: Any) -> Any:
    if isinstance(value, SCALARS) or value is None:
        return value
    if isinstance(value, (list, tuple)) and all(isinstance(v, (int, float)) for v in value):
        return "[" + ", ".join(f"{v:g}" for v in value) + "]"  # a blend's mass fractions, kept readable
    return str(value)


def flatten(row: Dict[str, Any], collect: Sequence[str] = ()) -> Dict[str, Any]:
    flat: Dict[str, Any] = {"point_id": row["point_id"], "kind": row.get("kind", "tap_test"), "seed": row["seed"]}
    for path, value in row["changes"].items():
        flat[path] = _scalar(value)
    for k, v in (row.get("pour") or {}).items():
        if isinstance(v, SCALARS):
            flat[f"pour.{k}"] = v
    for k, v in (row.get("report") or {}).items():
        if isinstance(v, SCALARS) and (not collect or k in collect):
            flat[f"report.{k}"] = v
    for k, v in (row.get("hourglass") or {}).items():
        if isinstance(v, SCALARS) or v is None:
            flat[f"hourglass.{k}"] = v
    flat["wall_s"] = row.get("wall_s")
    return flat


def write(rows: List[Dict[str, Any]], out_dir: Path, collect: Sequence[str] = ()) -> Dict[str, Path]:
    import pyarrow as pa
    import pyarrow.csv as pacsv
    import pyarrow.parquet as pq

    flat = [flatten(r, collect) for r in rows]
    columns: List[str] = []
    for f in flat:
        columns += [c for c in f if c not in columns]
    table = pa.table({c: [f.get(c) for f in flat] for c in columns})
    out = {"parquet": Path(out_dir) / "results.parquet", "csv": Path(out_dir) / "results.csv"}
    pq.write_table(table, out["parquet"])
    pacsv.write_csv(table, out["csv"])
    return out
