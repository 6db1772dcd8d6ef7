#!/usr/bin/python3
"""Particle and viscosity snapshots of an injection run (paper Figs. 6 and 8), as PNG.

For each time asked for (--at, several allowed):
  particles  every particle a circle of its radius, coloured by its in-plane displacement
             |(x, y) - (x0, y0)| (mm) since the injection's first dump (the reference);
             particles whose broken-bond count (dump column c_bonds: the bonds of that
             particle broken since bonding, compute gran/bonds) grew since the reference have
             a black edge (bonds the injection broke), those that had broken bonds already at
             the reference a grey one (broken while the wellbore opened, or before the first
             dump); particles drawn smaller than RING_PT get rings of that size instead;
  mu         the fluid viscosity mu (Pa s, log colour scale) of the fluid snapshot; with
             --outlines the particles of the nearest dump over it, outlined in white, or as a
             light veil where they are drawn smaller than RING_PT (grain-free channels then
             show in full colour).
Times are seconds since the injection start (step step0 of inject.state, dt of the log):
`peak` (the confirmed pressure peak of groups.py), `first-break` (the first bond
the injection broke), `end` (the last thermo row) or a number. The dump and the fluid
snapshot nearest to each time are used, never an interpolation, and each is printed with
its time.

Usage: plot_snapshot.py DIR [--at peak|end|first-break|T ...] [--what particles mu]
         [--out OUTDIR] [--name NAME] [--window MM] [--dmax MM] [--mu-range LO HI]
         [--outlines] [--frame box|bed] [--dpi 110]
DIR: a run folder of tools/studies/run_injection.py (atoms.STEP.dump, fluid_STEP.vti and
fluid.pvd, log.inject.N or log.lammps). A snapshot's time is that of its STEP, for dumps and
fluid snapshots alike. Writes OUTDIR/NAME_particles_LABEL.png and
OUTDIR/NAME_mu_LABEL.png (LABEL: peak, end, first-break or t<T>).
"""
import argparse
import math
import os
import sys

import numpy as np

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import EllipseCollection  # noqa: E402
from matplotlib.colors import LogNorm  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.ticker import FormatStrFormatter, LogLocator, NullFormatter  # noqa: E402

if not __package__:  # run as a script: the repository root on the path makes `tools` importable
    sys.path.insert(0, os.path.abspath(__file__).rsplit(os.sep + "tools" + os.sep, 1)[0])
from tools.analysis.fluid_vtk import ImageData, read_pvd  # noqa: E402
from tools.analysis.fracture import dumps_of, mouth_of  # noqa: E402
from tools.analysis.groups import first_break_time, fracture_peak  # noqa: E402
from tools.analysis.plot_pressure import run_logs  # noqa: E402
from tools.analysis.scene_log import LogError, SceneLog  # noqa: E402

NAMED_TIMES = ("peak", "end", "first-break")
KINDS = ("particles", "mu")
FRAMES = ("box", "bed")
MM = 1e3   # m -> mm on the axes


class SnapshotError(Exception):
    """The run folder or an option does not allow the figure; the message says why."""


def read_atoms(path):
    """Dict of arrays (id, x, y, radius, bonds) of a custom dump with columns id x y radius
    c_bonds among others, sorted by id, and 'step' (the dump's TIMESTEP)."""
    with open(path) as f:
        text = f.read()
    head = text.index("ITEM: TIMESTEP")
    step = int(text[head:].split("\n", 2)[1])
    at = text.index("ITEM: ATOMS")
    line_end = text.index("\n", at)
    cols = text[at:line_end].split()[2:]
    missing = [c for c in ("id", "x", "y", "radius", "c_bonds") if c not in cols]
    if missing:
        raise SnapshotError(f"{path}: no dump column {', '.join(missing)} (columns: {' '.join(cols)})")
    data = np.array(text[line_end + 1:].split(), dtype=float).reshape(-1, len(cols))
    data = data[np.argsort(data[:, cols.index("id")])]
    out = {name: data[:, cols.index(col)] for name, col in
           (("id", "id"), ("x", "x"), ("y", "y"), ("radius", "radius"), ("bonds", "c_bonds"))}
    out["id"] = out["id"].astype(np.int64)
    out["step"] = step
    return out


