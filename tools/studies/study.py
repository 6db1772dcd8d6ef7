#!/usr/bin/python3
"""The paper's studies, one command each: every case run to its peak (or the paper's
duration), the permeability of each sample measured, a table and figures at the end.

    tools/studies/study.py STUDY [--scale 0.25] [--jobs 2] [--np 1] [--out out/studies]
        [--accuracy recommended|paper] [--similar] [--t-inject T] [--sigma3 ...]
        [--progress 60] [--dry-run]

STUDY is one of (the paper's section 3 and its parameters):
  validation    guar, U 5e-4 m/s, E 1 MPa, sigma3 500, 750, 1000, 1250, 1500 Pa (90 s)
  fluids        guar, xanthan and Newtonian 3 Pa s at U 5e-4 and 1.4e-3 m/s, sigma3 1000 Pa
  rate          guar and xanthan at U 5e-4, 1.4e-3 and 3e-3 m/s, sigma3 1000 Pa
  modulus       guar and xanthan at 3e-3 m/s: E 1 MPa (sigma3 1000 Pa), 10 MPa (1e4 Pa),
                1000 MPa (1e6 Pa) (45 s)
  permeability  the permeability of every sample the other studies use (paper Table 2)
  map           no runs: the fracture-initiation map (1/Pi1 against tau2) and one table of
                every finished case in --out; with --tables CSV ..., of the cases in these
                study tables instead (several scales and --out folders on one map:
                map_tables.md, .csv and _map.png in --out)
Each injection case is tools/studies/run_injection.py in a folder of its own (the bonded
sample prepared once, restart files at intervals): a rerun of the same command continues the
cases that were interrupted and reuses the finished ones, also across studies (a case shared
by two studies runs once). Each case stops at the paper's duration or once the scene's stop
criterion confirms the peak is past (-var stop_drop/stop_hold: the pressure has stayed
--stop-drop below its maximum for --stop-hold s with bonds broken by the injection).

The permeability that Pi1 and Pi2 use is measured on a sample prepared like the case's (same
scale, sigma3, E and seed; the wellbore filled) with inputs/permeability; the paper's Table 2
value is printed beside it and never used in its place. A case's regime is read off the run
(bonds broken by the injection, counted from its start, and the broken zone of
tools/analysis/fracture.py); the paper's thresholds are only drawn on the map.

Settings (--accuracy): `recommended` (default) is what docs/accuracy.md found within 2 % of
the paper's settings on P_peak: dt = 0.177 of the Rayleigh step (5e-5 s at E = 1 MPa) and
every 10 (a coupling interval of 5e-4 s at 1 MPa), for guar and the Newtonian fluid; xanthan
keeps the paper's setting (not priced for it). `paper` is dt 1e-5 s (1e-6 s above E = 1 MPa), every 10.
The case folders carry the setting in their name (scale_<s>_<dt fraction>_every<N> or
scale_<s>_paper), so a changed recommendation never reuses cases run at another setting.

--similar raises U at a reduced scale s to keep the inlet pressure of radial power-law flow,
which grows as L U^n: U_s = U s^(-1/n), and shortens the duration with the flow's time scale
L/U: T_s = T s^(1 + 1/n). It keeps P (and P/sigma3) but not the grain-scale load (the grains
keep their size), so it is an approximation whose quality docs/results.md shows. The table
and map then give 1/Pi1, Pi2 and tau2 of the paper-scale case the scene stands for (its
P_peak, sigma3 and k with the paper's U and wellbore size).

Outputs in --out: one folder per case (scale_<s>_<setting>[_similar]/<case>/) and per
permeability sample; <study>.md and <study>.csv (the table), <study>_pressure.png (the
pressure histories; the start-up spike off the scale when it would flatten them), <study>_peaks.png (the peaks against the study's variable: P_peak/sigma3
against sigma3 for validation, P_peak against U or E, the paper's stated peaks beside them),
<study>_map.png, and for validation <study>_groups.png (Pi1 against Pi2, the paper's Fig. 5). While cases run, a progress line per running case
every --progress s: simulated time, pressure, bonds broken by the injection, time left.
"""
import argparse
import csv
import math
import os
import re
import subprocess
import sys
import threading
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))
if not __package__:  # run as a script: the repository root on the path makes `tools` importable
    sys.path.insert(0, os.path.abspath(__file__).rsplit(os.sep + "tools" + os.sep, 1)[0])
from tools.analysis import fracture, groups, permeability  # noqa: E402
from tools.analysis.scene_log import LogError, SceneLog, thermo_blocks  # noqa: E402
from tools.studies.run_injection import injection_done, injection_logs  # noqa: E402

FLUID_N = {"guar": 0.41, "xanthan": 0.1547, "newtonian": 1.0}
# Sphere of the paper's Table 1 (in.sample): radius (m), density (kg/m^3), Poisson's ratio.
RADIUS, RHO, NU = 1e-3, 2650.0, 0.3
# The recommended setting (docs/accuracy.md): the DEM step as a fraction of the Rayleigh step
# (5e-5 s at E = 1 MPa: within 0.35 % of the paper's step on P_peak with the servo walls
# following the sample) and DEM steps per fluid step.
RECOMMENDED_DT_FRACTION = 0.177
RECOMMENDED_EVERY = 10
PAPER_EVERY = 10


def case(fluid, U, sigma3, E):
    return {"fluid": fluid, "U": float(U), "sigma3": float(sigma3), "E": float(E)}


