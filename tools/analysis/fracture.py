#!/usr/bin/python3
"""Fracture diagnostics of an injection run from its particle dumps.

A particle belongs to the fracture when its broken-bond count (dump column c_bonds) grew
between the first dump of the injection and a later one. From those particles, with the
wellbore mouth at (x_mouth, y_mouth) on the front face and the wellbore radius r_w:
  reach        the largest distance from the mouth minus r_w (m): how far the broken
               bonds reach into the bed; 0 without any;
  count        the number of such particles;
  angle        the direction of the broken zone, from the principal axis of the particles'
               offsets from the mouth (second moments): 0 deg along x (the injection axis,
               perpendicular to the least stress sigma3 on the y faces), 90 deg along y;
  elongation   the square root of the ratio of the two principal moments (1: round, large:
               a linear fracture); None with fewer than 3 particles;
  cavity_growth  the growth of the grain-free region open to the wellbore (m^2 in the plane):
               the pixels (half a grain radius wide) farther than 1.2 grain radii from every
               grain centre, connected to the wellbore mouth, last dump minus first;
  opened       the cavity growth over the area of the broken zone (its particles times the
               area per particle of the packing): how much of the broken zone the fluid has
               cleared of grains;
  mechanism    the run's mechanism: "grain displacement" when the fluid cleared more than a
               quarter of the broken zone (opened > 0.25: the grains were pushed aside, the
               wellbore expands), "infiltration" when less (bonds broke with the grains left
               in place, the fluid flowing between them); None without a broken zone;
  fractures    the broken zone split into fractures: its particles outside the near-wellbore
               disc (radius r_w + 3 grain diameters around the mouth), grouped into chains of
               neighbours (centres closer than 2.5 grain diameters: along a crack, the
               grains that lost bonds on one side may be a grain apart where one kept all
               its bonds; at 1.5 diameters the paper-scale base case's 75 mm crack along x
               falls apart into pieces, at 3 diameters two cracks 52 deg apart at scale 0.15
               merge); a group that starts
               within 2 diameters of the disc and reaches at least 3 diameters beyond it is
               one fracture, the rest (stubs and breaks away from the wellbore) are
               isolated breaks. Per fracture: its
               length (m, the farthest particle's distance from the mouth minus r_w), angle
               (its principal axis from the x axis in [0, 90] deg; sigma3 acts on the y faces,
               so 0 is the direction a fracture perpendicular to sigma3 takes), area (m^2,
               its particles times the area per particle of the packing) and width (area
               over the length beyond the disc, m);
  broken_area  all particles that lost bonds times the area per particle (m^2).

Usage: fracture.py DIR     (the run folder: atoms.STEP.dump files and log.* with the params)
"""
import argparse
import math
import os
import sys

import numpy as np

if not __package__:  # run as a script: the repository root on the path makes `tools` importable
    sys.path.insert(0, os.path.abspath(__file__).rsplit(os.sep + "tools" + os.sep, 1)[0])
from tools.analysis.scene_log import SceneLog  # noqa: E402

# Share of the broken zone the fluid must clear of grains for the mechanism to count as
# grain displacement rather than infiltration.
OPENED_DISPLACEMENT = 0.25
# A pixel is grain-free when every grain centre is farther than this many radii from it:
# the interstices of touching grains (1.15 radii from their centres in a triangle, 1.41 in a
# square) stay closed off, holes of a grain's size are open.
CAVITY_INFLATE = 1.2


def read_dump(path):
    """id -> (x, y, broken bonds) of a custom dump with columns id ... x y ... c_bonds."""
    with open(path) as f:
        lines = f.read().splitlines()
    head = next(i for i, line in enumerate(lines) if line.startswith("ITEM: ATOMS"))
    cols = lines[head].split()[2:]
    ix, iy, ib, iid = cols.index("x"), cols.index("y"), cols.index("c_bonds"), cols.index("id")
    out = {}
    for line in lines[head + 1:]:
        w = line.split()
        if w:
            out[int(w[iid])] = (float(w[ix]), float(w[iy]), float(w[ib]))
    return out


