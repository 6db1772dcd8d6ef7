#!/usr/bin/python3
"""DEM speed benchmark: pair gran/jkr/bond against LAMMPS pair granular (jkr, mindlin).

Runs inputs/bench/in.bench (the paper's 0.6 x 0.3 m cell, one layer of about 52000 bonded
2 mm spheres) once with each pair style and the same pair_coeff line, in this one
invocation, on one core (or --np MPI ranks). It checks that both styles give the same forces right after setup
(every contact bonded, so gran/jkr/bond must equal pair granular jkr) and prints the ratio
of LAMMPS's "Pair" timing rows (the speed of the pair styles; neighbour lists,
communication and integration are shared) and of the whole loop.

    /usr/bin/python3 tools/bench_dem.py [--scale 0.05] [--steps 200] [--repeat 3]

--scale is the fraction of the cell area (1 = paper size); --repeat runs each style that
many times, alternating, and keeps each one's fastest run (the machine may be shared).
Ratios are printed for wall-clock time and for CPU time ('timer full' in the input): on a
shared core the CPU-time ratio is the one to trust.
Exit status 1 when the forces disagree or a run fails.
"""
import argparse
import os
import re
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
if not __package__:  # run as a script: the repository root on the path makes `tools` importable
    sys.path.insert(0, os.path.abspath(__file__).rsplit(os.sep + "tools" + os.sep, 1)[0])
from tools.analysis.scene_log import run_timings  # noqa: E402

STYLES = (("ours", "gran/jkr/bond"), ("lammps", "granular"))


def parse_log(path):
    """Loop time, Pair row (avg) and step count of the last run in a LAMMPS log."""
    with open(path, errors="replace") as f:
        runs = run_timings(f.readlines())
    if not runs:
        return {"loop": None, "pair": None, "steps": None, "atoms": None, "cpu": None,
                "pair_cpu": None, "loop_cpu": None}
    r = runs[-1]
    pair, pair_pct = r["sections"].get("Pair", (None, None))
    # With 'timer full' the row also has the section's %CPU (CPU over wall time).
    return {"loop": r["loop"], "pair": pair, "steps": r["steps"], "atoms": r["atoms"],
            "cpu": r["cpu"], "pair_cpu": pair * pair_pct / 100.0 if pair_pct is not None else None,
            "loop_cpu": r["loop"] * r["cpu"] / 100.0 if r["cpu"] else None}


def read_forces(path):
    """Per-atom forces of a sorted custom dump (id fx fy fz) as a list of tuples."""
    with open(path) as f:
        lines = f.read().splitlines()
    start = next(i for i, l in enumerate(lines) if l.startswith("ITEM: ATOMS")) + 1
    return [tuple(float(w) for w in l.split()) for l in lines[start:] if l.strip()]


def printed(path, tag):
    with open(path, errors="replace") as f:
        values = re.findall(tag + r" (\S+)", f.read())
    return float(values[-1]) if values else float("nan")