def match(ref, cur):
    """Index into ref of each particle of cur (by id); -1 for particles ref lacks."""
    pos = np.searchsorted(ref["id"], cur["id"])
    pos = np.clip(pos, 0, len(ref["id"]) - 1)
    found = ref["id"][pos] == cur["id"] if len(ref["id"]) else np.zeros(len(cur["id"]), bool)
    return np.where(found, pos, -1)


def displacement(ref, cur, frame="box"):
    """In-plane displacement |(x, y) - (x_ref, y_ref)| (m) of each particle of cur since the
    reference dump ref; NaN for particles the reference lacks. frame "bed": less the median
    displacement vector of all particles (the bed's bulk motion, e.g. towards a yielding
    servo wall), so what moved apart from the bed stands out."""
    if frame not in FRAMES:
        raise SnapshotError(f"--frame {frame}: use {' or '.join(FRAMES)}")
    i = match(ref, cur)
    known = i >= 0
    dx = np.where(known, cur["x"] - ref["x"][i], np.nan)
    dy = np.where(known, cur["y"] - ref["y"][i], np.nan)
    if frame == "bed" and known.any():
        dx, dy = dx - np.nanmedian(dx), dy - np.nanmedian(dy)
    return np.hypot(dx, dy)


def broken_flags(ref, cur):
    """(since, before) boolean arrays over the particles of cur: since, the particle's
    broken-bond count grew from ref to cur (bonds broken in between); before, it had broken
    bonds already in ref."""
    i = match(ref, cur)
    known = i >= 0
    ref_bonds = np.where(known, ref["bonds"][i], 0.0)
    return known & (cur["bonds"] > ref_bonds), known & (ref_bonds > 0)


def nearest(entries, t):
    """The (time, ...) entry of `entries` closest to time t; of two equally close ones the
    earlier."""
    if not entries:
        raise SnapshotError("no snapshots to choose from")
    return min(entries, key=lambda e: (abs(e[0] - t), e[0]))


