#!/usr/bin/python3
"""The injection scene run to its fracture peak and stopped by its stop criterion.

The reduced scene at scale 0.15 (about 2150 bonded particles, sigma3 1000 Pa, guar, a step
start) injected at U = 7e-2 m/s, fast enough that the inlet pressure peaks within a tenth of
a second and falls while bonds break. Asserted from the run itself, never from the paper's
numbers: the run stops by the criterion (the pressure stayed 10 % below its running maximum
for a whole window with bonds broken) before the end of t_inject; the analysis finds a
confirmed peak (a maximum followed by a 5 % drop), apart from the start-up spike of the step
start; the spike is larger than the peak and the scene's printed P_peak leaves it out (it
agrees with the analysis, which reads the thermo rows); the injection broke bonds, the first
before the run stopped; the last pressure lies at least 10 % below the peak; broken bonds
never decrease.

Usage: test_injection_peak.py LMP_CFDDEM [-var NAME VALUE ...]   (extra pairs: mutation checks)
"""
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.join(HERE, "..", "..")
sys.path.insert(0, os.path.join(ROOT, "tools", "analysis"))
import groups  # noqa: E402
from scene_log import SceneLog  # noqa: E402

FAILURES = []
T_INJECT = 1.0


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        FAILURES.append(what)
    return cond


def main():
    lmp, extra = sys.argv[1], sys.argv[2:]
    inputdir = os.path.join(ROOT, "inputs", "injection")
    with tempfile.TemporaryDirectory() as tmp:
        log_path = os.path.join(tmp, "log.lammps")
        cmd = [lmp, "-in", os.path.join(inputdir, "in.injection"), "-var", "inputdir", inputdir,
               "-var", "out", tmp, "-log", log_path, "-screen", "none",
               "-var", "scale", "0.15", "-var", "U", "0.07", "-var", "t_inject", str(T_INJECT),
               "-var", "stop_drop", "0.1", "-var", "stop_hold", "0.03",
               "-var", "dump_every", "1000000000"] + extra
        proc = subprocess.run(cmd, cwd=tmp, capture_output=True, text=True, timeout=900)
        if not check(proc.returncode == 0, f"lmp_cfddem exit status 0 (got {proc.returncode})"):
            print(proc.stdout[-2000:], proc.stderr[-2000:])
            return 1
        log = SceneLog(log_path)
        stopped = log.param("stopped_at")
        check(stopped is not None and stopped < 0.9 * T_INJECT,
              f"the stop criterion ended the injection before t_inject {T_INJECT} s (at {stopped} s)")
        r = groups.analyse(log)
        check(r["peak_confirmed"], f"a confirmed peak: P_peak {r['P_peak']:.1f} Pa at {r['t_peak']:.4g} s, "
              f"5 % below it by {r['t_confirmed']} s")
        spike = r["startup"]
        check(spike is not None and spike[0] > r["P_peak"],
              f"the step start's spike ({spike}) is reported apart and is larger than the peak")
        printed = log.result("P_peak")
        check(abs(printed / r["P_peak"] - 1) < 2e-3,
              f"the scene's printed P_peak {printed:.1f} Pa leaves the spike out and agrees with the "
              f"analysis {r['P_peak']:.1f} Pa within 0.2 %")
        broken = r.get("bonds_broken", 0)
        check(broken >= 1, f"the injection broke bonds ({broken})")
        tb = r["t_first_break"]
        check(tb is not None and tb < stopped,
              f"the first bond broke before the run stopped (at {tb} s after the start)")
        p = [v for v in log.column("v_p_inlet")]
        check(p[-1] <= 0.9 * r["P_peak"], f"the last pressure {p[-1]:.1f} Pa lies 10 % below the peak")
        b = [v for v in log.column("v_bonds_broken") if v == v]
        check(all(b2 >= b1 for b1, b2 in zip(b, b[1:])), "broken bonds never decrease")
    print(f"{len(FAILURES)} failure(s)")
    return 1 if FAILURES else 0


if __name__ == "__main__":
    sys.exit(main())