def dumps_of(folder):
    """The folder's atoms.STEP.dump files in step order."""
    files = [f for f in os.listdir(folder) if f.startswith("atoms.") and f.endswith(".dump")]
    return [os.path.join(folder, f) for f in sorted(files, key=lambda f: int(f.split(".")[1]))]


def read_positions(path):
    """(x, y, radius) arrays and the box (xlo, xhi, ylo, yhi) of a custom dump with columns
    x y radius."""
    with open(path) as f:
        lines = f.read().splitlines()
    b = next(i for i, line in enumerate(lines) if line.startswith("ITEM: BOX BOUNDS"))
    xlo, xhi = (float(v) for v in lines[b + 1].split()[:2])
    ylo, yhi = (float(v) for v in lines[b + 2].split()[:2])
    head = next(i for i, line in enumerate(lines) if line.startswith("ITEM: ATOMS"))
    cols = lines[head].split()[2:]
    data = np.array([line.split() for line in lines[head + 1:] if line.strip()], dtype=float)
    if data.size == 0:
        return np.zeros(0), np.zeros(0), np.zeros(0), (xlo, xhi, ylo, yhi)
    return (data[:, cols.index("x")], data[:, cols.index("y")], data[:, cols.index("radius")],
            (xlo, xhi, ylo, yhi))


def cavity_area(x, y, r, box, x_mouth, y_mouth, half_width, window):
    """Area (m^2) of the grain-free region connected to the wellbore mouth: pixels of half the
    smallest grain radius within `window` of the mouth, free when no grain centre lies within
    CAVITY_INFLATE radii; the region is grown from the free pixels next to the mouth (on the
    face x = x_mouth, |y - y_mouth| < half_width) through free pixels (4-neighbours)."""
    if len(r) == 0:
        return 0.0
    h = 0.5 * float(r.min())
    x0 = max(box[0], x_mouth - window)
    y0, y1 = max(box[2], y_mouth - window), min(box[3], y_mouth + window)
    nx, ny = int(math.ceil((x_mouth - x0) / h)), int(math.ceil((y1 - y0) / h))
    free = np.ones((ny, nx), dtype=bool)
    reach = CAVITY_INFLATE * r
    span = int(math.ceil(float(reach.max()) / h)) + 1
    offs = np.arange(-span, span + 1)
    ci, cj = np.floor((x - x0) / h).astype(int), np.floor((y - y0) / h).astype(int)
    for di in offs:
        for dj in offs:
            i, j = ci + di, cj + dj
            ok = (i >= 0) & (i < nx) & (j >= 0) & (j < ny)
            px, py = x0 + (i[ok] + 0.5) * h, y0 + (j[ok] + 0.5) * h
            hit = (px - x[ok]) ** 2 + (py - y[ok]) ** 2 < reach[ok] ** 2
            free[j[ok][hit], i[ok][hit]] = False
    yc = y0 + (np.arange(ny) + 0.5) * h
    region = np.zeros_like(free)
    region[:, -1] = free[:, -1] & (np.abs(yc - y_mouth) < half_width)
    while True:
        grown = region.copy()
        grown[1:, :] |= region[:-1, :]
        grown[:-1, :] |= region[1:, :]
        grown[:, 1:] |= region[:, :-1]
        grown[:, :-1] |= region[:, 1:]
        grown &= free
        if (grown == region).all():
            break
        region = grown
    return float(region.sum()) * h * h


def mechanism_of(opened):
    """The run's mechanism from the share of the broken zone cleared of grains."""
    if opened is None:
        return None
    return "grain displacement" if opened > OPENED_DISPLACEMENT else "infiltration"


def broken_particles(first, last):
    """(x, y) of the particles of `last` whose broken-bond count grew since `first`."""
    return [(x, y) for aid, (x, y, nb) in last.items() if aid in first and nb > first[aid][2]]