class Run:
    """A run folder: its logs, injection start, dumps and fluid snapshots."""

    def __init__(self, folder):
        if not os.path.isdir(folder):
            raise SnapshotError(f"{folder}: not a folder (DIR must be a run folder of "
                                "tools/studies/run_injection.py)")
        self.folder = folder
        logs = [p for p in run_logs(folder) if os.path.exists(p)]
        if not logs:
            raise SnapshotError(f"{folder}: no log.inject.N or log.lammps (the times since "
                                "the injection start come from the log)")
        self.log = SceneLog(*logs)
        self.dt = self.log.param("dt")
        self.step0 = self.injection_start()
        self.times = self.log.time()
        self.dumps = [(self.time_of(int(os.path.basename(p).split(".")[1])), p)
                      for p in dumps_of(folder)]
        self.dumps = [d for d in self.dumps if d[0] >= -0.5 * self.dt]
        # Every fluid_STEP.vti of the folder, on the dumps' clock (its step): a run continued
        # from a restart file starts fluid.pvd anew, so the index may list only the latest
        # part's snapshots. fluid.pvd's time (the fluid's own clock, one fluid step ahead of
        # the DEM step that wrote the file) is printed beside it when listed.
        pvd = os.path.join(folder, "fluid.pvd")
        self.pvd_time = ({os.path.basename(p): t for t, p in read_pvd(pvd)}
                         if os.path.exists(pvd) else {})
        self.fluid = sorted((self.time_of(int(f[len("fluid_"):-len(".vti")])),
                             os.path.join(folder, f)) for f in os.listdir(folder)
                            if f.startswith("fluid_") and f.endswith(".vti")
                            and f[len("fluid_"):-len(".vti")].isdigit())
        self.fluid = [f for f in self.fluid if f[0] >= -0.5 * self.dt]

    def injection_start(self):
        """step0 of inject.state (the step the injection started at), else of the log."""
        state = os.path.join(self.folder, "inject.state")
        if os.path.exists(state):
            with open(state) as f:
                for line in f:
                    w = line.split()
                    if w[:3] == ["variable", "step0", "equal"]:
                        return int(float(w[3]))
        return int(self.log.param("step0"))

    def time_of(self, step):
        """Seconds since the injection start of DEM step `step`."""
        return (step - self.step0) * self.dt

    def end_time(self):
        return max(t for t in self.times if not math.isnan(t))

    def resolve(self, spec):
        """(label, time in s since the injection start) of an --at value."""
        t_end = self.end_time()
        if spec == "end":
            return "end", t_end
        if spec in ("peak", "first-break"):
            p = self.log.column("v_p_inlet")
            rows = [i for i, v in enumerate(p) if not math.isnan(v)]
            if spec == "first-break":
                t = first_break_time(self.log, rows, self.times)
                if t is None:
                    raise SnapshotError("--at first-break: the injection broke no bond within "
                                        f"the run (0 ... {t_end:.4g} s); use end or a time")
                return spec, t
            # the peak exactly as groups.py reports it
            pk = fracture_peak(self.log)
            if not pk["confirmed"]:
                raise SnapshotError(f"--at peak: no peak within the run (the pressure is highest, "
                                    f"{pk['value']:.4g} Pa, at {pk['time']:.4g} s; see "
                                    "groups.py's report); use end or a time")
            return spec, pk["time"]
        try:
            t = float(spec)
        except ValueError:
            raise SnapshotError(f"--at {spec}: use {', '.join(NAMED_TIMES)} or a time in s "
                                "since the injection start") from None
        if not -1e-12 <= t <= t_end + 1e-12:
            raise SnapshotError(f"--at {spec}: outside the run (0 ... {t_end:.4g} s since the "
                                "injection start)")
        return f"t{t:g}", t

    def reference(self):
        """(time, path) of the injection's first dump."""
        if not self.dumps:
            raise SnapshotError(f"{self.folder}: no atoms.STEP.dump files of the injection "
                                "(--what particles and --outlines need them)")
        return self.dumps[0]


def box_of(path):
    """(xlo, xhi, ylo, yhi) of a LAMMPS dump."""
    with open(path) as f:
        lines = [next(f) for _ in range(8)]
    b = next(i for i, line in enumerate(lines) if line.startswith("ITEM: BOX BOUNDS"))
    xlo, xhi = (float(v) for v in lines[b + 1].split()[:2])
    ylo, yhi = (float(v) for v in lines[b + 2].split()[:2])
    return xlo, xhi, ylo, yhi


def view_of(box, mouth, window):
    """(x0, x1, y0, y1) in m: the box, or `window` m around the wellbore mouth."""
    if window is None:
        return box
    xm, ym, _ = mouth
    return (max(box[0], xm - window), box[1], max(box[2], ym - window), min(box[3], ym + window))


def circles(ax, atoms, **kw):
    """An EllipseCollection of the particles in data units (mm)."""
    d = 2.0 * atoms["radius"] * MM
    coll = EllipseCollection(d, d, np.zeros_like(d), units="xy",
                             offsets=np.column_stack([atoms["x"] * MM, atoms["y"] * MM]),
                             offset_transform=ax.transData, **kw)
    ax.add_collection(coll)
    return coll


def new_axes(view):
    """Figure and axes for the view (mm): the view's shape within 7 x 6 inches, with room for
    the labels and a colour bar."""
    w, h = view[1] - view[0], view[3] - view[2]
    scale = min(7.0 / w, 6.0 / h)
    fig, ax = plt.subplots(figsize=(max(w * scale, 3.0) + 2.0, max(h * scale, 2.0) + 1.2))
    ax.set_xlim(view[0] * MM, view[1] * MM)
    ax.set_ylim(view[2] * MM, view[3] * MM)
    ax.set_aspect("equal")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    return fig, ax