SIGMA3 = [500.0, 750.0, 1000.0, 1250.0, 1500.0]
STUDIES = {
    "validation": {"title": "Validation: guar, U = 5e-4 m/s, E = 1 MPa (paper section 3.1)",
                   "T": 90.0, "cases": [case("guar", 5e-4, s, 1e6) for s in SIGMA3]},
    "fluids": {"title": "Fluids at two rates, sigma3 = 1000 Pa, E = 1 MPa (paper section 3.2)",
               "T": 90.0, "cases": [case(f, U, 1000, 1e6) for U in (5e-4, 1.4e-3)
                                    for f in ("guar", "xanthan", "newtonian")]},
    "rate": {"title": "Injection rate, sigma3 = 1000 Pa, E = 1 MPa (paper section 3.4, Fig. 7a)",
             "T": 90.0, "cases": [case(f, U, 1000, 1e6) for f in ("guar", "xanthan")
                                  for U in (5e-4, 1.4e-3, 3e-3)]},
    "modulus": {"title": "Young's modulus at U = 3e-3 m/s (paper sections 3.3-3.4, Fig. 7b)",
                "T": 45.0, "cases": [case(f, 3e-3, s, E) for E, s in
                                     ((1e6, 1000), (1e7, 1e4), (1e9, 1e6))
                                     for f in ("guar", "xanthan")]},
}
# What the paper states (text of its sections 3.1-3.5), by (fluid, U, sigma3, E); shown
# beside our numbers, never used by them.
PAPER = {
    ("guar", 5e-4, 1000.0, 1e6): "P_peak ~5000 Pa, late (sec. 3.4); fracture",
    ("guar", 5e-4, 1500.0, 1e6): "P_peak/sigma3 ~3.5 (sec. 3.1)",
    ("xanthan", 5e-4, 1000.0, 1e6): "P_peak ~3000 Pa, late (sec. 3.4); single linear fracture",
    ("newtonian", 5e-4, 1000.0, 1e6): "multiple small linear fractures (sec. 3.2)",
    ("guar", 1.4e-3, 1000.0, 1e6): "fracture starts near 10 s; wellbore expansion (sec. 3.2)",
    ("xanthan", 1.4e-3, 1000.0, 1e6): "linear fractures along x (sec. 3.2)",
    ("newtonian", 1.4e-3, 1000.0, 1e6): "wellbore expansion with small cracks (sec. 3.2)",
    ("guar", 3e-3, 1000.0, 1e6): "P_peak ~6100 Pa, early (sec. 3.4); guar/XG 1.66 (Fig. 7b)",
    ("xanthan", 3e-3, 1000.0, 1e6): "P_peak ~3600 Pa, early (sec. 3.4)",
    ("guar", 3e-3, 1e4, 1e7): "guar/XG peak ratio ~3 (Fig. 7b); minor wellbore expansion",
    ("xanthan", 3e-3, 1e4, 1e7): "needs >10x guar's rate to fracture (sec. 3.5)",
    ("guar", 3e-3, 1e6, 1e9): "no fracture (sec. 3.5)",
    ("xanthan", 3e-3, 1e6, 1e9): "no fracture (sec. 3.5)",
}
for s3 in (500.0, 750.0, 1250.0):
    PAPER[("guar", 5e-4, s3, 1e6)] = "P_peak/sigma3 falls with sigma3 (Fig. 4b)"
# The paper's peak pressures (Pa) where it states a number (sec. 3.4), drawn beside ours.
PAPER_PEAK = {("guar", 5e-4, 1000.0, 1e6): 5000.0, ("xanthan", 5e-4, 1000.0, 1e6): 3000.0,
              ("guar", 3e-3, 1000.0, 1e6): 6100.0, ("xanthan", 3e-3, 1000.0, 1e6): 3600.0}
# The value P_peak/sigma3 approaches at high sigma3 in the paper's validation (Fig. 4b).
PAPER_RATIO_HIGH_STRESS = 3.5


def rayleigh_step(E, radius=RADIUS, rho=RHO, nu=NU):
    """Rayleigh time step (s): pi r sqrt(rho/G) / (0.1631 nu + 0.8766), G = E/(2 (1 + nu))."""
    G = E / (2.0 * (1.0 + nu))
    return math.pi * radius * math.sqrt(rho / G) / (0.1631 * nu + 0.8766)


def paper_dt(E):
    """The paper's DEM step: 1e-5 s at E <= 1 MPa, 1e-6 s above."""
    return 1e-5 if E <= 1e6 else 1e-6


def paper_setting(c, accuracy):
    """True when a case runs at the paper's setting: asked for, or xanthan, whose injections
    docs/accuracy.md has not priced."""
    return accuracy == "paper" or c["fluid"] == "xanthan"


def dem_step(c, accuracy):
    """DEM step (s) of a case: the paper's, or the recommended fraction of the Rayleigh step
    (two significant digits) for guar and the Newtonian fluid (paper_setting)."""
    if paper_setting(c, accuracy):
        return paper_dt(c["E"])
    return float(f"{RECOMMENDED_DT_FRACTION * rayleigh_step(c['E']):.2g}")


def similar(c, scale, T):
    """(U, T) of a case at a reduced scale keeping the inlet pressure of radial power-law
    flow (P ~ L U^n): U s^(-1/n), T s^(1 + 1/n). The identity at scale 1."""
    n = FLUID_N[c["fluid"]]
    return c["U"] * scale ** (-1.0 / n), T * scale ** (1.0 + 1.0 / n)


def num(v):
    """A number for a folder name: 1e+06 -> 1e6."""
    return f"{v:g}".replace("e+0", "e").replace("e+", "e").replace("e-0", "e-")


def case_name(c):
    return f"{c['fluid']}_U{num(c['U'])}_s{num(c['sigma3'])}_E{num(c['E'])}"


def every_of(c, accuracy):
    """DEM steps per fluid step of a case: the paper's 10, or the recommended (paper_setting)."""
    return PAPER_EVERY if paper_setting(c, accuracy) else RECOMMENDED_EVERY