def run_style(lmp, workdir, tag, pair, scale, steps, attempt, np):
    log = os.path.join(workdir, f"log.{tag}.{attempt}")
    launch = ["mpirun", "-np", str(np)] if np > 1 else []
    cmd = launch + [lmp, "-in", os.path.join(ROOT, "inputs", "bench", "in.bench"),
           "-var", "inputdir", os.path.join(ROOT, "inputs", "bench"),
           "-var", "pair", pair, "-var", "tag", tag, "-var", "scale", str(scale),
           "-var", "nsteps", str(steps), "-log", log, "-screen", "none"]
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    result = subprocess.run(cmd, cwd=workdir, env=env)
    if result.returncode != 0:
        sys.exit(f"bench_dem: the {pair} run failed (exit {result.returncode}); see {log}")
    return log


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scale", type=float, default=1.0,
                        help="fraction of the 0.6 x 0.3 m cell area (default 1)")
    parser.add_argument("--steps", type=int, default=1000, help="timed steps (default 1000)")
    parser.add_argument("--repeat", type=int, default=1,
                        help="runs per style, fastest kept (default 1)")
    build = os.environ.get("CFDDEM_BUILD_DIR", os.path.join(ROOT, "build"))
    parser.add_argument("--lmp", default=os.path.join(build, "lmp_cfddem"),
                        help="lmp_cfddem to run (default: build/lmp_cfddem)")
    parser.add_argument("--workdir", default=os.path.join(build, "bench_dem"))
    parser.add_argument("--np", type=int, default=1,
                        help="MPI ranks per run (default 1: no mpirun)")
    parser.add_argument("--tol", type=float, default=1e-9,
                        help="max force difference relative to the largest force")
    args = parser.parse_args()
    args.lmp = os.path.abspath(args.lmp)
    args.workdir = os.path.abspath(args.workdir)    # the runs start in it
    if not (args.scale > 0.0) or args.steps < 1 or args.repeat < 1 or args.np < 1:
        parser.error("need --scale > 0, --steps >= 1, --repeat >= 1 and --np >= 1")
    if not os.access(args.lmp, os.X_OK):
        sys.exit(f"bench_dem: {args.lmp} not found (build it, or pass --lmp)")
    os.makedirs(args.workdir, exist_ok=True)
    os.environ.setdefault("OMP_NUM_THREADS", "1")

    best = {}
    for attempt in range(args.repeat):
        this = {}
        for tag, pair in STYLES:
            log = run_style(args.lmp, args.workdir, tag, pair, args.scale, args.steps, attempt,
                            args.np)
            timing = parse_log(log)
            this[tag] = timing
            timing["fsum_end"] = printed(log, "BENCH_FSUM_END")
            key = lambda t: t["pair_cpu"] or t["pair"]
            if tag not in best or key(timing) < key(best[tag]):
                best[tag] = timing
        o, l = this["ours"], this["lammps"]
        cpu = (f", CPU time {l['pair_cpu'] / o['pair_cpu']:.2f}x"
               if o["pair_cpu"] and l["pair_cpu"] else "")
        print(f"bench_dem: run {attempt + 1}: Pair ratio {l['pair'] / o['pair']:.2f}x wall-clock"
              f"{cpu} (Pair {o['pair']:.4f} s vs {l['pair']:.4f} s)")

    ours = read_forces(os.path.join(args.workdir, "forces.ours.dump"))
    ref = read_forces(os.path.join(args.workdir, "forces.lammps.dump"))
    fmax = max(max(abs(c) for c in r[1:]) for r in ref)
    same_ids = len(ours) == len(ref) and all(a[0] == b[0] for a, b in zip(ours, ref))
    dmax = max(max(abs(a[k] - b[k]) for k in (1, 2, 3)) for a, b in zip(ours, ref))
    total = lambda rows: sum((r[1] ** 2 + r[2] ** 2 + r[3] ** 2) ** 0.5 for r in rows)

    o, l = best["ours"], best["lammps"]
    cores = "1 core" if args.np == 1 else f"{args.np} MPI ranks"
    print(f"bench_dem: {o['atoms']} particles, {o['steps']} steps, {cores}, "
          f"fastest of {args.repeat} run(s) per style (work folder {args.workdir})")
    print(f"bench_dem: {'style':<16} {'Pair (s)':>10} {'loop (s)':>10} {'us/particle-step':>17}"
          f" {'CPU use':>8}")
    for tag, pair in STYLES:
        t = best[tag]
        per = 1e6 * t["pair"] / (t["atoms"] * t["steps"])
        # LAMMPS's "% CPU use" below 100 means the core was shared during that run.
        print(f"bench_dem: {pair:<16} {t['pair']:>10.4f} {t['loop']:>10.4f} {per:>17.4f}"
              f" {t['cpu']:>7.1f}%")
    print(f"bench_dem: Pair ratio (granular / gran/jkr/bond) {l['pair'] / o['pair']:.2f}x, "
          f"whole loop {l['loop'] / o['loop']:.2f}x (wall-clock time)")
    if o["pair_cpu"] and l["pair_cpu"]:
        # CPU time does not count the time a shared core spent on other processes.
        print(f"bench_dem: Pair ratio {l['pair_cpu'] / o['pair_cpu']:.2f}x, whole loop "
              f"{l['loop_cpu'] / o['loop_cpu']:.2f}x (CPU time: Pair {o['pair_cpu']:.4f} s vs "
              f"{l['pair_cpu']:.4f} s)")
    print(f"bench_dem: forces after setup (all bonded): max |df| {dmax:.3e} N of max |f| "
          f"{fmax:.3e} N; sum |f| {total(ours):.12g} vs {total(ref):.12g} N")
    rel_end = abs(o["fsum_end"] - l["fsum_end"]) / max(abs(l["fsum_end"]), 1e-300)
    print(f"bench_dem: sum |f| after {o['steps']} steps: {o['fsum_end']:.12g} vs "
          f"{l['fsum_end']:.12g} N (relative difference {rel_end:.2e})")
    if not same_ids or not dmax <= args.tol * fmax:
        print("bench_dem: FORCES DISAGREE", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
