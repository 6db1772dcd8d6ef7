#!/usr/bin/python3
"""The DEM step of the paper-scale injection scene, two builds alternating in one invocation.

Runs inputs/bench/in.injection_dem (the injection scene's DEM without the fluid, from a
prepared bonded sample) or, with --coupled, inputs/bench/in.injection_timed (the whole
injection step, fluid included), with each build in turn, --rounds times, and prints per run
the CPU time per DEM step of LAMMPS's sections (`timer full`: the section's time times its
%CPU, which leaves out the time other jobs held the core; "Other", which has none, times the
loop's) and the whole loop (loop time times
"% CPU use"), then the before/after ratio of each section per round and of the fastest runs.
Each build runs with its own input variables, so an older build can run the LAMMPS fixes
(`-var dem_fixes lammps`) and the new one its own (`cfddem`).

    /usr/bin/python3 tools/bench_injection_step.py --sample bonded.restart \\
        --before /work/main/build-dev/lmp_cfddem --before-vars dem_fixes=lammps \\
        --after build/lmp_cfddem --after-vars dem_fixes=cfddem [--steps 1000] [--rounds 3] [--np 1]

--before-env / --after-env NAME=VALUE set an environment variable for that build's runs (for
instance LD_LIBRARY_PATH to another libcfddem_lammps.so). The thermo rows of the two builds
are compared and reported (same digits, or the largest relative difference).
"""
import argparse
import os
import re
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
if not __package__:
    sys.path.insert(0, ROOT)
from tools.analysis.scene_log import run_timings  # noqa: E402

SECTIONS = ("Pair", "Neigh", "Comm", "Modify", "Other")


def pairs(words, what):
    out = {}
    for w in words or []:
        if "=" not in w:
            sys.exit(f"bench_injection_step: {what} takes NAME=VALUE, got '{w}'")
        k, v = w.split("=", 1)
        out[k] = v
    return out


def thermo_rows(text):
    """The thermo rows of the last run (lines of numbers after the last 'Step' header)."""
    lines = text.splitlines()
    start = max((i for i, l in enumerate(lines) if l.split()[:1] == ["Step"]), default=None)
    if start is None:
        return []
    rows = []
    for line in lines[start + 1:]:
        if line.startswith("Loop time"):
            break
        try:
            rows.append([float(w) for w in line.split()])
        except ValueError:
            continue
    return rows


def run_one(args, label, lmp, variables, env, work, index):
    out = os.path.join(work, f"{label}_{index}")
    os.makedirs(out, exist_ok=True)
    log = os.path.join(out, "log.lammps")
    if args.coupled:
        inp = os.path.join(ROOT, "inputs", "bench", "in.injection_timed")
        t_inject = args.steps * args.dt
        base = {"inputdir": os.path.join(ROOT, "inputs", "injection"), "scale": "1", "U": "5e-4",
                "dt": str(args.dt), "every": "20", "t_inject": repr(t_inject), "stop_drop": "0.1",
                "stop_hold": "1", "dump_every": "40000", "restart_every": "0", "stage": "inject",
                "sample": args.sample, "out": out}
    else:
        inp = os.path.join(ROOT, "inputs", "bench", "in.injection_dem")
        base = {"sample": args.sample, "dt": str(args.dt), "nsteps": str(args.steps)}
    base.update(variables)
    cmd = ([] if args.np == 1 else ["mpirun", "-np", str(args.np)]) + [lmp, "-in", inp, "-log", log]
    for k, v in base.items():
        cmd += ["-var", k, v]
    e = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    e.update(env)
    done = subprocess.run(cmd, cwd=out, env=e, capture_output=True, text=True)
    if done.returncode != 0:
        sys.exit(f"bench_injection_step: {label} failed:\n{done.stdout[-2000:]}{done.stderr[-2000:]}")
    with open(log, errors="replace") as f:
        text = f.read()
    run = run_timings(text.splitlines())[-1]
    steps = run["steps"]
    r = {"loop": run["loop_cpu"] / steps * 1e3, "wall": run["loop"] / steps * 1e3, "cpu": run["cpu"]}
    for s in SECTIONS:
        # "Other" has no %CPU of its own: the loop's is taken
        t, pct = run["sections"].get(s, (0.0, None))
        share = pct if pct is not None else (run["cpu"] if run["cpu"] else 100.0)
        r[s] = t * share / 100.0 / steps * 1e3
    r["rows"] = thermo_rows(text)
    return r