def setting_name(c, accuracy):
    """The setting a case runs at, for its folder name: 'paper', or the recommended DEM step
    fraction and every."""
    if paper_setting(c, accuracy):
        return "paper"
    return f"dtR{RECOMMENDED_DT_FRACTION:g}_every{RECOMMENDED_EVERY}"


def tree(args, c):
    """Folder of the cases of one scale, setting and similarity within --out."""
    return os.path.join(args.out, f"scale_{args.scale:g}_{setting_name(c, args.accuracy)}"
                        + ("_similar" if args.similar else ""))


def perm_folder(args, c):
    """The permeability sample of a case: same scale, sigma3, E (and seed)."""
    return os.path.join(args.out, f"scale_{args.scale:g}", f"perm_s{num(c['sigma3'])}_E{num(c['E'])}")


def injection_job(args, c, T):
    """(folder, command, t_end) of one injection case."""
    U, t_end = (similar(c, args.scale, T) if args.similar else (c["U"], T))
    if args.t_inject is not None:
        t_end = args.t_inject
    folder = os.path.join(tree(args, c), case_name(c))
    cmd = [sys.executable, os.path.join(HERE, "run_injection.py"), "--out", folder,
           "--lmp", args.lmp, "--np", str(args.np), "--restart-every", str(args.restart_every)]
    for name, value in (("scale", f"{args.scale:g}"), ("fluid", c["fluid"]), ("U", f"{U:.6g}"),
                        ("sigma3", f"{c['sigma3']:g}"), ("E", f"{c['E']:g}")):
        cmd += ["--var", name, value]
    for name, value in (("dt", f"{dem_step(c, args.accuracy):g}"), ("every", str(every_of(c, args.accuracy))),
                        ("t_inject", f"{t_end:.6g}"), ("stop_drop", f"{args.stop_drop:g}"),
                        ("stop_hold", f"{args.stop_hold:g}")):
        cmd += ["--inject-var", name, value]
    for name, value in args.inject_var:
        cmd += ["--inject-var", name, value]
    return folder, cmd, t_end


def permeability_job(args, c):
    folder = perm_folder(args, c)
    inputdir = os.path.join(ROOT, "inputs", "permeability")
    cmd = ([] if args.np <= 1 else ["mpirun", "-np", str(args.np)]) + [
        args.lmp, "-in", os.path.join(inputdir, "in.permeability"), "-var", "inputdir", inputdir,
        "-var", "out", folder, "-log", os.path.join(folder, "log.lammps"), "-screen", "none",
        "-var", "scale", f"{args.scale:g}", "-var", "sigma3", f"{c['sigma3']:g}",
        "-var", "E", f"{c['E']:g}"]
    for name, value in args.perm_var:
        cmd += ["-var", name, value]
    return folder, cmd


def complete(log_path):
    if not os.path.exists(log_path):
        return False
    with open(log_path, errors="replace") as f:
        return "Total wall time" in f.read()


def progress_of(log_path):
    """(t_inj, p_inlet, bonds broken by the injection) at the last thermo row of a running
    injection log, None before its first row. t_inj counts from the injection's start
    (parameters step0 and dt), like SceneLog.time()."""
    try:
        with open(log_path, errors="replace") as f:
            lines = f.read().splitlines()
    except OSError:
        return None
    blocks = list(thermo_blocks(lines))
    if not blocks:
        return None
    header, rows = blocks[-1]
    if "v_p_inlet" not in header or not rows:
        return None
    row = dict(zip(header, rows[-1]))
    step0 = dt = None
    for line in lines:
        if line.startswith("cfddem: param") and " step0 " in line:
            w = line.split()
            step0 = float(w[w.index("step0") + 1])
            dt = float(w[w.index("dt") + 1])
    t = (row["Step"] - step0) * dt if step0 is not None else row.get("Time", float("nan"))
    return t, row["v_p_inlet"], row.get("v_bonds_broken", float("nan"))


def fmt_duration(s):
    if s is None or s != s or s == float("inf"):
        return "?"
    s = int(s)
    return f"{s // 3600}h{(s % 3600) // 60:02d}m" if s >= 3600 else f"{s // 60}m{s % 60:02d}s"


class Progress:
    """Prints a line per running injection case every `every` seconds."""

    def __init__(self, every):
        self.every, self.running, self.lock = every, {}, threading.Lock()
        self.stop = threading.Event()

    def add(self, name, folder, t_end):
        with self.lock:
            self.running[name] = {"folder": folder, "t_end": t_end, "wall0": time.time(),
                                  "t0": None}

    def remove(self, name):
        with self.lock:
            self.running.pop(name, None)

    def line(self, name, r):
        logs = injection_logs(r["folder"])
        got = progress_of(logs[-1]) if logs else None
        if got is None:
            return f"study: {name}: preparing the sample"
        t, p, broken = got
        if r["t0"] is None:
            r["t0"], r["wall_t0"] = t, time.time()
        rate = (t - r["t0"]) / (time.time() - r["wall_t0"]) if time.time() > r["wall_t0"] else 0
        left = (r["t_end"] - t) / rate if rate > 0 else None
        return (f"study: {name}: t {t:.4g}/{r['t_end']:g} s, p_inlet {p:.5g} Pa, "
                f"{broken:.0f} bonds broken by the injection, at most {fmt_duration(left)} left")

    def run(self):
        while not self.stop.wait(self.every):
            with self.lock:
                items = list(self.running.items())
            for name, r in items:
                print(self.line(name, r), flush=True)