def broken_reach(first, last, x_mouth, y_mouth, radius):
    """Largest distance from the wellbore mouth (x_mouth, y_mouth), minus the wellbore
    radius, of a particle whose broken-bond count grew from `first` to `last`; 0 if none."""
    reach = 0.0
    for x, y in broken_particles(first, last):
        reach = max(reach, math.hypot(x - x_mouth, y - y_mouth) - radius)
    return reach


def shape(points, x_mouth, y_mouth):
    """(angle in degrees in [0, 90], elongation) of the offsets from the mouth; (None, None)
    with fewer than 3 points. The angle is that of the principal axis with the larger moment
    from the x axis, folded into [0, 90] (the half cell is symmetric about the wellbore axis
    only in the mean)."""
    if len(points) < 3:
        return None, None
    sxx = sum((x - x_mouth) ** 2 for x, _ in points)
    syy = sum((y - y_mouth) ** 2 for _, y in points)
    sxy = sum((x - x_mouth) * (y - y_mouth) for x, y in points)
    mean = 0.5 * (sxx + syy)
    half = math.sqrt(0.25 * (sxx - syy) ** 2 + sxy ** 2)
    big, small = mean + half, mean - half
    angle = abs(math.degrees(0.5 * math.atan2(2.0 * sxy, sxx - syy)))
    angle = 180.0 - angle if angle > 90.0 else angle
    elongation = math.sqrt(big / small) if small > 0 else float("inf")
    return angle, elongation


def groups_of(points, link):
    """Connected groups (lists of indices) of points linked when closer than `link`."""
    pts = np.asarray(points, dtype=float).reshape(-1, 2)
    n = len(pts)
    parent = list(range(n))

    def root(i):
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    if n:
        # cells of size `link`: neighbours are in the same or an adjacent cell
        keys = np.floor(pts / link).astype(int)
        cells = {}
        for i, k in enumerate(map(tuple, keys)):
            cells.setdefault(k, []).append(i)
        for (cx, cy), members in cells.items():
            for dx in (-1, 0, 1):
                for dy in (-1, 0, 1):
                    for j in cells.get((cx + dx, cy + dy), ()):
                        for i in members:
                            if i < j and np.hypot(*(pts[i] - pts[j])) < link:
                                parent[root(i)] = root(j)
    groups = {}
    for i in range(n):
        groups.setdefault(root(i), []).append(i)
    return sorted(groups.values(), key=lambda g: (-len(g), g[0]))


def fractures(points, x_mouth, y_mouth, radius, grain, per_particle):
    """(fractures, isolated) of the broken particles `points` (list of (x, y)): see the module
    docstring. grain: the grain diameter (m); per_particle: the area per particle of the
    packing (m^2). Each fracture is a dict of count, length, angle, area, width."""
    core = radius + 3.0 * grain
    outside = [p for p in points if math.hypot(p[0] - x_mouth, p[1] - y_mouth) > core]
    found, isolated = [], 0
    for g in groups_of(outside, 2.5 * grain):
        members = [outside[i] for i in g]
        dist = [math.hypot(x - x_mouth, y - y_mouth) for x, y in members]
        if min(dist) > core + 2.0 * grain or max(dist) - core < 3.0 * grain:
            isolated += len(members)
            continue
        angle, _ = shape(members, x_mouth, y_mouth)
        if angle is None:    # two particles: the direction of the farther one
            x, y = members[int(np.argmax(dist))]
            angle = abs(math.degrees(math.atan2(y - y_mouth, x - x_mouth)))
            angle = 180.0 - angle if angle > 90.0 else angle
        area = len(members) * per_particle
        found.append({"count": len(members), "length": max(dist) - radius, "angle": angle,
                      "area": area, "width": area / max(max(dist) - core, grain)})
    found.sort(key=lambda f: -f["length"])
    return found, isolated


