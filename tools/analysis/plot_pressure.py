#!/usr/bin/python3
"""Injection pressure versus time (paper Fig. 4a / 7a) for one or more runs, as PNG.

Usage: plot_pressure.py -o pressure.png LOG|DIR [LOG|DIR ...] [--label-param sigma3]
Each curve is the column v_p_inlet against simulated time (DIR: a run folder of
tools/studies/run_injection.py, its log.inject.1, .2, ... read as one run); the peak is marked (filled when
the run shows the pressure fall 5 % below it, hollow when the run ends before its peak). The
legend shows the value of --label-param from the log's 'cfddem: param' lines.
"""
import argparse
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from groups import peak_analysis  # noqa: E402
from scene_log import LogError, SceneLog  # noqa: E402


def run_logs(path):
    """[path] for a log; for a run folder its log.inject.N files in order (else log.lammps)."""
    if not os.path.isdir(path):
        return [path]
    logs = sorted((f for f in os.listdir(path) if f.startswith("log.inject.")),
                  key=lambda f: int(f.rsplit(".", 1)[1]))
    return [os.path.join(path, f) for f in logs] or [os.path.join(path, "log.lammps")]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("logs", nargs="+")
    ap.add_argument("-o", "--output", default="pressure.png")
    ap.add_argument("--label-param", default="sigma3")
    args = ap.parse_args(argv)
    fig, ax = plt.subplots(figsize=(6, 4))
    try:
        for path in args.logs:
            log = SceneLog(*run_logs(path))
            t, p = log.time(), log.column("v_p_inlet")
            label = f"{args.label_param} = {log.params.get(args.label_param, '?')}"
            line, = ax.plot(t, p, label=label)
            r = peak_analysis(p, t)
            # filled: a peak the run shows the pressure fall from; hollow: the maximum of a
            # run that ends before its peak
            ax.plot([r["time"]], [r["value"]], "o", color=line.get_color(),
                    markerfacecolor=line.get_color() if r["confirmed"] else "none")
    except (LogError, OSError) as e:
        print(f"plot_pressure: error: {e}", file=sys.stderr)
        return 1
    ax.set_xlabel("time (s)")
    ax.set_ylabel("injection pressure (Pa)")
    ax.grid(True, alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(args.output, dpi=120)
    print(f"plot_pressure: wrote {args.output}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