def run_jobs(jobs, n_parallel, progress):
    """Run (name, folder, command, t_end or None) jobs, n_parallel at a time; returns the
    names that failed."""
    pending, running, failed = list(jobs), {}, []
    while pending or running:
        while pending and len(running) < n_parallel:
            name, folder, cmd, t_end = pending.pop(0)
            os.makedirs(folder, exist_ok=True)
            out = open(os.path.join(folder, "study.txt"), "a")
            print(f"study: start {name}: {' '.join(cmd)}", flush=True)
            env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
            running[name] = (subprocess.Popen(cmd, stdout=out, stderr=subprocess.STDOUT, env=env),
                             out)
            if t_end is not None:
                progress.add(name, folder, t_end)
        time.sleep(1.0)
        for name in list(running):
            proc, out = running[name]
            if proc.poll() is None:
                continue
            out.close()
            progress.remove(name)
            del running[name]
            if proc.returncode:
                failed.append(name)
                print(f"study: {name} FAILED (exit {proc.returncode}); see "
                      f"{out.name}", flush=True)
            else:
                print(f"study: done {name}", flush=True)
    return failed


def measured_k(args, c):
    """(k measured on the case's sample, the steadiness flag) or (None, None) before the
    permeability run is complete."""
    log = os.path.join(perm_folder(args, c), "log.lammps")
    if not complete(log):
        return None, None
    r = permeability.analyse(SceneLog(log))
    return r["k"], r["steady"]


def analyse_case(args, c, folder):
    """The row of the table for one finished (or interrupted) case; None without a log."""
    logs = injection_logs(folder)
    if not logs:
        return None
    log = SceneLog(*logs)
    k, steady = measured_k(args, c)
    r = groups.analyse(log, k=k)
    frac = fracture.diagnose(folder, *fracture.mouth_of(log))
    row = {"case": case_name(c), "fluid": c["fluid"], "U": log.param("U"), "U_case": c["U"],
           "sigma3": c["sigma3"],
           "E": c["E"], "finished": injection_done(folder),
           "t_end": log.time()[-1], "P_peak": r["P_peak"], "confirmed": r["peak_confirmed"],
           "t_peak": r["t_peak"], "t_first_break": r["t_first_break"],
           "bonds": r.get("bonds_broken"), "opening": r.get("bonds_broken_opening"),
           "regime": r["regime"], "ratio": r["ratio"], "k": k, "k_steady": steady,
           "k_paper": permeability.paper_value(c["E"], c["sigma3"]),
           "inv_Pi1": r["inv_Pi1"] if k is not None else None,
           "Pi2": r["Pi2"] if k is not None else None, "tau2": r["tau2"],
           "reach": frac["reach"] if frac else None, "angle": frac["angle"] if frac else None,
           "elongation": frac["elongation"] if frac else None,
           "mechanism": frac["mechanism"] if frac else None,
           "fractures": frac["fractures"] if frac else None,
           "paper": PAPER.get((c["fluid"], c["U"], c["sigma3"], c["E"]), "-"),
           "logs": logs}
    if args.similar and args.scale != 1 and k is not None:
        row.update(paper_scale_groups(r, c, k))
    return row


# The paper's cell: wellbore size l (m) and gap b (m) at scale 1.
PAPER_L, PAPER_B = 0.05, 0.002


def paper_scale_groups(r, c, k):
    """The groups of the paper-scale case that a similar reduced scene stands for: the
    reduced scene keeps P_peak and sigma3 (and the packing, so k), while Q = U l b and tau2 =
    mu phi_i U/(l E) take the paper's U and l. mu is the power law at the Christopher-Middleman
    shear rate 0.78 U/sqrt(k (1 - phi_i)) of the paper's U (an estimate: the reduced scene's
    own inlet shear rate belongs to its raised speed). Keys inv_Pi1, Pi2, tau2 (replacing the
    reduced scene's own) and groups_at ("paper scale")."""
    Q = groups.flow_rate(c["U"], PAPER_L, PAPER_B)
    K, n, phi_i = r["K"], r["n"], r["phi_i"]
    gdot = 0.78 * c["U"] / math.sqrt(k * (1.0 - phi_i))
    mu = groups.powerlaw_viscosity(K, n, gdot)
    out = {"Pi2": groups.pi_group(c["sigma3"], K, n, k, Q),
           "tau2": groups.tau2(mu, phi_i, c["U"], PAPER_L, c["E"]), "groups_at": "paper scale",
           "inv_Pi1": None}
    if r["peak_confirmed"]:
        out["inv_Pi1"] = 1.0 / groups.pi_group(r["P_peak"], K, n, k, Q)
    return out


def g(v, fmt=".4g"):
    return "-" if v is None else format(v, fmt)


def peak_text(row):
    """P_peak as the table shows it: '>' marks a maximum the run does not show the pressure
    fall from (no peak within the run, a lower bound)."""
    return f"{row['P_peak']:.5g}" + ("" if row["confirmed"] else " >")


COLUMNS = ["case", "U (m/s)", "t run (s)", "P_peak (Pa)", "t_peak (s)", "1st break (s)",
           "broken", "regime", "reach (m)", "dir (deg)", "fractures", "P/sigma3", "k (m^2)", "k Table 2",
           "1/Pi1", "Pi2", "tau2", "paper"]


def fractures_text(branches):
    """The fractures column: their number, then length (mm), direction (deg) and width (mm)
    of each, longest first (at most three shown)."""
    if branches is None:
        return "-"
    parts = [f"{1e3 * f['length']:.0f} mm at {f['angle']:.0f} deg, {1e3 * f['width']:.1f} mm wide"
             for f in branches[:3]]
    more = f"; {len(branches) - 3} more" if len(branches) > 3 else ""
    return f"{len(branches)}" + (": " + "; ".join(parts) + more if parts else "")


