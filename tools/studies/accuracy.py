#!/usr/bin/python3
"""What accuracy costs in time: the knobs that trade accuracy for speed, priced one at a time
on one prepared sample of the injection scene, then combined.

The scene is inputs/injection/in.injection (default: scale 0.25, guar, E 1 MPa, sigma3
1000 Pa, U 2e-2 m/s, a step start, a case that reaches its fracture peak within a fraction of
a second). The study
  1. prepares the bonded sample once (`-var stage prepare`, the scene's default settings);
  2. injects at the paper's settings (the baseline: dt 1e-5 s, every 10, cell 6 mm, ...)
     until the peak is past (the scene's stop criterion: the pressure stays `--stop-drop`
     below its maximum for `--stop-hold` s with bonds broken); its injection time T, rounded
     up, is the duration of every other case, so all cases see the same history;
  3. runs each knob's settings from the same sample (`-var stage inject`), the others at the
     baseline: the DEM step (at a fixed coupling interval), the coupling interval, the fluid
     cell, the pressure and momentum tolerances, the Picard passes, the void-fraction mapping
     and its smoothing length;
  4. with --combine, the combinations of each knob's cheapest setting that stayed within
     --target (relative error of P_peak) of that knob's finest setting: the DEM step with
     the coupling interval, then every numerical knob (the void-fraction mapping and its
     smoothing are model choices: priced, not combined).
For each case it records the CPU time of the injection run (LAMMPS's loop time times its CPU
use: the machine may be shared) and what users read off a run: the peak pressure and its time
(tools/analysis/groups.py: a start-up spike is no peak; a maximum the run does not see the
pressure fall from is "no peak"), the time of the first bond broken by the injection, the
bonds broken by T, and the reach of the broken bonds (largest distance from the wellbore
mouth of a particle that lost a bond during the injection, minus the wellbore radius). Errors
are given against the knob's finest setting and against the baseline. It writes
`accuracy.txt` (the table), `accuracy.csv` and `pareto.png` (P_peak error against time, the
Pareto front drawn) in --out.

A case whose log is complete is not run again, so an interrupted study continues where it
stopped when the same command is run again.

  tools/studies/accuracy.py [--lmp build/lmp_cfddem] [--out out/accuracy] [--jobs 2]
      [--knobs dt,interval,cell,tol,mtol,picard,vf,smooth] [--combine] [--target 0.02]
      [--scale 0.25] [--U 2e-2] [--sigma3 1000] [--fluid guar] [--E 1e6]
"""
import argparse
import csv
import math
import os
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))
if not __package__:  # run as a script: the repository root on the path makes `tools` importable
    sys.path.insert(0, os.path.abspath(__file__).rsplit(os.sep + "tools" + os.sep, 1)[0])
from tools.analysis import fracture, groups  # noqa: E402
from tools.analysis.scene_log import SceneLog, run_timings  # noqa: E402

# The paper's settings (the scene's defaults): the baseline of every knob.
BASELINE = {"dt": 1e-5, "interval": 1e-4, "cell": 0.006, "tol": 1e-8, "mtol": 1e-10,
            "picard": (5e-2, 2), "vf": "divided", "smooth": 0.004}

# Each knob's settings, finest (the knob's reference) first. dt is swept at the baseline's
# coupling interval (every = interval/dt), the interval at the baseline's dt.
KNOBS = {
    "dt": [5e-6, 1e-5, 2e-5, 2.5e-5, 5e-5, 1e-4],
    "interval": [1e-5, 2e-5, 5e-5, 1e-4, 2e-4, 5e-4],
    "cell": [0.004, 0.005, 0.006, 0.0075, 0.01],
    "tol": [1e-10, 1e-8, 1e-6, 1e-4],
    "mtol": [1e-12, 1e-10, 1e-8, 1e-6],
    "picard": [(0.0, 5), (5e-2, 2), (5e-2, 1)],
    "vf": ["divided", "centre"],
    "smooth": [0.004, 0.002, 0.006, 0.0],
}
# Knobs with no finer end (model choices): their reference is the baseline's value.
NO_FINEST = {"vf", "smooth"}
# --combine: (title, knobs) each run with those knobs at their cheapest good setting.
COMBINATIONS = [("time steps", ("dt", "interval")),
                ("all numerics", ("dt", "interval", "cell", "tol", "mtol", "picard"))]