def diagnose(folder, x_mouth, y_mouth, radius):
    """Dict of reach, count, angle, elongation between the first and last dump of `folder`;
    None when it has fewer than two dumps."""
    dumps = dumps_of(folder)
    if len(dumps) < 2:
        return None
    first, last = read_dump(dumps[0]), read_dump(dumps[-1])
    points = broken_particles(first, last)
    angle, elongation = shape(points, x_mouth, y_mouth)
    reach = broken_reach(first, last, x_mouth, y_mouth, radius)
    # the cavity within reach of the broken zone (at least four wellbore sizes)
    window = max(reach + 2.0 * radius, 8.0 * radius) + 0.01
    snaps = [read_positions(path) for path in (dumps[0], dumps[-1])]
    areas = [cavity_area(x, y, r, box, x_mouth, y_mouth, radius, window)
             for x, y, r, box in snaps]
    _, _, r, box = snaps[0]
    per_particle = (box[1] - box[0]) * (box[3] - box[2]) / max(len(r), 1)
    growth = areas[1] - areas[0]
    opened = growth / (len(points) * per_particle) if points else None
    grain = 2.0 * float(np.median(r)) if len(r) else 0.0
    branches, isolated = fractures(points, x_mouth, y_mouth, radius, grain, per_particle)
    return {"reach": reach, "count": len(points), "angle": angle, "elongation": elongation,
            "fractures": branches, "isolated": isolated, "broken_area": len(points) * per_particle,
            "cavity_first": areas[0], "cavity_last": areas[1], "cavity_growth": growth,
            "opened": opened, "mechanism": mechanism_of(opened),
            "first": dumps[0], "last": dumps[-1]}


def mouth_of(log):
    """(x_mouth, y_mouth, wellbore radius) of an injection log (SceneLog): the mouth is on
    the front face x = 0.6 scale at the middle of the inlet patch."""
    return (0.6 * log.param("scale"), 0.5 * (log.param("y_in_lo") + log.param("y_in_hi")),
            0.5 * log.param("l"))


def report_lines(d):
    """The diagnostics of diagnose() as lines of text, each starting with 'fracture'."""
    ang = "-" if d["angle"] is None else f"{d['angle']:.3g} deg"
    el = "-" if d["elongation"] is None else f"{d['elongation']:.3g}"
    op = "-" if d["opened"] is None else f"{d['opened']:.3g}"
    lines = [
        f"fracture: {d['count']} particles lost bonds between {os.path.basename(d['first'])} "
        f"and {os.path.basename(d['last'])}; reach {d['reach']:.4g} m from the wellbore wall, "
        f"direction {ang} from x, elongation {el}",
        f"fracture: grain-free cavity at the wellbore {d['cavity_first']:.4g} -> "
        f"{d['cavity_last']:.4g} m^2 (growth {d['cavity_growth']:.4g} m^2), {op} of the broken "
        f"zone cleared: mechanism {d['mechanism'] or '-'}",
        f"fracture: {len(d['fractures'])} fracture(s) from the wellbore, broken area "
        f"{d['broken_area']:.4g} m^2, {d['isolated']} particle(s) in isolated breaks"]
    for k, f in enumerate(d["fractures"], 1):
        lines.append(f"fracture {k}: length {f['length']:.4g} m, {f['angle']:.3g} deg from x "
                     f"(0: perpendicular to sigma3), width {f['width']:.3g} m, area "
                     f"{f['area']:.4g} m^2, {f['count']} particles")
    return lines


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0],
                                     epilog="See the module docstring for the quantities.")
    parser.add_argument("folder", help="the run folder: atoms.STEP.dump files and log.* with the params")
    folder = parser.parse_args(argv).folder
    if not os.path.isdir(folder):
        parser.error(f"no folder {folder}")
    logs = sorted((f for f in os.listdir(folder) if f.startswith("log.inject.")),
                  key=lambda f: int(f.rsplit(".", 1)[1]))
    logs = [os.path.join(folder, f) for f in logs] or [os.path.join(folder, "log.lammps")]
    d = diagnose(folder, *mouth_of(SceneLog(*logs)))
    if d is None:
        print(f"fracture: {folder} has fewer than two atoms.*.dump files", file=sys.stderr)
        return 1
    for line in report_lines(d):
        print(line)
    return 0


if __name__ == "__main__":
    sys.exit(main())