def table_rows(rows):
    out = []
    for r in rows:
        regime = r["regime"] or "-"
        if r["regime"] == "fracture" and r.get("mechanism"):
            regime += f", {r['mechanism']}"
        if not r["finished"]:
            regime += " (running)"
        k = g(r["k"]) + ("" if r["k_steady"] in (None, True) else " (not steady)")
        out.append([r["case"], g(r["U"]), g(r["t_end"], ".3g"), peak_text(r), g(r["t_peak"]),
                    g(r["t_first_break"]), g(r["bonds"], ".0f"), regime, g(r["reach"], ".3g"),
                    g(r["angle"], ".0f"), fractures_text(r.get("fractures")), g(r["ratio"]), k, g(r["k_paper"], ".3g"),
                    g(r["inv_Pi1"]), g(r["Pi2"]), g(r["tau2"]), r["paper"]])
    return out


def write_table(path_md, path_csv, title, rows, note):
    body = table_rows(rows)
    with open(path_md, "w") as f:
        f.write(f"# {title}\n\n{note}\n\n")
        f.write("| " + " | ".join(COLUMNS) + " |\n|" + "---|" * len(COLUMNS) + "\n")
        for line in body:
            f.write("| " + " | ".join(line) + " |\n")
        f.write("\nP_peak ending in '>': no peak within the run (the pressure has not fallen "
                f"{100 * groups.PEAK_DROP:g} % below its maximum, or fell with every bond intact: "
                "no fracture peak), its maximum, a lower bound; no P/sigma3, "
                "1/Pi1 then, and the case is not on the map. broken: bonds broken by the "
                "injection, from its start (the wellbore opening's are left out). regime: from the run's bonds, with the mechanism from "
                "its grains (tools/analysis/fracture.py: grain displacement when the fluid "
                "cleared more than a quarter of the broken zone of grains, else infiltration). "
                "reach, dir: the broken zone's largest distance from the wellbore wall and its "
                "direction from the x axis (0: along the injection axis). fractures: the "
                "broken zone's branches from the wellbore (tools/analysis/fracture.py), each "
                "with its length beyond the wellbore wall, direction from x (0: perpendicular "
                "to sigma3) and width. k: measured "
                "on the same sample (inputs/permeability); 1/Pi1 and Pi2 use it, '-' before it "
                "is measured. With --similar, 1/Pi1, Pi2 and tau2 are those of the paper-scale "
                "case the scene stands for (its P_peak, sigma3 and k with the paper's U and "
                "wellbore; mu at the Christopher-Middleman shear rate of the paper's U). paper: "
                "what the paper states for the case.\n")
    with open(path_csv, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(COLUMNS)
        w.writerows(body)


def pressure_top(rows, highest):
    """Top of the pressure figure's axis, or None to leave it to matplotlib: 1.25 times the
    largest P_peak of the rows (groups.py's maximum after the start-up) when the histories
    reach above that (highest, their largest value): the start-up spike of the first fluid
    steps, up to 30 times the peak in the xanthan scenes, would flatten every curve."""
    peaks = [r["P_peak"] for r in rows if r.get("P_peak") is not None]
    if not peaks or max(peaks) <= 0:
        return None
    top = 1.25 * max(peaks)
    return top if highest > top else None


def plot_pressure(path, title, rows):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7, 4.5))
    highest, lowest = -math.inf, 0.0
    for r in rows:
        log = SceneLog(*r["logs"])
        t, p = log.time(), log.column("v_p_inlet")
        finite = [v for v in p if v == v]                          # NaN left out
        highest = max([highest] + finite)
        lowest = min([lowest] + finite)
        line, = ax.plot(t, p, lw=1, label=r["case"])
        ax.plot([r["t_peak"]], [r["P_peak"]], "o", color=line.get_color(),
                mfc=line.get_color() if r["confirmed"] else "none")
        if r["t_first_break"] is not None:
            ax.axvline(r["t_first_break"], color=line.get_color(), lw=0.6, ls=":")
    top = pressure_top(rows, highest)
    if top is not None:
        ax.set_ylim(lowest - 0.05 * (top - lowest), top)
    ax.set_xlabel("injection time (s)")
    ax.set_ylabel("inlet pressure (Pa)")
    ax.set_title(title, fontsize=9)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7)
    fig.text(0.01, 0.01, "filled: peak past; hollow: no peak within the run; dotted: first "
             "bond broken by the injection" + ("" if top is None else
             f"; the start-up spike (up to {highest:.3g} Pa) is off the scale"), fontsize=6)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_map(path, title, rows):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    pts = [r for r in rows if r["inv_Pi1"] is not None]     # no peak or no k: no 1/Pi1
    fig, ax = plt.subplots(figsize=(6, 4.5))
    markers = {"guar": "o", "xanthan": "s", "newtonian": "^"}
    for r in pts:
        fill = {"fracture": "C0", "no fracture": "none"}.get(r["regime"], "0.6")
        ax.plot(r["tau2"], r["inv_Pi1"], markers[r["fluid"]], mfc=fill, mec="C0")
        ax.annotate(r["case"], (r["tau2"], r["inv_Pi1"]), fontsize=5, xytext=(3, 3),
                    textcoords="offset points")
    ax.axvline(groups.THRESHOLD_TAU2, color="orange", lw=1)
    ax.axhline(groups.THRESHOLD_INV_PI1, color="orange", lw=1, label="paper's thresholds")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(r"$\tau_2$")
    ax.set_ylabel(r"$1/\Pi_1$")
    ax.set_title(title + "\nfilled: the run broke bonds; hollow: none; o guar, s xanthan, "
                 "^ Newtonian", fontsize=8)
    ax.grid(True, alpha=0.3, which="both")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def group_points(rows):
    """[(Pi2, Pi1, sigma3, fluid)] of the dimensionless comparison (the paper's Fig. 5), sorted
    by Pi2: the rows that have a peak and a measured permeability (Pi1 = 1/(1/Pi1)); with
    --similar the groups of the paper-scale case. Pi1/Pi2 is P_peak/sigma3."""
    pts = [(r["Pi2"], 1.0 / r["inv_Pi1"], r["sigma3"], r["fluid"]) for r in rows
           if r.get("inv_Pi1") and r.get("Pi2")]
    return sorted(pts)


