#!/usr/bin/python3
"""Injection pressure versus time (paper Fig. 4a / 7a) for one or more runs, as PNG.

Usage: plot_pressure.py -o pressure.png LOG|DIR [LOG|DIR ...] [--label-param sigma3]
                        [--paper-time]
Each curve is the column v_p_inlet against simulated time (DIR: a run folder of
tools/studies/run_injection.py, its log.inject.1, .2, ... read as one run); the peak is marked
(filled when groups.fracture_peak confirms it: the run shows the pressure fall 5 % below it,
with bonds broken by then when the log counts bonds; hollow otherwise). The legend shows the value of
--label-param from the log's 'cfddem: param' lines. --paper-time puts each run on the time of
the paper-scale case a similar reduced scene stands for: t / s^(1 + 1/n), s and n the log's
parameters scale and n (tools/studies/study.py --similar).
"""
import argparse
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

if not __package__:  # run as a script: the repository root on the path makes `tools` importable
    sys.path.insert(0, os.path.abspath(__file__).rsplit(os.sep + "tools" + os.sep, 1)[0])
from tools.analysis.groups import fracture_peak  # noqa: E402
from tools.analysis.scene_log import LogError, SceneLog  # noqa: E402


def run_logs(path):
    """[path] for a log; for a run folder its log.inject.N files in order (else log.lammps)."""
    if not os.path.isdir(path):
        return [path]
    logs = sorted((f for f in os.listdir(path) if f.startswith("log.inject.")),
                  key=lambda f: int(f.rsplit(".", 1)[1]))
    return [os.path.join(path, f) for f in logs] or [os.path.join(path, "log.lammps")]


def paper_time_factor(log):
    """1 / s^(1 + 1/n): a similar scene's time to the paper-scale case's (s, n: the log's
    parameters scale and n)."""
    return 1.0 / log.param("scale") ** (1.0 + 1.0 / log.param("n"))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("logs", nargs="+")
    ap.add_argument("-o", "--output", default="pressure.png")
    ap.add_argument("--label-param", default="sigma3")
    ap.add_argument("--paper-time", action="store_true",
                    help="time of the paper-scale case: t / s^(1 + 1/n) (similar scenes)")
    args = ap.parse_args(argv)
    fig, ax = plt.subplots(figsize=(6, 4))
    try:
        for path in args.logs:
            log = SceneLog(*run_logs(path))
            t, p = log.time(), log.column("v_p_inlet")
            factor = paper_time_factor(log) if args.paper_time else 1.0
            label = f"{args.label_param} = {log.params.get(args.label_param, '?')}"
            line, = ax.plot([v * factor for v in t], p, label=label)
            r = fracture_peak(log, p, t)
            ax.plot([r["time"] * factor], [r["value"]], "o", color=line.get_color(),
                    markerfacecolor=line.get_color() if r["confirmed"] else "none")
    except (LogError, OSError) as e:
        print(f"plot_pressure: error: {e}", file=sys.stderr)
        return 1
    ax.set_xlabel("time of the paper-scale case, t / s^(1+1/n) (s)" if args.paper_time
                  else "time (s)")
    ax.set_ylabel("injection pressure (Pa)")
    ax.grid(True, alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(args.output, dpi=120)
    print(f"plot_pressure: wrote {args.output}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
