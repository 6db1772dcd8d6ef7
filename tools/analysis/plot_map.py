#!/usr/bin/python3
"""Fracture-initiation map (paper Fig. 11): 1/Pi1 (or Pi2) versus tau2, as PNG.

Usage: plot_map.py -o map.png LOG [LOG ...] [--k K | --perm-log PERM_LOG] [--y inv_pi1|pi2]
One point per injection run (groups.py computes its numbers). A point's fill is the run's
own regime: filled when the injection broke bonds (counted from its start), hollow when
it broke none, grey when the log has no bond counts. The paper's criterion, fracture
initiation above 1/Pi1 = 0.06 and tau2 = 2e-7, is only drawn: its two threshold lines and
the region above both, shaded. A run without a peak within it, or without a measured k
(--k, --perm-log, or the scene's -var k), has no 1/Pi1 and is left out
(named on the output line).
"""
import argparse
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

if not __package__:  # run as a script: the repository root on the path makes `tools` importable
    sys.path.insert(0, os.path.abspath(__file__).rsplit(os.sep + "tools" + os.sep, 1)[0])
from tools.analysis.groups import THRESHOLD_INV_PI1, THRESHOLD_TAU2, analyse  # noqa: E402
from tools.analysis.scene_log import LogError, SceneLog  # noqa: E402


def point_fill(result):
    """Marker fill of one run: its own regime (groups.run_regime), never the paper's side."""
    return {"fracture": "C0", "no fracture": "none"}.get(result.get("regime"), "0.6")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("logs", nargs="+")
    ap.add_argument("-o", "--output", default="map.png")
    ap.add_argument("--k", type=float, help="permeability (m^2) measured on the runs' sample")
    ap.add_argument("--perm-log", help="log of a permeability run to take k from")
    ap.add_argument("--y", choices=("inv_pi1", "pi2"), default="inv_pi1")
    args = ap.parse_args(argv)
    try:
        k = args.k
        if args.perm_log:
            from tools.analysis.permeability import analyse as perm_analyse
            k = perm_analyse(SceneLog(args.perm_log))["k"]
        results = [analyse(SceneLog(p), k=k) for p in args.logs]
    except (LogError, ValueError, OSError) as e:
        print(f"plot_map: error: {e}", file=sys.stderr)
        return 1
    key = "inv_Pi1" if args.y == "inv_pi1" else "Pi2"
    if k is None and all(r[key] is None for r in results):
        print("plot_map: error: no run has a measured permeability in its log (-var k): pass "
              "--k or --perm-log with the permeability of the runs' sample", file=sys.stderr)
        return 1
    left_out = [p for p, r in zip(args.logs, results) if r[key] is None]
    results = [r for r in results if r[key] is not None]
    fig, ax = plt.subplots(figsize=(6, 4.5))
    for r in results:
        ax.plot(r["tau2"], r[key], "o", mfc=point_fill(r), mec="C0")
        ax.annotate(f"{r['sigma3']:g} Pa", (r["tau2"], r[key]), fontsize=7,
                    xytext=(3, 3), textcoords="offset points")
    if args.y == "inv_pi1":
        ax.axvline(THRESHOLD_TAU2, color="orange", lw=1)
        ax.axhline(THRESHOLD_INV_PI1, color="orange", lw=1)
        top = max([THRESHOLD_INV_PI1] + [r[key] for r in results]) * 1.2
        right = max([THRESHOLD_TAU2] + [r["tau2"] for r in results]) * 1.2
        ax.fill_between([THRESHOLD_TAU2, right], THRESHOLD_INV_PI1, top, color="orange",
                        alpha=0.25, label="paper: fracture initiation")
    ax.set_xlabel(r"$\tau_2$")
    ax.set_ylabel(r"$1/\Pi_1$" if args.y == "inv_pi1" else r"$\Pi_2$")
    ax.set_xlim(left=0)
    ax.set_ylim(bottom=0)
    ax.grid(True, alpha=0.3)
    if args.y == "inv_pi1":
        ax.legend(loc="upper left")
    fig.tight_layout()
    fig.savefig(args.output, dpi=120)
    print(f"plot_map: wrote {args.output} ({len(results)} runs)"
          + (f"; left out without a peak within the run or a measured k: {', '.join(left_out)}" if left_out else ""))
    return 0


if __name__ == "__main__":
    sys.exit(main())