def plot_groups(path, title, rows):
    """Pi1 against Pi2 (log-log), with lines of constant P_peak/sigma3 = Pi1/Pi2: the paper
    compares its validation runs with the experiments this way (Fig. 5)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    pts = group_points(rows)
    fig, ax = plt.subplots(figsize=(6, 4.5))
    markers = {"guar": "o", "xanthan": "s", "newtonian": "^"}
    for pi2, pi1, s3, fluid in pts:
        ax.plot(pi2, pi1, markers.get(fluid, "o"), color="C0")
        ax.annotate(f"{s3:g} Pa", (pi2, pi1), fontsize=7, xytext=(3, 3), textcoords="offset points")
    if pts:
        lo, hi = min(p[0] for p in pts) / 1.5, max(p[0] for p in pts) * 1.5
        for ratio, style in ((PAPER_RATIO_HIGH_STRESS, "-"), (2.0 * PAPER_RATIO_HIGH_STRESS, ":")):
            ax.plot([lo, hi], [ratio * lo, ratio * hi], style, color="orange", lw=1,
                    label=f"P_peak/sigma3 = {ratio:g}")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(r"$\Pi_2 = (\sigma_3/K)\,(k^{3/2}/Q)^n$")
    ax.set_ylabel(r"$\Pi_1 = (P_{peak}/K)\,(k^{3/2}/Q)^n$")
    ax.set_title(title + "\nthe paper's Fig. 5 (ours only; orange: constant P_peak/sigma3, "
                 "3.5 the paper's high-stress value)", fontsize=8)
    ax.grid(True, alpha=0.3, which="both")
    if pts:
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


# What the peaks figure puts on its x axis for each study (the variable the study sweeps),
# and whether it plots P_peak/sigma3 (validation, the paper's Fig. 4b) or P_peak.
PEAK_AXES = {"validation": ("sigma3", "sigma3 (Pa)", True), "rate": ("U", "U (m/s)", False),
             "fluids": ("U", "U (m/s)", False), "modulus": ("E", "E (Pa)", False),
             "map": ("U", "U (m/s)", False)}


def peak_series(study, rows):
    """{fluid: [(x, y, confirmed)]} of the peaks figure, sorted by x: x the study's variable
    (the paper-scale U of a case, also with --similar), y P_peak or P_peak/sigma3 (with no
    peak within the run: the maximum, a lower bound, confirmed False)."""
    key, _, ratio = PEAK_AXES[study]
    out = {}
    for r in rows:
        x = {"U": case_speed(r), "sigma3": r["sigma3"], "E": r["E"]}[key]
        y = r["P_peak"] / r["sigma3"] if ratio else r["P_peak"]
        out.setdefault(r["fluid"], []).append((x, y, bool(r["confirmed"])))
    return {f: sorted(v) for f, v in out.items()}


def case_speed(row):
    """The paper-scale U of a table row: the case's own U (with --similar the scene itself
    ran faster)."""
    return row.get("U_case", row["U"])


def plot_peaks(path, study, title, rows):
    """The peaks of a study against its variable, ours beside the paper's stated numbers
    (validation: P_peak/sigma3 against sigma3, the paper's Fig. 4b; modulus: P_peak per E,
    Fig. 7b; rate and fluids: P_peak against U)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    key, xlabel, ratio = PEAK_AXES[study]
    fig, ax = plt.subplots(figsize=(6, 4.2))
    markers = {"guar": "o", "xanthan": "s", "newtonian": "^"}
    for i, (fluid, pts) in enumerate(peak_series(study, rows).items()):
        colour = f"C{i}"
        xs = [p[0] for p in pts]
        ax.plot(xs, [p[1] for p in pts], "-", color=colour, lw=0.8)
        for x, y, ok in pts:
            ax.plot([x], [y], markers.get(fluid, "o"), color=colour, mfc=colour if ok else "none")
        ax.plot([], [], markers.get(fluid, "o"), color=colour, label=f"{fluid} (ours)")
        paper = [(c[{"U": 1, "sigma3": 2, "E": 3}[key]], v) for c, v in PAPER_PEAK.items()
                 if c[0] == fluid and not ratio]
        if paper:
            ax.plot([p[0] for p in paper], [p[1] for p in paper], "x", color=colour, ms=8,
                    label=f"{fluid} (paper)")
    if ratio:
        ax.axhline(PAPER_RATIO_HIGH_STRESS, color="orange", lw=1,
                   label="paper: about 3.5 at high stress")
    if key in ("U", "E"):
        ax.set_xscale("log")
    ax.set_xlabel(xlabel + (" (of the paper-scale case)" if key == "U" else ""))
    ax.set_ylabel("P_peak / sigma3" if ratio else "P_peak (Pa)")
    ax.set_title(title + "\nfilled: peak past; hollow: no peak within the run (its maximum)",
                 fontsize=8)
    ax.grid(True, alpha=0.3, which="both")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def table_scale(path):
    """The scale of a study table from its file name as main() writes it
    (<study>_scale<s>[_similar].csv; scale 1 has no _scale part)."""
    m = re.search(r"_scale([0-9.]+(?:e-?[0-9]+)?)(?:_similar)?\.csv$", os.path.basename(path))
    return float(m.group(1)) if m else 1.0


