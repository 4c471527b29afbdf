"""vtap against LAMMPS and LIGGGHTS on the same bed, side by side in one run (issue 7).

    .venv/bin/python engine/bench/bench_peers.py [--beds mono_10000] [--steps 500] [--repeats 2] [--threads 1,2]
    make bench-peers

The bed is a vtap checkpoint from build/bench-cache/ (poured by bench_engine.py). vtap writes the same grains
(positions, velocities, spins), material, cylinder, gravity and time step into a LAMMPS (GRANULAR) and a LIGGGHTS
deck with the damping mapped to be identical (peers/damping_map.py); each code runs warm-up steps, then the measured
steps. The codes run alternately (vtap, lammps, liggghts, vtap, ...) and the table shows medians over --repeats,
because this machine is shared and noisy. Per code and thread/rank count: ns per particle-step (loop wall time /
(grains x steps)), peak RSS of the largest process, steps per neighbour-list / triangulation rebuild, and the bulk
packing fraction after the run (all three must agree within 0.01, or the physics differs and the comparison is
void). The peers are installed from Debian when missing (scripts/apt-packages-peers.txt).
"""
from __future__ import annotations

import argparse
import json
import os
import re
import shutil
import statistics
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
REPO = HERE.parent.parent
sys.path.insert(0, str(HERE))

from bench_engine import DEFAULT_CACHE, bed_geometry, bed_packing_fraction, is_side_by_side, new_bed  # noqa: E402
from peers import data_file, decks  # noqa: E402
from peers.problem import load_bed  # noqa: E402

