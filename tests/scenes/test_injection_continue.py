#!/usr/bin/python3
"""An injection continued from its own restart file gives the run it continues.

The reduced injection scene (scale 0.15, guar, U 7e-2 m/s, the sample prepared once) runs
0.1 s of injection straight (the peak at about 0.05 s), with restart files every 1000 DEM steps; a second run reads
the restart file at 0.07 s (`-var continue yes -var resume FILE`) and goes on to the
same end. Asserted: the continued log says where it resumed; the two logs read together
(tools/analysis/scene_log.py: the continuation replaces the rows from its restart step) have
the straight run's steps and injection times exactly, its bond counts exactly and its inlet
pressure within 1e-3 relative; the running maximum carried through the restart (the scene's
printed P_max) equals the straight run's within 1e-3. (Not to round-off: a run's setup
computes the velocity-dependent forces, contact damping and drag, with full-step instead of
half-step velocities, so even the same run split in two at that step moves the pressure by
5.7e-5 relative 100 steps later; the restart adds 4e-6 to that. The restart itself is
checked bit for bit in the fix's unit tests, where both runs have the same setups.)

Usage: test_injection_continue.py LMP_CFDDEM
"""
import os
import shutil
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.join(HERE, "..", "..")
sys.path.insert(0, os.path.join(ROOT, "tools", "analysis"))
from scene_log import SceneLog  # noqa: E402

FAILURES = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        FAILURES.append(what)
    return cond


def run(lmp, out, log, extra):
    inputdir = os.path.join(ROOT, "inputs", "injection")
    cmd = [lmp, "-in", os.path.join(inputdir, "in.injection"), "-var", "inputdir", inputdir,
           "-var", "out", out, "-log", log, "-screen", "none", "-var", "scale", "0.15",
           "-var", "U", "0.07", "-var", "dump_every", "1000000000"] + extra
    proc = subprocess.run(cmd, cwd=out, capture_output=True, text=True, timeout=900)
    if proc.returncode:
        print(proc.stdout[-2000:], proc.stderr[-2000:])
    return proc.returncode


def main():
    lmp = sys.argv[1]
    with tempfile.TemporaryDirectory() as tmp:
        tmp = os.environ.get("KEEP_DIR", tmp)
        sample = os.path.join(tmp, "bonded.restart")
        if not check(run(lmp, tmp, os.path.join(tmp, "log.prep"), ["-var", "stage", "prepare",
                                                                    "-var", "sample", sample]) == 0,
                     "the sample is prepared"):
            return 1
        base = ["-var", "stage", "inject", "-var", "sample", sample, "-var", "restart_every", "1000"]
        common = base + ["-var", "t_inject", "0.1"]
        straight = os.path.join(tmp, "straight")
        os.mkdir(straight)
        check(run(lmp, straight, os.path.join(straight, "log.lammps"), common) == 0, "the straight run")
        # an interrupted run: the same command stopped 400 steps after the restart file of
        # the seventh multiple of 1000 steps (as if killed there; its log has those rows)
        state = open(os.path.join(straight, "inject.state")).read()
        step0 = int(float(state.split("variable step0 equal")[1].split()[0]))
        mid = (step0 // 1000 + 7) * 1000    # past the peak (about 0.05 s)
        restart = os.path.join(tmp, f"mid.{mid}.restart")
        cut = os.path.join(tmp, "cut")
        os.mkdir(cut)
        check(run(lmp, cut, os.path.join(cut, "log.lammps"),
                  base + ["-var", "t_inject", f"{(mid - step0 + 400) * 1e-5:.6g}"]) == 0,
              "the interrupted run")
        newer = max((os.path.join(cut, f) for f in ("inject.a.restart", "inject.b.restart")),
                    key=os.path.getmtime)
        shutil.copy(newer, restart)
        check(run(lmp, cut, os.path.join(cut, "log.2"),
                  common + ["-var", "continue", "yes", "-var", "resume", restart]) == 0,
              "the continued run")
        a = SceneLog(os.path.join(straight, "log.lammps"))
        b2 = SceneLog(os.path.join(cut, "log.2"))
        resumed = b2.param("resumed_at")
        check(resumed is not None and abs(resumed - (mid - step0) * 1e-5) < 1e-9,
              f"the continuation resumed at {resumed} s of injection (step {mid})")
        m = SceneLog(os.path.join(cut, "log.lammps"), os.path.join(cut, "log.2"))
        sa, sm = a.column("Step"), m.column("Step")
        check(sa == sm, f"the same steps ({len(sa)} rows straight, {len(sm)} merged)")
        ta, tm = a.time(), m.time()
        check(len(ta) == len(tm) and max(abs(x - y) for x, y in zip(ta, tm)) < 1e-12,
              "the same injection times")
        for col, tol in (("v_p_inlet", 1e-3), ("v_bonds_broken", 0.0), ("v_bonds_intact", 0.0)):
            va, vm = a.column(col), m.column(col)
            dev = max((abs(x - y) / max(abs(x), 1.0) for x, y in zip(va, vm) if x == x), default=1.0)
            check(len(va) == len(vm) and dev <= tol, f"{col} within {tol:g} relative (max {dev:.2g})")
        pa, pm = a.result("P_max"), b2.result("P_max")
        check(abs(pa / pm - 1) < 1e-3, f"the running maximum carried: P_max {pm} = {pa} Pa")
    print(f"{len(FAILURES)} failure(s)")
    return 1 if FAILURES else 0


if __name__ == "__main__":
    sys.exit(main())