def map_rows(paths):
    """The map's rows read back from study tables (.csv as write_table writes them), of one
    or several scales and --out folders: case, fluid, scale, regime ('fracture' or 'no
    fracture', the mechanism dropped), P_peak, confirmed, inv_Pi1, Pi2, tau2 ('-' read as
    None) and table (the file). A case found in several tables of one scale (a case shared
    by two studies) is kept once; the same case name at another scale is another case."""
    def number(text):
        return None if text.strip() in ("", "-") else float(text)
    rows, seen = [], set()
    for path in paths:
        scale = table_scale(path)
        with open(path, newline="") as f:
            reader = csv.DictReader(f)
            missing = [c for c in ("case", "P_peak (Pa)", "regime", "1/Pi1", "Pi2", "tau2")
                       if c not in (reader.fieldnames or [])]
            if missing:
                raise ValueError(f"{path}: not a study table (no column {', '.join(missing)})")
            for t in reader:
                if (scale, t["case"]) in seen:
                    continue
                seen.add((scale, t["case"]))
                peak = t["P_peak (Pa)"].strip()
                regime = t["regime"].replace(" (running)", "").split(",")[0].strip()
                rows.append({"case": t["case"], "fluid": t["case"].split("_")[0], "scale": scale,
                             "regime": None if regime == "-" else regime,
                             "P_peak": number(peak.rstrip(">")), "confirmed": not peak.endswith(">"),
                             "inv_Pi1": number(t["1/Pi1"]), "Pi2": number(t["Pi2"]),
                             "tau2": number(t["tau2"]), "table": path})
    return rows


