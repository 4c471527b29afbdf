"""Re-key vtap validate's run cache after a schema change that added fields whose defaults keep the old behaviour.

The cache keys a run by its scenario's normal form (every field, defaults filled) and the engine build, so a new
schema field changes every key although the cached runs are the ones the new code would make. This moves each
record (run_cache.rekey) and each hourglass series run (vtap_hourglass.validation.rekey_series) to its current key.
Use it only for such a change; anything else must run again.

    .venv/bin/python scripts/rekey_run_cache.py [--cache runs/validate-cache] [--scenarios scenarios]
"""
import argparse
import pathlib

from vtap_hourglass.validation import rekey_series
from vtap_validate.run_cache import rekey

if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cache", default="runs/validate-cache", help="the run cache directory")
    parser.add_argument("--scenarios", default="scenarios", help="the scenario directory")
    args = parser.parse_args()
    cache = pathlib.Path(args.cache)
    records = rekey(cache)
    for old, new in records:
        print(f"record {old} -> {new}")
    runs = rekey_series(cache, pathlib.Path(args.scenarios))
    for old, new in runs:
        print(f"series run {old} -> {new}")
    print(f"{len(records)} record(s), {len(runs)} series run(s) moved")
