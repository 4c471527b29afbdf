"""The machine-ceiling benchmark (engine/bench/bench_pair.py): runs its three kinds of run and names a missing bed."""
import pathlib
import re
import subprocess
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent.parent / "engine" / "bench"))

import bench_scale  # noqa: E402

BENCH_PAIR = pathlib.Path(__file__).resolve().parent.parent / "engine" / "bench" / "bench_pair.py"


def test_a_round_times_one_run_alone_two_at_once_and_one_on_two_threads(tmp_path):
    bed = tmp_path / "lattice.vtap"
    bench_scale.lattice_bed(1000, threads=1).save(str(bed))
    out = subprocess.run([sys.executable, str(BENCH_PAIR), "--bed", str(bed), "--steps", "10", "--rounds", "1"],
                         capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr
    line = next(x for x in out.stdout.splitlines() if x.startswith("round 1:"))
    found = re.search(r"alone\s+([\d.]+) ns .* at once\s+([\d.]+) and\s+([\d.]+) .* 2-thread run\s+([\d.]+)", line)
    assert found and all(float(x) > 0 for x in found.groups()), line  # alone, the pair's two, two threads
    assert re.search(r"median: two independent runs \d+\.\d\dx one alone .* one 2-thread run \d+\.\d\dx", out.stdout)


def test_a_missing_bed_is_named(tmp_path):
    missing = tmp_path / "none.vtap"
    out = subprocess.run([sys.executable, str(BENCH_PAIR), "--bed", str(missing)], capture_output=True, text=True,
                         timeout=60)
    assert out.returncode != 0 and f"--bed {missing}: no such checkpoint" in out.stderr