def drawn_diameter(fig, ax, view, radius):
    """The diameter (points) a particle of `radius` (m) is drawn at."""
    width_in = fig.get_size_inches()[0] * ax.get_position().width
    return 2.0 * radius / (view[1] - view[0]) * width_in * 72.0


def edge_width(fig, ax, view, radius):
    """Edge line width (points) of a particle: a quarter of its drawn diameter, at most 1."""
    return max(0.1, min(1.0, 0.25 * drawn_diameter(fig, ax, view, radius)))


# Below this drawn diameter (points) a particle's edge is too thin to see: the flagged
# particles get a ring of this size instead.
RING_PT = 7.0


def wellbore(ax, mouth):
    """The wellbore's initial outline (half circle of radius l/2 at the mouth), dashed."""
    xm, ym, rw = mouth
    a = np.linspace(0.5 * math.pi, 1.5 * math.pi, 60)
    ax.plot((xm + rw * np.cos(a)) * MM, (ym + rw * np.sin(a)) * MM, "--", color="0.4", lw=0.8)


def particle_state(ref, cur, frame="box"):
    """What the particle figure shows of dump `cur` against the reference dump `ref`: a dict
    of id, disp (m), since and before (broken_flags) over cur's particles."""
    since, before = broken_flags(ref, cur)
    return {"id": cur["id"], "disp": displacement(ref, cur, frame), "since": since,
            "before": before}


def plot_particles(path, name, t_label, cur, state, ref_time, t_dump, view, mouth, dmax, dpi,
                   frame="box"):
    """The particles of `cur` coloured by displacement since the reference, broken ones
    edged (state: particle_state)."""
    disp, since, before = state["disp"] * MM, state["since"], state["before"]
    top = dmax if dmax is not None else max(float(np.nanpercentile(disp, 99.5)), 1e-6)
    fig, ax = new_axes(view)
    radius = float(np.median(cur["radius"]))
    lw = edge_width(fig, ax, view, radius)
    rings = drawn_diameter(fig, ax, view, radius) < RING_PT
    # many small discs: smoothing their edges would triple the file for nothing to see
    coll = circles(ax, cur, cmap="viridis", linewidths=0, antialiaseds=not rings)
    coll.set_array(np.nan_to_num(disp))
    coll.set_clim(0.0, top)
    for flag, colour in ((before & ~since, "0.55"), (since, "black")):
        if not flag.any():
            continue
        if rings:
            ax.scatter(cur["x"][flag] * MM, cur["y"][flag] * MM, s=RING_PT ** 2, marker="o",
                       facecolors="none", edgecolors=colour, linewidths=0.8)
        else:
            circles(ax, {k: v[flag] for k, v in cur.items() if k != "step"},
                    facecolors="none", edgecolors=colour, linewidths=lw)
    wellbore(ax, mouth)
    bar = fig.colorbar(coll, ax=ax, extend="max" if np.nanmax(disp) > top else "neither",
                       fraction=0.04, pad=0.02)
    bar.set_label(f"displacement since t = {ref_time:.4g} s (mm)" if frame == "box" else
                  f"displacement since t = {ref_time:.4g} s\nless the bed's median (mm)")
    ax.legend(handles=[
        Line2D([], [], marker="o", ls="", mfc="none", mec="black",
               label=f"lost bonds since t = {ref_time:.4g} s ({int(since.sum())})"),
        Line2D([], [], marker="o", ls="", mfc="none", mec="0.55",
               label=f"broken bonds at t = {ref_time:.4g} s ({int((before & ~since).sum())})")],
        loc="lower left", fontsize=8, framealpha=0.8,
        title=f"rings of {RING_PT:g} pt around the particles" if rings else None,
        title_fontsize=7)
    ax.set_title(f"{name}\nparticles at t = {t_dump:.4g} s since injection start ({t_label})",
                 fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=dpi)
    plt.close(fig)


