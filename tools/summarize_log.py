#!/usr/bin/python3
"""Summarise a LAMMPS log written by a cfddem scene.

Reads every thermo block of log.lammps and prints the run's headline numbers from the
thermo columns the scenes define: v_p_inlet (injection pressure, = f_<id>[1] of
fix cfd/coupling), v_bonds_intact and v_bonds_broken (= c_<id>[1], c_<id>[2] of compute
gran/bonds). In an injection scene's log v_bonds_broken counts the bonds broken by the
injection from its start; the scene prints those broken before it, while the wellbore
opened, as parameter bonds_broken_opening, and the summary reports both.

For an injection scene's log (its 'cfddem: param' lines give the fluid, the inlet, sigma3,
E, k, phi_i, step0 and dt) the pressure lines are those of tools/analysis/groups.py: times
from the start of the injection, the start-up spike reported apart, a maximum the run does
not show the pressure fall from is "no peak within the run", a fall with every bond intact
is no fracture peak, the first bond broken by the injection, P_peak/sigma3 and the groups,
then, when the run's folder holds its particle dumps, tools/analysis/fracture.py's
diagnostics (the broken zone, the cavity at the wellbore and its mechanism, the fractures).
For any other log with v_p_inlet: the same peak rule on the raw Time column.
"""
import argparse
import os
import sys

if not __package__:  # run as a script: the repository root on the path makes `tools` importable
    sys.path.insert(0, os.path.abspath(__file__).rsplit(os.sep + "tools" + os.sep, 1)[0])
from tools.analysis import groups  # noqa: E402
from tools.analysis.groups import PEAK_DROP, peak_analysis  # noqa: E402
from tools.analysis.scene_log import LogError, SceneLog, parse_params, thermo_blocks  # noqa: E402

# What an injection scene's log gives for groups.py's analysis.
SCENE_PARAMS = ("K", "n", "U", "l", "b", "sigma3", "E", "phi_i", "step0", "dt")


def scene_report(path, params, k=None):
    """groups.py's report lines of an injection scene's log (k: the permeability measured on
    its sample, or None), None for another log."""
    if not all(isinstance(params.get(name), float) for name in SCENE_PARAMS):
        return None
    try:
        text = groups.report(groups.analyse(SceneLog(path), k=k))
    except (LogError, ValueError):
        return None
    return [line[len("groups: "):] if line.startswith("groups: ") else line
            for line in text.splitlines()]


def fracture_lines(path):
    """tools/analysis/fracture.py's diagnostics of the run whose log is `path` (its folder's
    particle dumps, the first and the last of the injection), [] when it has too few."""
    from tools.analysis import fracture
    folder = os.path.dirname(os.path.abspath(path))
    try:
        d = fracture.diagnose(folder, *fracture.mouth_of(SceneLog(path)))
    except (LogError, OSError, ValueError, KeyError):
        return []
    return fracture.report_lines(d) if d is not None else []


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("log", nargs="?", default="log.lammps",
                        help="the LAMMPS log of a cfddem scene (default: log.lammps)")
    parser.add_argument("--perm-log", help="the log of inputs/permeability/in.permeability run "
                        "on a sample like the injection's: its k gives Pi1 and Pi2")
    args = parser.parse_args(argv)
    path = args.log
    k = None
    if args.perm_log:
        from tools.analysis import permeability
        try:
            k = permeability.analyse(SceneLog(args.perm_log))["k"]
        except (LogError, OSError, ValueError) as e:
            print(f"summary: no permeability from {args.perm_log}: {e}", file=sys.stderr)
            return 1
        print(f"summary: permeability of the sample k = {k:.6g} m^2 ({args.perm_log})")
    try:
        with open(path, errors="replace") as f:
            lines = f.readlines()
    except OSError as e:
        print(f"summary: cannot read {path}: {e.strerror}", file=sys.stderr)
        return 1
    blocks = list(thermo_blocks(lines))
    if not blocks:
        print(f"summary: no thermo output in {path}")
        return 1
    columns = {}
    for header, rows in blocks:
        for i, name in enumerate(header):
            columns.setdefault(name, []).extend(r[i] for r in rows)
    steps = columns.get("Step", [])
    print(f"summary: {len(steps)} thermo rows, last step {int(steps[-1]) if steps else 0}")
    params = parse_params(lines)
    scene = scene_report(path, params, k) if "v_p_inlet" in columns else None
    if scene is not None:
        for line in scene:
            print("summary: " + line)
        for line in fracture_lines(path):
            print("summary: " + line)
        return 0
    if "v_p_inlet" in columns:
        p = columns["v_p_inlet"]
        r = peak_analysis(p, columns.get("Time", steps))
        if r["startup"]:
            print(f"summary: start-up spike {r['startup'][0]:.6g} Pa at time {r['startup'][1]:.6g} "
                  "(fluid inertia against the bed at rest, not a peak)")
        if r["confirmed"]:
            print(f"summary: peak injection pressure {r['value']:.6g} Pa at time {r['time']:.6g} "
                  f"(past: {100 * PEAK_DROP:g} % below it by time {r['t_confirmed']:.6g})")
        else:
            print(f"summary: no peak within the run: highest injection pressure {r['value']:.6g} Pa "
                  f"at time {r['time']:.6g}, not followed by a {100 * PEAK_DROP:g} % fall")
    opening = params.get("bonds_broken_opening")
    for name in ("v_bonds_intact", "v_bonds_broken"):
        if name in columns:
            line = f"summary: {name[2:].replace('_', ' ')} {int(columns[name][-1])}"
            if name == "v_bonds_broken" and opening is not None:
                line += (" by the injection (counted from its start); broken before it, while "
                         f"the wellbore opened: {int(opening)}")
            print(line)
    return 0


if __name__ == "__main__":
    sys.exit(main())
