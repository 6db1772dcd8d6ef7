#!/usr/bin/python3
"""Benchmark of fix cfd/coupling: coupled CFD-DEM versus DEM only, in one invocation.

The scene is the paper's one-layer cell: 45000 spheres of 2 mm on a square lattice filling
0.6 x 0.3 x 0.002 m (--scale 1), every lattice neighbour in contact (diameter 2.01 mm on a
2 mm lattice) and bonded at setup with the paper's Table 1 material (pair gran/jkr/bond,
`pair_modify bond/form yes`; --pair granular for LAMMPS's own style, unbonded), z motion
suppressed, reflecting side walls, a light viscous damping (fix viscous 0.01); the fluid grid
has cells of about 3 diameters and one cell across the gap, the fluid advances every 10 DEM
steps at dt 1e-5 s (the paper's setting; --every 20 --dt 2.5e-5 for the recommended one of
docs/accuracy.md). The inlet is the wellbore mouth (y in [0.125, 0.175] m times scale on
xhi), outlets on xlo, ylo, yhi.

Every run, DEM only included, first bonds the lattice and injects the scene's fluid for
--warmup DEM steps from rest (the start-up transient, where the Picard iteration takes its
second pass); then DEM only removes the fluid (unfix) and the other variants put in their own
coupling. So the DEM work is the same in all runs: the fluid's load changes the contacts'
state and with it the pair style's cost (measured: the fresh lattice costs about 15 % less per
step than the loaded one, with or without the fluid). Each variant runs 20 untimed steps (first
solves, FFT plans) and then --steps timed steps; --repeat rounds run every variant in turn (each one's
fastest run kept); the per-step cost is LAMMPS's "Loop time" of the timed run divided by its
steps. The table gives each variant's cost relative to the DEM-only run of the same
invocation ("x DEM", the goal's measure), and relative to the DEM part of the same run
("x own DEM": loop time over loop time minus the coupling's Modify time), LAMMPS's Pair row,
and the fix's own breakdown for the coupled scene.
Each run also gives its CPU time per step (LAMMPS's "% CPU use" of the loop times the loop
time): on a machine shared with other jobs the wall time counts the time they held the cores,
the CPU time much less so (with several ranks it includes the MPI library's busy waiting);
both ratios are printed, per round and for the fastest runs.
Goal: full coupled scene <= 1.10 x DEM only.

  tools/bench_coupling.py [--lmp build/lmp_cfddem] [--scale 1] [--warmup 200] [--steps 400]
                          [--np 1] [--pair gran/jkr/bond|granular] [--quick] [--repeat 3]
"""
import argparse
import os
import re
import subprocess
import sys
import tempfile

if not __package__:  # run as a script: the repository root on the path makes `tools` importable
    sys.path.insert(0, os.path.abspath(__file__).rsplit(os.sep + "tools" + os.sep, 1)[0])
from tools.analysis.scene_log import run_timings  # noqa: E402

DIAMETER = 0.002    # m
CELL_DIAMETERS = 3


def grid(scale):
    return (max(1, round(0.6 * scale / (CELL_DIAMETERS * DIAMETER))),
            max(1, round(0.3 * scale / (CELL_DIAMETERS * DIAMETER))))


def fluid_line(scale, fix_id, fix_args, every=10):
    nx, ny = grid(scale)
    yc, half = 0.15 * scale, 0.025 * scale
    return (f"fix {fix_id} all cfd/coupling every {every} grid {nx} {ny} 1 density 1000 {fix_args} "
            f"inlet xhi velocity 5e-4 patch y {yc - half} {yc + half} outlet xlo outlet ylo outlet yhi")


def variant_input(scale, warmup, steps, fix_args, pair, every=10, dt=1e-5):
    """One run: the bonded lattice injected with the scene's fluid for `warmup` steps from rest
    (the same in every variant), then the variant's coupling (none for DEM only), a short
    untimed run (first solves, FFT plans) and the timed run."""
    lx, ly, gap = 0.6 * scale, 0.3 * scale, 1.005 * DIAMETER    # the slab is one particle thick
    lines = [
        "units si", "atom_style sphere", "atom_modify map array", "boundary f f f",
        "processors * * 1", "comm_modify vel yes", "newton off",
        f"region box block 0 {lx} 0 {ly} 0 {gap} units box", "create_box 1 box",
        f"lattice sc {DIAMETER} origin 0.5 0.5 0.5", "create_atoms 1 box",
        # 10 um overlap: every lattice neighbour touches and is bonded at setup.
        f"set type 1 diameter {1.005 * DIAMETER} density 2650",
        f"pair_style {pair}",
        "pair_coeff * * jkr 1e6 1e7 0.3 1.0 damping viscoelastic tangential mindlin NULL 1.0 0.5",
        "neighbor 0.0002 bin", "neigh_modify delay 0", f"timestep {dt:g}",
        "fix move all nve/sphere", "fix flat all setforce NULL NULL 0.0",
        "fix box all wall/reflect xlo EDGE xhi EDGE ylo EDGE yhi EDGE",
        # Light damping: without it the bonded square lattice drifts when no fluid holds it.
        "fix calm all viscous 0.01",
    ]
    if pair == "gran/jkr/bond":
        lines.append("pair_modify bond/form yes")
    lines += [fluid_line(scale, "warm", VARIANTS[1][1], every), "thermo 100", f"run {warmup}"]
    if fix_args != VARIANTS[1][1]:
        lines.append("unfix warm")
        if fix_args is not None:
            lines.append(fluid_line(scale, "cfd", fix_args, every))
    fid = "warm" if fix_args == VARIANTS[1][1] else "cfd"
    if fix_args is not None:
        lines.append(f"thermo_style custom step ke f_{fid}[1] f_{fid}[4] f_{fid}[25]")
    lines += [f"run {SETTLE_FLUID_STEPS * every}", f"run {steps}"]
    return "\n".join(lines) + "\n"