def mu_grid(image):
    """(x cell edges in mm, y cell edges in mm, mu[j, i] in Pa s) of the one cell layer of a
    fluid snapshot."""
    if "mu" not in image.cells:
        raise SnapshotError(f"fluid snapshot has no cell array mu (arrays: {', '.join(image.cells)})")
    xe = (image.origin[0] + np.arange(image.shape[2] + 1) * image.spacing[0]) * MM
    ye = (image.origin[1] + np.arange(image.shape[1] + 1) * image.spacing[1]) * MM
    return xe, ye, image.cells["mu"][0]


def mu_limits(mu, mu_range=None):
    """The log colour scale's (low, high) in Pa s: mu_range, else the smallest and largest
    positive value of the field."""
    if mu_range:
        return tuple(mu_range)
    positive = mu[mu > 0]
    if positive.size == 0:
        raise SnapshotError("the fluid snapshot has no positive viscosity to draw on a log scale")
    lo, hi = float(positive.min()), float(positive.max())
    return lo, hi if hi > lo else lo * 1.01


def plot_mu(path, name, t_label, image, t_fluid, outline, view, mouth, mu_range, dpi):
    """The cell field mu of `image` (log scale), the particles of `outline` drawn over it."""
    xe, ye, mu = mu_grid(image)
    lo, hi = mu_limits(mu, mu_range)
    fig, ax = new_axes(view)
    mesh = ax.pcolormesh(xe, ye, np.where(mu > 0, mu, np.nan), cmap="turbo",
                         norm=LogNorm(vmin=lo, vmax=hi), shading="flat")
    if outline is not None:
        radius = float(np.median(outline["radius"]))
        if drawn_diameter(fig, ax, view, radius) >= RING_PT:
            circles(ax, outline, facecolors="none", edgecolors="white", alpha=0.7,
                    linewidths=0.5 * edge_width(fig, ax, view, radius))
        else:
            # too small for outlines: a light veil over the grains, the open channels clear
            circles(ax, outline, facecolors="white", edgecolors="none", alpha=0.25,
                    linewidths=0, antialiaseds=False)
    wellbore(ax, mouth)
    positive = mu[mu > 0]
    below, above = bool((positive < lo).any()), bool((positive > hi).any())
    bar = fig.colorbar(mesh, ax=ax, fraction=0.04, pad=0.02,
                       extend={(True, True): "both", (True, False): "min",
                               (False, True): "max"}.get((below, above), "neither"))
    bar.set_label("viscosity mu (Pa s)")
    bar.ax.yaxis.set_major_locator(LogLocator(subs=(1.0, 2.0, 5.0)))
    bar.ax.yaxis.set_major_formatter(FormatStrFormatter("%g"))
    bar.ax.yaxis.set_minor_formatter(NullFormatter())
    ax.set_title(f"{name}\nfluid viscosity at t = {t_fluid:.4g} s since injection start "
                 f"({t_label})", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=dpi)
    plt.close(fig)