def load():
    with open("/proc/loadavg") as f:
        return f.read().split()[0]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--sample", required=True, help="a prepared paper-scale bonded sample (restart file)")
    ap.add_argument("--before", required=True, help="lmp_cfddem of the build before")
    ap.add_argument("--after", required=True, help="lmp_cfddem of the build after")
    ap.add_argument("--before-vars", nargs="*", default=[], metavar="NAME=VALUE")
    ap.add_argument("--after-vars", nargs="*", default=[], metavar="NAME=VALUE")
    ap.add_argument("--before-env", nargs="*", default=[], metavar="NAME=VALUE")
    ap.add_argument("--after-env", nargs="*", default=[], metavar="NAME=VALUE")
    ap.add_argument("--steps", type=int, default=1000, help="DEM steps per run (default 1000)")
    ap.add_argument("--dt", type=float, default=2.5e-5, help="DEM step, s (default 2.5e-5)")
    ap.add_argument("--rounds", type=int, default=3, help="alternating rounds (default 3)")
    ap.add_argument("--np", type=int, default=1, help="MPI ranks per run (default 1)")
    ap.add_argument("--coupled", action="store_true", help="the whole injection step (fluid included)")
    args = ap.parse_args()
    if args.steps < 1 or args.rounds < 1 or args.np < 1:
        sys.exit("bench_injection_step: --steps, --rounds and --np must be >= 1")
    args.sample = os.path.abspath(args.sample)
    if not os.path.isfile(args.sample):
        sys.exit(f"bench_injection_step: no sample file {args.sample}")
    builds = [("before", os.path.abspath(args.before), pairs(args.before_vars, "--before-vars"),
               pairs(args.before_env, "--before-env")),
              ("after", os.path.abspath(args.after), pairs(args.after_vars, "--after-vars"),
               pairs(args.after_env, "--after-env"))]
    results = {"before": [], "after": []}
    head = f"{'run':<10} {'round':>5} {'load':>5} {'loop':>7} " + " ".join(f"{s:>7}" for s in SECTIONS) + f" {'%CPU':>6} {'wall':>7}"
    print(f"{'coupled injection step' if args.coupled else 'DEM only'}, {args.steps} steps, {args.np} rank(s); "
          "ms of CPU per DEM step (per rank)")
    print(head)
    with tempfile.TemporaryDirectory(prefix="bench_injection_step_") as work:
        for rnd in range(args.rounds):
            for label, lmp, variables, env in builds:
                l0 = load()
                r = run_one(args, label, lmp, variables, env, work, rnd)
                results[label].append(r)
                print(f"{label:<10} {rnd + 1:>5} {l0:>5} {r['loop']:7.3f} " +
                      " ".join(f"{r[s]:7.3f}" for s in SECTIONS) + f" {r['cpu']:6.1f} {r['wall']:7.3f}",
                      flush=True)
    print("\nratio before/after per round (CPU):")
    print(f"{'round':>5} {'loop':>7} " + " ".join(f"{s:>7}" for s in ("Pair", "Modify")))
    for rnd in range(args.rounds):
        b, a = results["before"][rnd], results["after"][rnd]
        print(f"{rnd + 1:>5} {b['loop'] / a['loop']:7.3f} " +
              " ".join(f"{b[s] / a[s]:7.3f}" if a[s] > 0 else "      -" for s in ("Pair", "Modify")))
    fb = min(results["before"], key=lambda r: r["loop"])
    fa = min(results["after"], key=lambda r: r["loop"])
    print(f"fastest runs: before {fb['loop']:.3f} ms, after {fa['loop']:.3f} ms per step: {fb['loop'] / fa['loop']:.3f}x")
    # same physics: thermo rows of the two builds
    rb, ra = results["before"][0]["rows"], results["after"][0]["rows"]
    if len(rb) != len(ra) or not rb:
        print(f"thermo: {len(rb)} rows before, {len(ra)} after: not compared")
        return 1
    worst = 0.0
    for x, y in zip(rb, ra):
        for p, q in zip(x, y):
            if p != q:
                worst = max(worst, abs(p - q) / max(abs(p), abs(q)))
    print("thermo: every printed value the same" if worst == 0.0 else
          f"thermo: largest relative difference {worst:.3g}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