SETTLE_FLUID_STEPS = 2    # untimed fluid steps before the timed run
GOAL = 1.10    # coupled scene / DEM only, per step


VARIANTS = [
    ("DEM only", None),
    ("coupled: guar, drag gradp viscous (scene)",
     "rheology powerlaw 11 0.41 drag powerlaw forces drag gradp viscous"),
    ("coupled scene, momentum tol 1e-6",
     "rheology powerlaw 11 0.41 drag powerlaw forces drag gradp viscous momentum tol 1e-6"),
    ("newtonian, drag", "rheology newtonian 3 drag powerlaw forces drag"),
    ("guar, drag", "rheology powerlaw 11 0.41 drag powerlaw forces drag"),
    ("guar, drag gradp", "rheology powerlaw 11 0.41 drag powerlaw forces drag gradp"),
    ("guar, drag viscous", "rheology powerlaw 11 0.41 drag powerlaw forces drag viscous"),
    ("guar, drag buoyancy", "rheology powerlaw 11 0.41 drag powerlaw forces drag buoyancy "
                            "gravity 0 0 -9.81"),
]


def run(lmp, nprocs, text, workdir, name):
    path = os.path.join(workdir, f"in.{name}")
    with open(path, "w") as f:
        f.write(text)
    cmd = [lmp, "-in", path, "-log", os.path.join(workdir, f"log.{name}")]
    if nprocs > 1:
        cmd = ["mpirun", "--oversubscribe", "-np", str(nprocs)] + cmd
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    out = subprocess.run(cmd, cwd=workdir, env=env, capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit(f"bench_coupling: {name} failed:\n{out.stdout[-2000:]}{out.stderr[-2000:]}")
    # The last run is the timed one (the first is the warm-up).
    runs = run_timings(out.stdout.splitlines())
    if not runs:
        sys.exit(f"bench_coupling: no loop time in the output of {name}")
    last = runs[-1]
    timing = re.findall(r"(fix cfd/coupling \w+ timing.*\n.*\n)", out.stdout)
    steps = last["steps"]
    modify = last["sections"].get("Modify", (0.0, None))[0]
    pair = last["sections"].get("Pair", (0.0, None))[0]
    # CPU time of the loop (LAMMPS's "% CPU use" of the timed run times its loop time): on a
    # shared machine the wall time also counts the time other jobs held the cores.
    cpu_per_step = last["loop"] * last["cpu"] / 100 / steps if last["cpu"] else float("nan")
    return (last["loop"] / steps, last["atoms"], timing[-1] if timing else "",
            modify / steps, last["builds"] or 0, pair / steps, cpu_per_step)


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--lmp", default=os.path.join(here, "..", "build", "lmp_cfddem"))
    ap.add_argument("--scale", type=float, default=1.0, help="cell size relative to the paper's (1: 45000 particles)")
    ap.add_argument("--warmup", type=int, default=200, help="untimed DEM steps from rest first (a multiple of --every)")
    ap.add_argument("--steps", type=int, default=400, help="timed DEM steps per variant (a multiple of --every)")
    ap.add_argument("--every", type=int, default=10,
                    help="DEM steps per fluid step (10: the paper's; 20: the recommended setting, docs/accuracy.md)")
    ap.add_argument("--dt", type=float, default=1e-5,
                    help="DEM step in s (1e-5: the paper's; 2.5e-5: the recommended setting)")
    ap.add_argument("--pair", default="gran/jkr/bond", choices=["gran/jkr/bond", "granular"],
                    help="pair style of the bed (gran/jkr/bond: bonded at setup)")
    ap.add_argument("--np", type=int, default=1, help="MPI ranks")
    ap.add_argument("--quick", action="store_true", help="only DEM only and the coupled scene")
    ap.add_argument("--repeat", type=int, default=3, help="rounds over all variants, each one's fastest run counts")
    args = ap.parse_args()
    if args.every < 1 or args.warmup % args.every or args.steps % args.every:
        ap.error(f"--every must be >= 1 and divide --warmup and --steps, got --every {args.every}, "
                 f"--warmup {args.warmup}, --steps {args.steps}")
    if not args.dt > 0:
        ap.error(f"--dt must be > 0, got {args.dt}")

    variants = VARIANTS[:2] if args.quick else VARIANTS
    lmp = os.path.abspath(args.lmp)
    nx, ny = grid(args.scale)
    # Rounds of all variants in turn (DEM only first in each), so that a change of load on a
    # shared machine hits every variant alike; each variant's fastest run counts.
    best = [None] * len(variants)
    best_cpu = [None] * len(variants)
    dem_runs = []
    rounds = []    # per round: (wall, cpu) ms/step of each variant
    with tempfile.TemporaryDirectory(prefix="bench_coupling_") as work:
        # Every variant starts from the same bed: bonded and injected with the scene's fluid for
        # the warm-up (the fluid's load changes the contact state, and with it the cost of the
        # pair style: a fresh lattice costs about 15 % less per step), so the DEM work is the
        # same in all runs; DEM only then removes the fluid.
        texts = [variant_input(args.scale, args.warmup, args.steps, fix_args, args.pair,
                               args.every, args.dt) for _, fix_args in variants]
        for rep in range(args.repeat):
            rounds.append([])
            for k, (label, _) in enumerate(variants):
                r = run(lmp, args.np, texts[k], work, f"v{k}_{rep}")
                if k == 0:
                    dem_runs.append(r[0])
                if best[k] is None or r[0] < best[k][0]:
                    best[k] = r
                if best_cpu[k] is None or r[6] < best_cpu[k]:
                    best_cpu[k] = r[6]
                rounds[-1].append((r[0], r[6]))
                print(f"  round {rep + 1}: {label}: {r[0] * 1e3:.3f} ms/step, CPU {r[6] * 1e3:.3f} ms/step",
                      flush=True)
    results = []
    for k, (label, _) in enumerate(variants):
        per_step, natoms, timing, modify, builds, pair, _ = best[k]
        results.append((label, per_step, timing, modify, builds, pair))

    dem = results[0][1]
    print(f"\nfix cfd/coupling benchmark: {natoms} particles, grid {nx} x {ny} x 1 "
          f"(cells {CELL_DIAMETERS} d), every {args.every}, dt {args.dt:g} s, {args.pair}, {args.warmup} warm-up + {args.steps} timed steps, "
          f"{args.np} rank(s), fastest of {args.repeat} rounds")
    print("DEM only: %.3f ms/step (runs: %s)" % (dem * 1e3, ", ".join("%.3f" % (t * 1e3) for t in dem_runs)))
    # Within one coupled run, the coupling's own cost is its Modify time above the DEM-only
    # run's Modify time (nve/sphere, setforce, wall/reflect): robust to load drifting
    # between runs on a shared machine.
    dem_modify = results[0][3]
    print(f"{'variant':46s} {'ms/step':>9s} {'x DEM':>7s} {'fix ms/step':>12s} {'x own DEM':>10s} "
          f"{'pair ms/step':>12s} {'neigh builds':>12s}")
    for label, per_step, _, modify, builds, pair in results:
        fix = max(0.0, modify - dem_modify)
        own = per_step / max(per_step - fix, 1e-12)
        print(f"{label:46s} {per_step * 1e3:9.3f} {per_step / dem:7.3f} {fix * 1e3:12.3f} {own:10.3f} "
              f"{pair * 1e3:12.3f} {builds:12d}")
    print("('pair ms/step' is LAMMPS's Pair row: the same bonded contacts are computed in every run;\n"
          " 'x own DEM' compares against the DEM work of the same run)")
    ratio = results[1][1] / dem
    fix = max(0.0, results[1][3] - dem_modify)
    own = results[1][1] / (results[1][1] - fix)
    print("CPU ms/step (fastest of the rounds): " +
          ", ".join(f"{label} {best_cpu[k] * 1e3:.3f}" for k, (label, _) in enumerate(variants)))
    print("coupled/DEM-only per round, wall (CPU): " +
          ", ".join(f"{r[1][0] / r[0][0]:.3f} ({r[1][1] / r[0][1]:.3f})" for r in rounds))
    print(f"\ncoupled/DEM-only per-step cost ratio: {ratio:.3f} between runs (the goal's measure), "
          f"{best_cpu[1] / best_cpu[0]:.3f} in CPU time, {own:.3f} "
          f"within the coupled run (loop / (loop - coupling)); goal <= {GOAL}: {'met' if ratio <= GOAL else 'NOT met'}")
    if results[1][2]:
        print("fix breakdown of the coupled scene (timed run):\n" + results[1][2])


if __name__ == "__main__":
    main()