def make(folder, at, what=KINDS, out=".", name=None, window=None, dmax=None, mu_range=None,
         outlines=False, dpi=110, frame="box", say=print):
    """Write the figures; returns one dict per figure: kind, label, requested (s), time (s)
    and source (path) of the dump or fluid snapshot used, png, and for particles the
    particle_state."""
    run = Run(folder)
    name = name or os.path.basename(os.path.normpath(folder))
    wanted = [run.resolve(spec) for spec in at]
    need_dumps = "particles" in what or outlines
    if need_dumps:
        ref_time, ref_path = run.reference()
        box = box_of(ref_path)
        if ref_time > 0.5 * run.dt:
            say(f"plot_snapshot: the run has no dump at the injection start; displacements and "
                f"bonds count from its first dump {os.path.basename(ref_path)} "
                f"(t = {ref_time:.4g} s)")
    if "mu" in what:
        if not run.fluid:
            raise SnapshotError(f"{folder}: no fluid_STEP.vti snapshots of the injection "
                                "(--what mu needs them)")
        first = ImageData(run.fluid[0][1])
        if not need_dumps:
            box = (first.origin[0], first.origin[0] + first.shape[2] * first.spacing[0],
                   first.origin[1], first.origin[1] + first.shape[1] * first.spacing[1])
    mouth = mouth_of(run.log)
    view = view_of(box, mouth, None if window is None else window / MM)
    os.makedirs(out, exist_ok=True)
    ref = read_atoms(ref_path) if need_dumps else None
    made = []
    for label, t in wanted:
        cur = None
        if need_dumps:
            t_dump, dump = nearest(run.dumps, t)
            say(f"plot_snapshot: {label} (t = {t:.4g} s): dump {os.path.basename(dump)} "
                f"at t = {t_dump:.4g} s")
            cur = read_atoms(dump)
        if "particles" in what:
            png = os.path.join(out, f"{name}_particles_{label}.png")
            state = particle_state(ref, cur, frame)
            plot_particles(png, name, label, cur, state, ref_time, t_dump, view, mouth, dmax,
                           dpi, frame)
            made.append({"kind": "particles", "label": label, "requested": t, "time": t_dump,
                         "source": dump, "png": png, **state})
            say(f"plot_snapshot: wrote {png}")
        if "mu" in what:
            t_fluid, vti = nearest(run.fluid, t)
            listed = run.pvd_time.get(os.path.basename(vti))
            say(f"plot_snapshot: {label} (t = {t:.4g} s): fluid snapshot {os.path.basename(vti)} "
                f"at t = {t_fluid:.4g} s ("
                + (f"fluid time {listed:.6g} s in fluid.pvd" if listed is not None
                   else "not in fluid.pvd")
                + (f"; outlines from the dump at {t_dump:.4g} s" if outlines else "") + ")")
            png = os.path.join(out, f"{name}_mu_{label}.png")
            plot_mu(png, name, label, ImageData(vti), t_fluid, cur if outlines else None,
                    view, mouth, mu_range, dpi)
            made.append({"kind": "mu", "label": label, "requested": t, "time": t_fluid,
                         "source": vti, "png": png})
            say(f"plot_snapshot: wrote {png}")
    return made


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("folder", help="run folder of tools/studies/run_injection.py")
    ap.add_argument("--at", nargs="+", default=["end"], metavar="peak|end|first-break|T",
                    help="times of the figures (s since the injection start; default end)")
    ap.add_argument("--what", nargs="+", default=list(KINDS), choices=KINDS)
    ap.add_argument("--out", default=".", help="folder of the PNGs (default .)")
    ap.add_argument("--name", help="the case's name in titles and file names (default: DIR's)")
    ap.add_argument("--window", type=float, metavar="MM",
                    help="show only MM mm around the wellbore mouth (default: the whole box)")
    ap.add_argument("--dmax", type=float, metavar="MM",
                    help="top of the displacement colour scale (mm; default the 99.5th percentile)")
    ap.add_argument("--frame", choices=FRAMES, default="box",
                    help="displacement in the box (default) or less the bed's median motion")
    ap.add_argument("--mu-range", type=float, nargs=2, metavar=("LO", "HI"),
                    help="viscosity colour range (Pa s; default the field's)")
    ap.add_argument("--outlines", action="store_true", help="particle outlines on the mu field")
    ap.add_argument("--dpi", type=int, default=110)
    args = ap.parse_args(argv)
    if args.window is not None and args.window <= 0:
        ap.error(f"--window must be > 0 mm (got {args.window:g})")
    if args.dmax is not None and args.dmax <= 0:
        ap.error(f"--dmax must be > 0 mm (got {args.dmax:g})")
    if args.mu_range and not 0 < args.mu_range[0] < args.mu_range[1]:
        ap.error(f"--mu-range needs 0 < LO < HI (got {args.mu_range[0]:g} {args.mu_range[1]:g})")
    try:
        make(args.folder, args.at, args.what, args.out, args.name, args.window, args.dmax,
             args.mu_range, args.outlines, args.dpi, args.frame)
    except (SnapshotError, LogError, OSError) as e:
        print(f"plot_snapshot: error: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