def rayleigh_step(radius, rho, E, nu):
    """Rayleigh time step (s) of a sphere: pi r sqrt(rho/G) / (0.1631 nu + 0.8766)."""
    G = E / (2.0 * (1.0 + nu))
    return math.pi * radius * math.sqrt(rho / G) / (0.1631 * nu + 0.8766)


def label(knob, value):
    if knob == "picard":
        return f"picard tol {value[0]:g} max {value[1]}"
    if isinstance(value, str):
        return f"{knob} {value}"
    return f"{knob} {value:g}"


def case_name(settings):
    """Folder name of a setting: the knobs that differ from the baseline ('baseline' if none)."""
    parts = []
    for knob in KNOBS:
        v = settings[knob]
        if v == BASELINE[knob]:
            continue
        if knob == "picard":
            parts.append(f"picard{v[0]:g}x{v[1]}")
        elif isinstance(v, str):
            parts.append(f"{knob}-{v}")
        else:
            parts.append(f"{knob}{v:g}")
    return "_".join(parts) if parts else "baseline"


def scene_vars(settings):
    """-var pairs of a setting. every = interval/dt must be a whole number >= 1."""
    every = settings["interval"] / settings["dt"]
    if abs(every - round(every)) > 1e-6 * every or round(every) < 1:
        raise ValueError(f"interval {settings['interval']:g} s is not a whole number of "
                         f"DEM steps of {settings['dt']:g} s")
    return [("dt", f"{settings['dt']:g}"), ("every", str(int(round(every)))),
            ("cell", f"{settings['cell']:g}"), ("tol", f"{settings['tol']:g}"),
            ("mtol", f"{settings['mtol']:g}"), ("picard_tol", f"{settings['picard'][0]:g}"),
            ("picard_max", str(settings["picard"][1])), ("vf", settings["vf"]),
            ("smooth", f"{settings['smooth']:g}")]


def single_knob_cases(knobs):
    """(knob, value, settings) for every setting of the chosen knobs, the baseline once."""
    cases = [(None, None, dict(BASELINE))]
    for knob in knobs:
        for value in KNOBS[knob]:
            if value == BASELINE[knob]:
                continue
            s = dict(BASELINE)
            s[knob] = value
            cases.append((knob, value, s))
    return cases


def pareto_front(points):
    """Indices of the points (time, error) no other point beats in both (<=, one <)."""
    front = []
    for i, (t, e) in enumerate(points):
        if any((t2 <= t and e2 <= e and (t2 < t or e2 < e))
               for j, (t2, e2) in enumerate(points) if j != i):
            continue
        front.append(i)
    return sorted(front, key=lambda i: points[i][0])


def cheapest_within(rows, target):
    """For each knob, the value whose case cost least while its P_peak stayed within target
    (relative) of the knob's reference with the peak confirmed; the baseline value when none
    did better. rows: dicts with knob, value, cpu, err_ref, confirmed."""
    choice = {}
    for knob in {r["knob"] for r in rows if r["knob"]}:
        best = None
        for r in rows:
            if r["knob"] != knob or not r["confirmed"] or r["err_ref"] is None:
                continue
            if abs(r["err_ref"]) <= target and (best is None or r["cpu"] < best["cpu"]):
                best = r
        choice[knob] = best["value"] if best else BASELINE[knob]
    return choice


def loop_cpu(path):
    """CPU seconds of the last run of a LAMMPS log (loop time x CPU use), its wall time and
    its DEM steps."""
    with open(path, errors="replace") as f:
        runs = run_timings(f.readlines())
    if not runs:
        return None, None, None
    return runs[-1]["loop_cpu"], runs[-1]["loop"], runs[-1]["steps"]


def complete(log_path):
    if not os.path.exists(log_path):
        return False
    with open(log_path, errors="replace") as f:
        return "Total wall time" in f.read()


