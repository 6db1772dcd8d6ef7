#!/usr/bin/python3
"""How the cost per DEM step grows with particles, fluid cells and ranks, in one invocation.

The scene of tools/bench_coupling.py (the paper's one-layer cell as a bonded square lattice
of 2 mm spheres, guar injected through the wellbore mouth, the fluid grid of cells of about
3 diameters) at each --scales value and on each --np rank count, DEM only and coupled. For
every run it records the particles, the fluid cells, the wall time and the CPU time per DEM
step (LAMMPS's loop time and "% CPU use"), and prints a table with the cost per
particle-step, the coupled/DEM-only ratio and the speed-up over one rank. A log-log PNG
(-o FILE) shows the CPU time per DEM step against the particles, one line per rank count
and kind of run, with a line of slope 1 (cost in proportion to the particles) for reference.

On a machine shared with other jobs, the CPU time is the steadier of the two: the wall time
also counts the time the other jobs held the cores. With several ranks the CPU time includes
the MPI library's busy waiting, so the speed-up is given from the wall time too.

  tools/bench_scaling.py [--lmp build/lmp_cfddem] [--scales 0.25 0.5 1] [--np 1 2]
                         [--every 20] [--dt 2.5e-5] [--warmup 200] [--steps 400]
                         [--repeat 1] [-o scaling.png]
"""
import argparse
import math
import os
import sys
import tempfile

if not __package__:  # run as a script: the repository root on the path makes `tools` importable
    sys.path.insert(0, os.path.abspath(__file__).rsplit(os.sep + "tools" + os.sep, 1)[0])
from tools.bench_coupling import VARIANTS, grid, run, variant_input  # noqa: E402

KINDS = [("DEM only", VARIANTS[0][1]), ("coupled", VARIANTS[1][1])]


def measure(lmp, scale, nprocs, args, work):
    """{kind: (wall s/step, CPU s/step, particles)} for one scale and rank count, the fastest
    of args.repeat runs of each kind."""
    out = {}
    for kind, fix_args in KINDS:
        text = variant_input(scale, args.warmup, args.steps, fix_args, "gran/jkr/bond",
                             args.every, args.dt)
        best = None
        for rep in range(args.repeat):
            name = f"s{scale:g}_np{nprocs}_{kind.split()[0].lower()}_{rep}"
            r = run(lmp, nprocs, text, work, name)
            if best is None or r[6] < best[1]:
                best = (r[0], r[6], r[1])
        out[kind] = best
        print(f"  scale {scale:g}, {nprocs} rank(s), {kind}: {best[0] * 1e3:.3f} ms/step, "
              f"CPU {best[1] * 1e3:.3f} ms/step, {best[2]} particles", flush=True)
    return out


def table(results, scales, nps):
    """The printed table: one row per scale and rank count."""
    lines = [f"{'scale':>6} {'particles':>9} {'cells':>6} {'ranks':>5} {'DEM ms':>8} {'DEM CPU':>8} "
             f"{'cpl ms':>8} {'cpl CPU':>8} {'ns/pstep':>9} {'cpl/DEM':>8} {'speed-up':>8}"]
    for scale in scales:
        nx, ny = grid(scale)
        for np_ in nps:
            r = results[(scale, np_)]
            dem, cpl = r["DEM only"], r["coupled"]
            particles = cpl[2]
            one = results.get((scale, 1))
            speedup = one["coupled"][0] / cpl[0] if one else float("nan")
            # cost per particle-step of the coupled run, in CPU time summed over the ranks
            per = cpl[1] * np_ / particles * 1e9
            lines.append(f"{scale:6g} {particles:9d} {nx * ny:6d} {np_:5d} {dem[0] * 1e3:8.3f} "
                         f"{dem[1] * 1e3:8.3f} {cpl[0] * 1e3:8.3f} {cpl[1] * 1e3:8.3f} {per:9.1f} "
                         f"{cpl[0] / dem[0]:8.3f} {speedup:8.2f}")
    return "\n".join(lines)


def plot(results, scales, nps, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    for np_ in nps:
        for kind, style in (("DEM only", "--"), ("coupled", "-")):
            pts = sorted((results[(s, np_)][kind][2], results[(s, np_)][kind][1] * 1e3) for s in scales)
            ax.loglog([p for p, _ in pts], [c for _, c in pts], style, marker="o",
                      label=f"{kind}, {np_} rank{'s' if np_ > 1 else ''}")
    # slope 1 through the smallest coupled 1-rank point (or the first one measured)
    ref = sorted((results[(s, nps[0])]["coupled"][2], results[(s, nps[0])]["coupled"][1] * 1e3)
                 for s in scales)
    if len(ref) > 1:
        n0, c0 = ref[0]
        n1 = ref[-1][0]
        ax.loglog([n0, n1], [c0, c0 * n1 / n0], ":", color="grey", label="slope 1")
    ax.set_xlabel("particles")
    ax.set_ylabel("CPU time per DEM step per rank (ms)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def main(argv=None):
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--lmp", default=os.path.join(here, "..", "build", "lmp_cfddem"))
    ap.add_argument("--scales", type=float, nargs="+", default=[0.25, 0.5, 1.0],
                    help="cell sizes relative to the paper's (1: 45000 particles)")
    ap.add_argument("--np", type=int, nargs="+", default=[1, 2], help="rank counts")
    ap.add_argument("--every", type=int, default=20, help="DEM steps per fluid step (20: the recommended setting)")
    ap.add_argument("--dt", type=float, default=2.5e-5, help="DEM step in s (2.5e-5: the recommended setting)")
    ap.add_argument("--warmup", type=int, default=200, help="untimed DEM steps with the fluid first")
    ap.add_argument("--steps", type=int, default=400, help="timed DEM steps per run")
    ap.add_argument("--repeat", type=int, default=1, help="runs of each kind, the fastest counts")
    ap.add_argument("-o", "--output", help="log-log PNG of the cost per step against the particles")
    args = ap.parse_args(argv)
    if args.every < 1 or args.warmup % args.every or args.steps % args.every:
        ap.error(f"--every must be >= 1 and divide --warmup and --steps, got --every {args.every}, "
                 f"--warmup {args.warmup}, --steps {args.steps}")
    if not all(s > 0 and math.isfinite(s) for s in args.scales):
        ap.error(f"--scales must be > 0, got {args.scales}")
    if not all(n >= 1 for n in args.np):
        ap.error(f"--np must be >= 1, got {args.np}")
    if not args.dt > 0:
        ap.error(f"--dt must be > 0, got {args.dt}")
    if args.repeat < 1:
        ap.error(f"--repeat must be >= 1, got {args.repeat}")
    lmp = os.path.abspath(args.lmp)
    if not os.path.exists(lmp):
        ap.error(f"--lmp {lmp}: no such file (build lmp_cfddem first)")
    scales = sorted(set(args.scales))
    nps = sorted(set(args.np))
    results = {}
    with tempfile.TemporaryDirectory(prefix="bench_scaling_") as work:
        for scale in scales:
            for np_ in nps:
                results[(scale, np_)] = measure(lmp, scale, np_, args, work)
    print(f"\ncost per DEM step: every {args.every}, dt {args.dt:g} s, {args.warmup} warm-up + "
          f"{args.steps} timed steps, fastest of {args.repeat}; ns/pstep: coupled CPU time over all "
          "ranks per particle-step; speed-up: coupled wall time on 1 rank over this one")
    print(table(results, scales, nps))
    if args.output:
        plot(results, scales, nps, args.output)
        print(f"bench_scaling: wrote {args.output}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
