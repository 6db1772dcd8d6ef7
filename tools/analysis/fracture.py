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
               a linear fracture); None with fewer than 3 particles.

Usage: fracture.py DIR     (the run folder: atoms.STEP.dump files and log.* with the params)
"""
import math
import os
import sys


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


def diagnose(folder, x_mouth, y_mouth, radius):
    """Dict of reach, count, angle, elongation between the first and last dump of `folder`;
    None when it has fewer than two dumps."""
    dumps = dumps_of(folder)
    if len(dumps) < 2:
        return None
    first, last = read_dump(dumps[0]), read_dump(dumps[-1])
    points = broken_particles(first, last)
    angle, elongation = shape(points, x_mouth, y_mouth)
    return {"reach": broken_reach(first, last, x_mouth, y_mouth, radius), "count": len(points),
            "angle": angle, "elongation": elongation, "first": dumps[0], "last": dumps[-1]}


def mouth_of(log):
    """(x_mouth, y_mouth, wellbore radius) of an injection log (SceneLog): the mouth is on
    the front face x = 0.6 scale at the middle of the inlet patch."""
    return (0.6 * log.param("scale"), 0.5 * (log.param("y_in_lo") + log.param("y_in_hi")),
            0.5 * log.param("l"))


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    if len(argv) != 1:
        print(__doc__, file=sys.stderr)
        return 2
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    from scene_log import SceneLog
    folder = argv[0]
    logs = sorted((f for f in os.listdir(folder) if f.startswith("log.inject.")),
                  key=lambda f: int(f.rsplit(".", 1)[1]))
    logs = [os.path.join(folder, f) for f in logs] or [os.path.join(folder, "log.lammps")]
    d = diagnose(folder, *mouth_of(SceneLog(*logs)))
    if d is None:
        print(f"fracture: {folder} has fewer than two atoms.*.dump files", file=sys.stderr)
        return 1
    ang = "-" if d["angle"] is None else f"{d['angle']:.3g} deg"
    el = "-" if d["elongation"] is None else f"{d['elongation']:.3g}"
    print(f"fracture: {d['count']} particles lost bonds between {os.path.basename(d['first'])} "
          f"and {os.path.basename(d['last'])}; reach {d['reach']:.4g} m from the wellbore wall, "
          f"direction {ang} from x, elongation {el}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
