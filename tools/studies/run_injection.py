#!/usr/bin/python3
"""One injection case that survives interruptions: prepare the bonded sample once, inject
with restart files at intervals, and on a rerun of the same command continue from the newer
restart file; at the end, the analysis of the run and all its continuations.

    tools/studies/run_injection.py --out DIR [--np 2] [--restart-every 20000]
        [--var NAME VALUE ...]          (both stages: scale, sigma3, E, fluid, U, ...)
        [--inject-var NAME VALUE ...]   (injection only: dt, every, t_inject, stop_drop, ...)

In DIR: bonded.restart and log.prepare (the sample), log.inject.1, log.inject.2, ... (the
injection and its continuations), inject.a/b.restart, inject.state, inject.pmax (the scene's
continuation files, inputs/README.md), the dumps and fluid snapshots. A case is finished when
its last log ends with LAMMPS's "Total wall time" line after the injection's result lines;
then a rerun only prints the analysis, unless it asks for a longer t_inject than a run that
reached its own end (its stop criterion did not end it): that run is continued from its
newer restart file to the new end. Example, the paper's base case at the recommended
setting (docs/accuracy.md), stopped once its peak is past:

    tools/studies/run_injection.py --out out/paper_guar_1.4e-3 --np 2 \\
        --var scale 1 --var U 1.4e-3 \\
        --inject-var dt 2.5e-5 --inject-var every 20 --inject-var t_inject 90 \\
        --inject-var stop_drop 0.1 --inject-var stop_hold 1 --inject-var dump_every 20000
"""
import argparse
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))
if not __package__:  # run as a script: the repository root on the path makes `tools` importable
    sys.path.insert(0, os.path.abspath(__file__).rsplit(os.sep + "tools" + os.sep, 1)[0])
from tools.analysis import groups  # noqa: E402
from tools.analysis.scene_log import SceneLog  # noqa: E402


def injection_logs(folder):
    """The injection's logs in DIR, in order: log.inject.1, log.inject.2, ..."""
    if not os.path.isdir(folder):
        return []
    logs = [f for f in os.listdir(folder) if f.startswith("log.inject.")]
    return [os.path.join(folder, f) for f in sorted(logs, key=lambda f: int(f.rsplit(".", 1)[1]))]


def finished(log):
    """The log ends after the injection's result lines: that run is over."""
    if not os.path.exists(log):
        return False
    with open(log, errors="replace") as f:
        text = f.read()
    return "cfddem: result bonds intact" in text and "Total wall time" in text


def asks_for_longer(log, t_inject):
    """A finished run that reached its own t_inject (its stop criterion did not end it), asked
    now for a longer t_inject: it is continued from its newer restart file to the new end."""
    if t_inject is None:
        return False
    params = SceneLog(log).params
    t_old, stopped = params.get("t_inject"), params.get("stopped_at")
    if not isinstance(t_old, float):
        return False
    dt = params.get("dt") if isinstance(params.get("dt"), float) else 0.0
    reached_end = not isinstance(stopped, float) or stopped >= t_old - 1.5 * dt
    return reached_end and t_inject > t_old * (1 + 1e-9)


def injection_done(folder, t_inject=None):
    """True when the case in DIR has nothing left to run (for a run asked for t_inject s)."""
    logs = injection_logs(folder)
    return bool(logs) and finished(logs[-1]) and not asks_for_longer(logs[-1], t_inject)


def lammps(args, log, pairs):
    inputdir = os.path.join(ROOT, "inputs", "injection")
    cmd = ([] if args.np <= 1 else ["mpirun", "-np", str(args.np)]) + [
        args.lmp, "-in", os.path.join(inputdir, "in.injection"), "-var", "inputdir", inputdir,
        "-var", "out", args.out, "-log", log, "-screen", "none"]
    for name, value in pairs:
        cmd += ["-var", name, value]
    print("run_injection: " + " ".join(cmd), flush=True)
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    rc = subprocess.run(cmd, env=env).returncode
    if rc:
        sys.exit(f"run_injection: lmp_cfddem failed (exit {rc}); see {log}")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", required=True)
    ap.add_argument("--lmp", default=os.path.join(ROOT, "build", "lmp_cfddem"))
    ap.add_argument("--np", type=int, default=1)
    ap.add_argument("--restart-every", type=int, default=20000,
                    help="DEM steps between restart files of the injection (default 20000)")
    ap.add_argument("--var", nargs=2, action="append", default=[], metavar=("NAME", "VALUE"))
    ap.add_argument("--inject-var", nargs=2, action="append", default=[],
                    metavar=("NAME", "VALUE"))
    ap.add_argument("--k", type=float,
                    help="permeability (m^2) measured on this sample (inputs/permeability) for Pi1 "
                         "and Pi2; without it they are not given")
    args = ap.parse_args(argv)
    if args.k is not None and not args.k > 0:
        ap.error(f"--k must be > 0 (m^2), got {args.k}")
    if args.restart_every < 1:
        ap.error("--restart-every must be >= 1")
    args.out = os.path.abspath(args.out)
    os.makedirs(args.out, exist_ok=True)
    both = [tuple(p) for p in args.var]
    sample = os.path.join(args.out, "bonded.restart")
    if not os.path.exists(sample):
        lammps(args, os.path.join(args.out, "log.prepare"),
               both + [("stage", "prepare"), ("sample", sample)])
    logs = injection_logs(args.out)
    inject = both + [tuple(p) for p in args.inject_var] + [
        ("stage", "inject"), ("sample", sample), ("restart_every", str(args.restart_every))]
    t_inject = dict(args.inject_var).get("t_inject")
    t_inject = float(t_inject) if t_inject is not None else None
    if not injection_done(args.out, t_inject):
        restarts = [p for p in (os.path.join(args.out, f"inject.{x}.restart") for x in "ab")
                    if os.path.exists(p)]
        log = os.path.join(args.out, f"log.inject.{len(logs) + 1}")
        if logs and restarts and os.path.exists(os.path.join(args.out, "inject.state")):
            newer = max(restarts, key=os.path.getmtime)
            if finished(logs[-1]):
                print(f"run_injection: continuing the finished run to t_inject {t_inject:g} s "
                      f"from {os.path.basename(newer)}", flush=True)
            lammps(args, log, inject + [("continue", "yes"), ("resume", newer)])
        elif logs and finished(logs[-1]):
            sys.exit(f"run_injection: {args.out} holds a finished run and no restart file to "
                     f"continue it to t_inject {t_inject:g} s from (it ran with --restart-every "
                     "longer than the run?); remove its log.inject.* to run it anew")
        else:
            for old in logs:          # an injection that never wrote a restart file: anew
                os.remove(old)
            log = os.path.join(args.out, "log.inject.1")
            lammps(args, log, inject)
        logs = injection_logs(args.out)
    log = SceneLog(*logs)
    if args.k is None:
        print("run_injection: no Pi1 or Pi2 below without the permeability of this sample: pass "
              "--k with it (inputs/permeability; tools/studies/study.py does so for its cases)")
    print(groups.report(groups.analyse(log, k=args.k)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