PACKING_AGREEMENT = 0.01
LOOP = re.compile(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms")
BUILDS = re.compile(r"Neighbor list builds\s*=\s*(\d+)")
PEERS = {"lammps": "lmp", "liggghts": "liggghts"}


def ensure_peers() -> None:
    if all(shutil.which(exe) for exe in PEERS.values()):
        return
    print("installing the peer codes from Debian ...", flush=True)
    subprocess.run([str(REPO / "scripts/install_apt_packages.sh"), str(REPO / "scripts/apt-packages-peers.txt")],
                   check=True)


def timed(cmd: list[str], cwd: Path, env: dict | None = None) -> tuple[str, int]:
    """Run under GNU time; (stdout, peak RSS in bytes of the largest process)."""
    out = subprocess.run(["/usr/bin/time", "-f", "VTAP_MAXRSS_KB %M", *cmd], cwd=cwd, env=env, capture_output=True,
                         text=True)
    if out.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed ({out.returncode}):\n{out.stdout[-2000:]}\n{out.stderr[-2000:]}")
    kb = int(re.search(r"VTAP_MAXRSS_KB (\d+)", out.stderr).group(1))
    return out.stdout, kb * 1024


def read_dump(path: Path):
    """Last frame of a LAMMPS-style custom dump (id x y z radius): positions and radii sorted by id."""
    import numpy as np

    lines = path.read_text().splitlines()
    start = max(i for i, line in enumerate(lines) if line.startswith("ITEM: ATOMS"))
    n = int(lines[start - 5])  # ITEM: NUMBER OF ATOMS / n / ITEM: BOX BOUNDS / 3 lines / ITEM: ATOMS
    rows = np.array([[float(v) for v in line.split()] for line in lines[start + 1:start + 1 + n]])
    rows = rows[np.argsort(rows[:, 0])]
    return rows[:, 1:4], rows[:, 4]


def run_peer(code: str, ranks: int, work: Path, bed, warmup: int, steps: int) -> dict:
    deck = work / f"in.{code}"
    dump = work / f"final_{code}_{ranks}.dump"
    dump.unlink(missing_ok=True)
    text = (decks.lammps(bed, work / "bed.data", dump, warmup, steps) if code == "lammps"
            else decks.liggghts(bed, work / "bed.data", dump, warmup, steps))
    deck.write_text(text)
    log = work / f"log_{code}_{ranks}.txt"
    exe = [PEERS[code], "-in", str(deck), "-log", str(log), "-screen", "none"]
    if ranks > 1:
        exe = ["mpirun", "--allow-run-as-root", "--oversubscribe", "--bind-to", "none", "-np", str(ranks), *exe]
    env = dict(os.environ, OMP_NUM_THREADS="1")
    _, rss = timed(exe, work, env)
    text = log.read_text()
    loops = LOOP.findall(text)
    if len(loops) < 2:
        raise RuntimeError(f"{code}: no measured loop in {log}")
    loop_s, _, n_steps, atoms = float(loops[-1][0]), int(loops[-1][1]), int(loops[-1][2]), int(loops[-1][3])
    if atoms != bed.n:
        raise RuntimeError(f"{code} lost grains: {atoms} of {bed.n} left (check the deck's walls and box)")
    builds = BUILDS.findall(text)
    measured_builds = int(builds[-1]) if builds else 0
    xyz, r = read_dump(dump)
    return dict(ns_per_particle_step=loop_s / (n_steps * atoms) * 1e9, wall_s=loop_s, peak_rss_bytes=rss,
                steps_per_rebuild=(n_steps / measured_builds) if measured_builds else float("inf"),
                packing_fraction=bed_packing_fraction(xyz, r, bed.cylinder_radius_m))


def run_vtap(threads: int, checkpoint: Path, work: Path, steps: int) -> dict:
    env = dict(os.environ)
    stdout, rss = timed([sys.executable, str(HERE / "bench_engine.py"), "--_measure", str(checkpoint), str(threads),
                         str(steps)], work, env)
    r = json.loads(stdout.strip().splitlines()[-1])
    per_1000 = r["rebuilds_per_1000"]
    return dict(ns_per_particle_step=r["ns_per_particle_step"], wall_s=r["wall_s"], peak_rss_bytes=rss,
                steps_per_rebuild=(1000.0 / per_1000) if per_1000 else float("inf"),
                packing_fraction=r["packing_fraction"])


def pour_problem(out: Path, time_s: float) -> tuple[str, Path, int]:
    """P3: the loose column bench_engine pours the 1e4 mono bed from, saved once as the common start."""
    name = "p3_pour_mono_10000"
    checkpoint = out / name / "initial.vtap"
    if not checkpoint.exists():
        checkpoint.parent.mkdir(parents=True, exist_ok=True)
        w = new_bed("mono", 10_000)
        w.max_overlap_ratio = 0.25  # landing grains overlap ~0.1 r for a moment (see bench_engine.new_bed)
        w.save(str(checkpoint))
        radius, _ = bed_geometry("mono", 10_000)
        checkpoint.with_suffix(".json").write_text(json.dumps(dict(kind="mono", n=10_000, settled=False,
                                                                   cylinder_radius_m=radius)))
    import vtap_engine as ve

    dt = ve.World.load(str(checkpoint)).dt_s
    return name, checkpoint, int(round(time_s / dt))


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--beds", default="mono_10000", help="comma-separated cached beds (build/bench-cache/<name>.vtap)")
    ap.add_argument("--cache", type=Path, default=DEFAULT_CACHE)
    ap.add_argument("--steps", type=int, default=500, help="measured steps per run")
    ap.add_argument("--warmup", type=int, default=20, help="steps before the measured ones (vtap: fixed at 20)")
    ap.add_argument("--repeats", type=int, default=2, help="rounds of A B C (medians over these)")
    ap.add_argument("--threads", default="1,2", help="thread / MPI rank counts")
    ap.add_argument("--codes", default="vtap,lammps,liggghts")
    ap.add_argument("--out", type=Path, default=REPO / "build" / "bench-peers")
    ap.add_argument("--pour", action="store_true",
                    help="also P3: pour the 1e4 mono bed from its loose column (all codes from the same column) for "
                         "--pour-time-s and compare the packing fractions (minutes per code)")
    ap.add_argument("--pour-time-s", type=float, default=0.3, help="simulated time of the P3 pour")
    args = ap.parse_args()
    args.out = args.out.resolve()  # the peers run with the work directory as cwd
    codes = args.codes.split(",")
    if set(codes) - {"vtap", *PEERS}:
        ap.error(f"--codes: unknown {sorted(set(codes) - {'vtap', *PEERS})}; allowed: vtap, lammps, liggghts")
    if any(c in PEERS for c in codes):
        ensure_peers()
    counts = [int(t) for t in args.threads.split(",")]
    results: list[dict] = []
    problems = [(name, args.cache / f"{name}.vtap", args.steps) for name in args.beds.split(",")]
    if args.pour:
        problems.append(pour_problem(args.out, args.pour_time_s))
    for name, checkpoint, steps in problems:
        kind, _, count = name.rpartition("_")
        if count.isdigit() and is_side_by_side(kind, int(count)):
            print(f"{name}: copies in cylinders side by side; the peers' decks have one cylinder (P2 runs on "
                  "single-cylinder beds)", file=sys.stderr)
            return 2
        if not checkpoint.exists():
            print(f"{checkpoint} missing: pour it first (engine/bench/bench_engine.py --pour-only)", file=sys.stderr)
            return 2
        meta = json.loads(checkpoint.with_suffix(".json").read_text())
        bed = load_bed(checkpoint)
        work = args.out / name
        work.mkdir(parents=True, exist_ok=True)
        data_file.write(bed, work / "bed.data")
        print(f"{name}: {bed.n} grains, dt {bed.dt_s:.3g} s, {steps} measured steps, settled={meta['settled']}",
              flush=True)
        for rep in range(args.repeats):
            for threads in counts:
                for code in codes:
                    t0 = time.time()
                    r = (run_vtap(threads, checkpoint, work, steps) if code == "vtap"
                         else run_peer(code, threads, work, bed, args.warmup, steps))
                    r.update(bed=name, n=bed.n, code=code, threads=threads, repeat=rep,
                             load=os.getloadavg()[0])
                    results.append(r)
                    print(f"  round {rep + 1} {code:8s} x{threads}: {r['ns_per_particle_step']:7.0f} ns/particle-step,"
                          f" packing {r['packing_fraction']:.4f}, {time.time() - t0:.0f} s wall, load {r['load']:.1f}",
                          flush=True)
    (args.out / "results.json").write_text(json.dumps(results, indent=1))
    print_table(results, counts, codes)
    return 0


def print_table(results: list[dict], counts: list[int], codes: list[str]) -> None:
    def med(rows, key):
        return statistics.median(r[key] for r in rows)

    print()
    print(f"{'bed':<19} {'code':<9} {'x':>2} {'ns/p-step':>9} {'vs vtap':>8} {'steps/rebuild':>13} "
          f"{'peak RSS MB':>11} {'B/grain':>8} {'packing':>8}")
    void = False
    for bed in dict.fromkeys(r["bed"] for r in results):
        for threads in counts:
            rows = {c: [r for r in results if r["bed"] == bed and r["threads"] == threads and r["code"] == c]
                    for c in codes}
            ref = med(rows["vtap"], "ns_per_particle_step") if rows.get("vtap") else None
            phi_ref = med(rows["vtap"], "packing_fraction") if rows.get("vtap") else None
            for c in codes:
                if not rows[c]:
                    continue
                ns, phi = med(rows[c], "ns_per_particle_step"), med(rows[c], "packing_fraction")
                ratio = f"{ref / ns:8.2f}" if ref and c != "vtap" else f"{'':>8}"
                n = rows[c][0]["n"]
                flag = ""
                if phi_ref is not None and abs(phi - phi_ref) > PACKING_AGREEMENT:
                    flag, void = " DIFFERS", True
                print(f"{bed:<19} {c:<9} {threads:>2} {ns:>9.0f} {ratio} {med(rows[c], 'steps_per_rebuild'):>13.0f} "
                      f"{med(rows[c], 'peak_rss_bytes') / 1e6:>11.1f} {med(rows[c], 'peak_rss_bytes') / n:>8.0f} "
                      f"{phi:>8.4f}{flag}")
    print(f"(medians of {len({r['repeat'] for r in results})} alternating rounds; 'vs vtap' = vtap ns / peer ns, "
          "below 1 means vtap is faster; x = threads (vtap) or MPI ranks (peers); peak RSS of the largest process "
          "(B/grain includes the program itself); packing: bulk fraction 2 diameters from wall, base and surface; "
          f"load average now {os.getloadavg()[0]:.1f} on {os.cpu_count()} CPUs)")
    if void:
        print(f"WARNING: packing fractions differ by more than {PACKING_AGREEMENT}: the physics differs, the "
              "comparison is void for that bed")


if __name__ == "__main__":
    sys.exit(main())