def write_map_table(path_md, path_csv, rows, note):
    """The combined map's table: one line per case of map_rows, the groups it is drawn with."""
    cols = ["case", "scale", "regime", "P_peak (Pa)", "1/Pi1", "Pi2", "tau2", "on the map"]
    body = [[r["case"], f"{r['scale']:g}", r["regime"] or "-",
             g(r["P_peak"], ".5g") + ("" if r["confirmed"] else " >"), g(r["inv_Pi1"]),
             g(r["Pi2"]), g(r["tau2"]), "yes" if r["inv_Pi1"] is not None else "no"]
            for r in rows]
    with open(path_md, "w") as f:
        f.write(f"# The fracture-initiation map of several study tables\n\n{note}\n\n")
        f.write("| " + " | ".join(cols) + " |\n|" + "---|" * len(cols) + "\n")
        for line in body:
            f.write("| " + " | ".join(line) + " |\n")
    with open(path_csv, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(cols)
        w.writerows(body)


def study_cases(name):
    """([(case, duration T in s)], title) of a study; permeability and map: every case of
    the studies once, each with its own study's T."""
    if name in STUDIES:
        st = STUDIES[name]
        return [(c, st["T"]) for c in st["cases"]], st["title"]
    everything, seen = [], set()
    for st in STUDIES.values():
        for c in st["cases"]:
            if case_name(c) not in seen:
                seen.add(case_name(c))
                everything.append((c, st["T"]))
    title = {"permeability": "Permeability of every sample (paper Table 2)",
             "map": "Every case of the studies"}[name]
    return everything, title


def select(pairs, args):
    """The (case, T) pairs left by --sigma3 and --fluid, with --U applied."""
    pairs = [(c, T) for c, T in pairs if (not args.sigma3 or c["sigma3"] in args.sigma3)
             and (not args.fluid or c["fluid"] in args.fluid)]
    if args.U is not None:
        pairs = [(dict(c, U=args.U), T) for c, T in pairs]
    return pairs


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("study", choices=list(STUDIES) + ["permeability", "map"])
    ap.add_argument("--lmp", default=os.path.join(ROOT, "build", "lmp_cfddem"))
    ap.add_argument("--out", default=os.path.join(ROOT, "out", "studies"))
    ap.add_argument("--scale", type=float, default=0.25)
    ap.add_argument("--accuracy", choices=("recommended", "paper"), default="recommended")
    ap.add_argument("--similar", action="store_true",
                    help="at a reduced scale s: U s^(-1/n) and the duration T s^(1+1/n)")
    ap.add_argument("--t-inject", type=float, help="s of injection instead of the paper's")
    ap.add_argument("--U", type=float, help="injection speed (m/s) of every case instead of "
                    "the study's (a case then runs in a folder named by its own U)")
    ap.add_argument("--sigma3", type=float, nargs="+", help="only the cases at these sigma3")
    ap.add_argument("--fluid", nargs="+", choices=list(FLUID_N), help="only these fluids")
    ap.add_argument("--jobs", type=int, default=1, help="cases run at the same time")
    ap.add_argument("--np", type=int, default=1, help="MPI ranks per case")
    ap.add_argument("--restart-every", type=int, default=20000)
    ap.add_argument("--stop-drop", type=float, default=0.1)
    ap.add_argument("--stop-hold", type=float, default=1.0)
    ap.add_argument("--inject-var", nargs=2, action="append", default=[],
                    metavar=("NAME", "VALUE"), help="further in.injection variable (injection)")
    ap.add_argument("--perm-var", nargs=2, action="append", default=[],
                    metavar=("NAME", "VALUE"), help="further in.permeability variable")
    ap.add_argument("--no-permeability", action="store_true",
                    help="do not measure k (Pi1 and Pi2 are then left out)")
    ap.add_argument("--progress", type=float, default=60.0, help="s between progress lines")
    ap.add_argument("--dry-run", action="store_true", help="print the commands, run nothing")
    ap.add_argument("--tables", nargs="+", metavar="CSV",
                    help="map only: draw the map of the cases in these study tables (.csv, "
                         "of any scales and --out folders) instead of the cases in --out")
    args = ap.parse_args(argv)
    for name, value, ok in (("--scale", args.scale, args.scale > 0),
                            ("--jobs", args.jobs, args.jobs >= 1), ("--np", args.np, args.np >= 1),
                            ("--stop-drop", args.stop_drop, 0 <= args.stop_drop < 1),
                            ("--stop-hold", args.stop_hold, args.stop_hold > 0),
                            ("--progress", args.progress, args.progress > 0)):
        if not ok:
            ap.error(f"{name} {value} is out of range")
    if args.t_inject is not None and args.t_inject <= 0:
        ap.error("--t-inject must be > 0")
    args.out = os.path.abspath(args.out)

    if args.tables:
        if args.study != "map":
            ap.error(f"--tables is for the map study only, not {args.study}")
        try:
            rows = map_rows(args.tables)
        except (OSError, ValueError) as e:
            ap.error(f"--tables: {e}")
        os.makedirs(args.out, exist_ok=True)
        stem = os.path.join(args.out, "map_tables")
        note = ("Made by `tools/studies/study.py " + " ".join(sys.argv[1:] if argv is None else argv)
                + "`: every case of the tables once (scale from each table's name). A case "
                "without a peak within its run ('>' on P_peak) or without a measured k has no "
                "1/Pi1 and is not on the map.")
        write_map_table(stem + ".md", stem + ".csv", rows, note)
        plot_map(stem + "_map.png", "Fracture-initiation map of " + ", ".join(
            sorted({f"scale {r['scale']:g}" for r in rows})), [
            dict(r, case=f"{r['case']} (s {r['scale']:g})") for r in rows])
        with open(stem + ".md") as f:
            print(f.read())
        print(f"study: wrote {stem}.md, .csv, _map.png")
        return 0
    if args.U is not None and args.U <= 0:
        ap.error("--U must be > 0")
    pairs, title = study_cases(args.study)
    pairs = select(pairs, args)
    if not pairs:
        ap.error("no case left after --sigma3/--fluid")
    if args.similar and args.scale != 1 and args.study not in ("map", "permeability"):
        for fluid in sorted({c["fluid"] for c, _ in pairs}):
            factor = args.scale ** (-1.0 / FLUID_N[fluid])
            if factor > 1000:
                print(f"study: warning: --similar raises U of {fluid} (n {FLUID_N[fluid]:g}) "
                      f"{factor:.3g} times at scale {args.scale:g}: the grains then see drag far "
                      "from the paper's; a larger --scale keeps them closer", flush=True)
    jobs, perm_seen = [], set()
    if not args.no_permeability:
        for c, _ in pairs:
            folder, cmd = permeability_job(args, c)
            if folder in perm_seen or complete(os.path.join(folder, "log.lammps")):
                perm_seen.add(folder)
                continue
            perm_seen.add(folder)
            jobs.append((os.path.basename(folder), folder, cmd, None))
    if args.study not in ("permeability", "map"):
        for c, t_case in pairs:
            folder, cmd, t_end = injection_job(args, c, t_case)
            if not injection_done(folder, t_end):
                jobs.append((case_name(c), folder, cmd, t_end))
    if args.study == "map":
        jobs = []
    if args.dry_run:
        for name, folder, cmd, _ in jobs:
            print(f"study: would run {name}: {' '.join(cmd)}")
        return 0
    failed = []
    if jobs:
        progress = Progress(args.progress)
        monitor = threading.Thread(target=progress.run, daemon=True)
        monitor.start()
        failed = run_jobs(jobs, args.jobs, progress)
        progress.stop.set()

    if args.study == "permeability":
        print(f"\n{title}, scale {args.scale:g}")
        for c, _ in pairs:
            k, steady = measured_k(args, c)
            kp = permeability.paper_value(c["E"], c["sigma3"])
            print(f"  sigma3 {c['sigma3']:g} Pa, E {c['E']:g} Pa: k = {g(k)} m^2"
                  + ("" if steady in (None, True) else " (not steady)")
                  + f", Table 2: {g(kp, '.3g')}")
        return 1 if failed else 0

    rows = []
    for c, t_case in pairs:
        folder = injection_job(args, c, t_case)[0]
        try:
            row = analyse_case(args, c, folder)
        except (LogError, ValueError, OSError) as e:
            print(f"study: {case_name(c)}: no analysis ({e})")
            continue
        if row is not None:
            rows.append(row)
    if not rows:
        print("study: no case has a log yet")
        return 1
    stem = os.path.join(args.out, args.study + ("" if args.scale == 1 else f"_scale{args.scale:g}")
                        + ("_similar" if args.similar else ""))
    note = (f"scale {args.scale:g}, accuracy {args.accuracy}"
            + (", similar (U s^(-1/n), T s^(1+1/n))" if args.similar else "")
            + f"; stop: {100 * args.stop_drop:g} % below the maximum for {args.stop_hold:g} s "
            "with bonds broken. Made by `tools/studies/study.py "
            + " ".join(sys.argv[1:] if argv is None else argv) + "`.")
    write_table(stem + ".md", stem + ".csv", title, rows, note)
    plot_pressure(stem + "_pressure.png", title, rows)
    if args.study in PEAK_AXES:
        plot_peaks(stem + "_peaks.png", args.study, title, rows)
    if args.study == "validation":
        plot_groups(stem + "_groups.png", title + (" (groups at the paper's scale)" if args.similar else ""),
                    rows)
    plot_map(stem + "_map.png", title + (" (groups at the paper's scale)" if args.similar else ""),
             rows)
    with open(stem + ".md") as f:
        print(f.read())
    print(f"study: wrote {stem}.md, .csv, _pressure.png, _map.png"
          + (", _peaks.png" if args.study in PEAK_AXES else "")
          + (", _groups.png" if args.study == "validation" else ""))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