def run_case(args, folder, extra):
    os.makedirs(folder, exist_ok=True)
    log = os.path.join(folder, "log.lammps")
    if complete(log):
        return log
    inputdir = os.path.join(ROOT, "inputs", "injection")
    cmd = [args.lmp, "-in", os.path.join(inputdir, "in.injection"), "-var", "inputdir",
           inputdir, "-var", "out", folder, "-log", log, "-screen", "none"]
    for name, value in extra:
        cmd += ["-var", name, str(value)]
    print("accuracy: " + " ".join(cmd), flush=True)
    with open(os.path.join(folder, "screen.txt"), "w") as screen:
        rc = subprocess.run(cmd, stdout=screen, stderr=subprocess.STDOUT).returncode
    if rc:
        raise SystemExit(f"accuracy: run failed (exit {rc}); see {log}")
    return log


def scene_common(args):
    return [("scale", args.scale), ("fluid", args.fluid), ("U", args.U),
            ("sigma3", args.sigma3), ("E", args.E)]


def measure(log_path):
    """The numbers a user reads off one injection run."""
    log = SceneLog(log_path)
    r = groups.analyse(log)
    cpu, wall, steps = loop_cpu(log_path)
    folder = os.path.dirname(log_path)
    frac = fracture.diagnose(folder, *fracture.mouth_of(log))
    reach = frac["reach"] if frac else None
    return {"P_peak": r["P_peak"], "t_peak": r["t_peak"], "confirmed": r["peak_confirmed"],
            "t_first_break": r["t_first_break"], "bonds": r.get("bonds_broken"),
            "reach": reach, "cpu": cpu, "wall": wall, "steps": steps,
            "fluid_steps": steps // int(log.param("every")) if steps else None}


def rel(a, b):
    if a is None or b is None or b == 0:
        return None
    return (a - b) / b


def fmt_err(e, confirmed=True):
    if e is None:
        return "-"
    return f"{100 * e:+.2f}%" + ("" if confirmed else " >")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--lmp", default=os.path.join(ROOT, "build", "lmp_cfddem"))
    ap.add_argument("--out", default=os.path.join(ROOT, "out", "accuracy"))
    ap.add_argument("--knobs", default=",".join(KNOBS),
                    help="comma-separated subset of " + ",".join(KNOBS))
    ap.add_argument("--jobs", type=int, default=1, help="cases run at once (default 1)")
    ap.add_argument("--combine", action="store_true",
                    help="also run the combination of each knob's cheapest good setting")
    ap.add_argument("--target", type=float, default=0.02,
                    help="relative P_peak error a setting may have (default 0.02)")
    ap.add_argument("--scale", type=float, default=0.25)
    ap.add_argument("--U", type=float, default=2e-2)
    ap.add_argument("--sigma3", type=float, default=1000.0)
    ap.add_argument("--fluid", default="guar")
    ap.add_argument("--E", type=float, default=1e6)
    ap.add_argument("--stop-drop", type=float, default=0.1)
    ap.add_argument("--stop-hold", type=float, default=0.05)
    ap.add_argument("--t-max", type=float, default=5.0,
                    help="s of injection at most for the baseline (default 5)")
    args = ap.parse_args(argv)
    knobs = [k for k in args.knobs.split(",") if k]
    for k in knobs:
        if k not in KNOBS:
            ap.error(f"--knobs: unknown knob '{k}' (known: {', '.join(KNOBS)})")
    if not 0 < args.target < 1:
        ap.error("--target must be in (0, 1)")
    if args.jobs < 1:
        ap.error("--jobs must be >= 1")
    os.makedirs(args.out, exist_ok=True)

    # 1. the sample, once
    sample = os.path.join(args.out, "bonded.restart")
    prep = os.path.join(args.out, "prepare")
    if not os.path.exists(sample):
        run_case(args, prep, scene_common(args) + [("stage", "prepare"), ("sample", sample)])
    # 2. the baseline to its peak: sets the duration T
    base_dir = os.path.join(args.out, "cases", "baseline")
    base_log = run_case(args, base_dir, scene_common(args) + scene_vars(BASELINE) + [
        ("stage", "inject"), ("sample", sample), ("t_inject", args.t_max),
        ("stop_drop", args.stop_drop), ("stop_hold", args.stop_hold)])
    stopped = SceneLog(base_log).param("stopped_at")
    if stopped is None or stopped >= args.t_max * (1 - 1e-9):
        raise SystemExit(f"accuracy: the baseline shows no peak past within {args.t_max:g} s "
                         f"({base_log}); choose a faster injection (--U) or a longer --t-max")
    T = math.ceil(stopped / 0.01) * 0.01
    print(f"accuracy: baseline peak past at {stopped:g} s: every case injects for {T:g} s",
          flush=True)

    # 3. one knob at a time
    cases = single_knob_cases(knobs)[1:]
    extra_of = lambda s: scene_common(args) + scene_vars(s) + [
        ("stage", "inject"), ("sample", sample), ("t_inject", f"{T:g}")]
    folders = {}

    def go(case):
        knob, value, s = case
        folder = os.path.join(args.out, "cases", case_name(s))
        folders[case_name(s)] = run_case(args, folder, extra_of(s))

    with ThreadPoolExecutor(max_workers=args.jobs) as pool:
        list(pool.map(go, cases))
    rows = []
    base = measure(base_log)
    base.update(knob=None, value=None, name="baseline", settings=dict(BASELINE))
    rows.append(base)
    for knob, value, s in cases:
        m = measure(folders[case_name(s)])
        m.update(knob=knob, value=value, name=case_name(s), settings=s)
        rows.append(m)
    # references: each knob's finest setting (the baseline for knobs without one)
    by_name = {r["name"]: r for r in rows}
    for r in rows:
        knob = r["knob"]
        if knob is None or knob in NO_FINEST:
            ref = base
        else:
            s = dict(BASELINE)
            s[knob] = KNOBS[knob][0]
            ref = by_name.get(case_name(s), base)
        r["ref"] = ref["name"]
        r["err_ref"] = rel(r["P_peak"], ref["P_peak"])
        r["err_base"] = rel(r["P_peak"], base["P_peak"])
        r["speedup_base"] = base["cpu"] / r["cpu"] if r["cpu"] else None

    # 4. combinations of each knob's cheapest good setting: the two time steps, then every
    # numerical knob (the void-fraction mapping and smoothing are model choices: priced above,
    # never combined)
    if args.combine:
        choice = cheapest_within([r for r in rows if r["knob"] not in NO_FINEST], args.target)
        for title, group in COMBINATIONS:
            s = dict(BASELINE)
            s.update({k: v for k, v in choice.items() if k in group})
            try:
                scene_vars(s)
            except ValueError:
                s["dt"] = BASELINE["dt"]
            name = case_name(s)
            if name in by_name:
                continue
            m = measure(run_case(args, os.path.join(args.out, "cases", name), extra_of(s)))
            m.update(knob="combined", value=title, name=name, settings=s, ref="baseline")
            m["err_ref"] = m["err_base"] = rel(m["P_peak"], base["P_peak"])
            m["speedup_base"] = base["cpu"] / m["cpu"] if m["cpu"] else None
            rows.append(m)
            by_name[name] = m

    write_outputs(args, rows, T, base)
    return 0


def write_outputs(args, rows, T, base):
    E, nu, rho, radius = args.E, 0.3, 2650.0, 0.001
    dt_r = rayleigh_step(radius, rho, E, nu)
    lines = [f"Accuracy study: injection scene, scale {args.scale:g}, {args.fluid}, U {args.U:g} m/s, "
             f"sigma3 {args.sigma3:g} Pa, E {args.E:g} Pa; every case injects {T:g} s from one "
             f"bonded sample.",
             f"Rayleigh step of the grains {dt_r:.3g} s. Baseline (the paper's settings): dt 1e-5 s, "
             f"every 10, cell 6 mm, tol 1e-8, momentum tol 1e-10, picard 5e-2 x 2, divided, smooth 4 mm.",
             "err ref: P_peak against the knob's finest setting (for vf, smooth: the baseline); "
             "err base: against the baseline; '>' no peak within the run (lower bound).",
             "",
             f"{'case':<44} {'steps':>7} {'fluid':>6} {'CPU s':>7} {'x base':>7} {'P_peak Pa':>10} {'err ref':>9} "
             f"{'err base':>9} {'t_peak s':>8} {'t_break s':>9} {'bonds':>6} {'reach mm':>8}"]
    for r in rows:
        name = r["name"]
        if r["knob"] == "dt":
            name = f"{name} ({r['value'] / dt_r:.3f} dt_R)"
        elif r["knob"] == "combined":
            name = f"{r['value']}: {name}"
        tb = "-" if r["t_first_break"] is None else f"{r['t_first_break']:.4g}"
        reach = "-" if r["reach"] is None else f"{1e3 * r['reach']:.1f}"
        lines.append(f"{name:<44} {r['steps']:7d} {r['fluid_steps']:6d} {r['cpu']:7.1f} {r['speedup_base']:7.2f} {r['P_peak']:10.5g} "
                     f"{fmt_err(r['err_ref'], r['confirmed']):>9} "
                     f"{fmt_err(r['err_base'], r['confirmed']):>9} {r['t_peak']:8.4g} {tb:>9} "
                     f"{int(r['bonds'] or 0):6d} {reach:>8}")
    text = "\n".join(lines) + "\n"
    with open(os.path.join(args.out, "accuracy.txt"), "w") as f:
        f.write(text)
    print(text)
    with open(os.path.join(args.out, "accuracy.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["case", "knob", "dem_steps", "fluid_steps", "cpu_s", "wall_s", "P_peak_Pa", "peak_confirmed", "t_peak_s",
                    "err_ref", "err_base", "t_first_break_s", "bonds_broken", "reach_m"])
        for r in rows:
            w.writerow([r["name"], r["knob"] or "baseline", r["steps"], r["fluid_steps"], r["cpu"], r["wall"], r["P_peak"],
                        r["confirmed"], r["t_peak"], r["err_ref"], r["err_base"],
                        r["t_first_break"], r["bonds"], r["reach"]])
    plot(args, rows)


def plot(args, rows):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7.5, 5))
    knobs = sorted({r["knob"] or "baseline" for r in rows})
    markers = "os^vD<>ph*X"
    pts = []
    for i, knob in enumerate(knobs):
        sel = [r for r in rows if (r["knob"] or "baseline") == knob]
        xs = [r["cpu"] for r in sel]
        ys = [max(abs(r["err_base"] or 0.0) * 100, 1e-3) for r in sel]
        face = ["C%d" % i if r["confirmed"] else "none" for r in sel]
        ax.scatter(xs, ys, marker=markers[i % len(markers)], facecolors=face,
                   edgecolors="C%d" % i, label=knob, s=40)
        for r, x, y in zip(sel, xs, ys):
            if r["knob"] not in (None, "combined"):
                v = r["value"]
                txt = f"{v[0]:g}x{v[1]}" if isinstance(v, tuple) else (v if isinstance(v, str) else f"{v:g}")
                ax.annotate(txt, (x, y), fontsize=6, xytext=(3, 2), textcoords="offset points")
        pts += [(x, y) for x, y, r in zip(xs, ys, sel) if r["confirmed"]]
    front = pareto_front(pts)
    if len(front) > 1:
        ax.plot([pts[i][0] for i in front], [pts[i][1] for i in front], "k--", lw=0.8,
                label="Pareto front")
    ax.axhline(100 * args.target, color="grey", lw=0.6, ls=":")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("CPU time of the injection run (s)")
    ax.set_ylabel("|P_peak error| against the paper's settings (%; < 0.001 drawn at 0.001)")
    ax.set_title("What accuracy costs in time (hollow: no peak within the run)", fontsize=10)
    ax.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    fig.savefig(os.path.join(args.out, "pareto.png"), dpi=110)


if __name__ == "__main__":
    sys.exit(main())
