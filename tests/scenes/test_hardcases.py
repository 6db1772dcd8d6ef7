#!/usr/bin/python3
"""Hard cases stay stable: the reduced inputs of inputs/hardcases run to the end with
finite thermo, bounded inlet pressure (closed-form frozen-bed pressure times a safety
factor), void fraction within [alpha_min, 1], pressure-solver iterations below maxiter,
bounded particle speeds, no sign-alternating inlet pressure, outlet flow = inlet flow on
every row (also while particles leave the box: the fluid continuity counts the fluid
volume only), broken bonds never decreasing and intact + broken never increasing. A mutation check
runs case 2 with `continuity lagged` and requires the sign-change counter to flag it.

Usage: test_hardcases.py LMP_CFDDEM [case ...] [--coarse] [-var NAME VALUE ...]
(a unittest suite, one test per case; each check prints an ok/FAIL line)
(cases: stiff xanthan_rest xanthan_dt high_rate alpha_bounds crossing crossing_mpi mutation; default
all of these; stiff_long only when named; crossing_mpi runs mpiexec -np 2, from MPIEXEC or PATH). The -var
pairs go to every run (for manual mutation checks, inputs/hardcases/README.md). About 380
particles each, a few s per case.
"""
import math
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
INPUTS = os.path.normpath(os.path.join(HERE, "..", "..", "inputs", "hardcases"))
FAILURES = []
EXTRA = []         # -var pairs from the command line, appended to every run

D = 0.002          # m, particle diameter (in.hard_bed)
MAXITER = 1000     # pressure solver limit (in.hard_fluid)
TOL = 1e-8         # pressure solver relative residual (in.hard_fluid)
MOM_MAXITER = 2000 # momentum (viscous) solve limit (the fix's default)
SAFETY = 3.0       # inlet pressure bound = SAFETY x closed-form frozen-bed pressure
V_BOUND = 1.0      # m/s; stable runs stay below 0.3, the blow-ups seen reach several m/s
# Sign changes of p_inlet between consecutive fluid steps allowed, as a fraction of the
# steps: a steady or slowly varying pressure has none or one, the lagged-continuity
# oscillation flips almost every step.
SIGN_FRACTION = 0.1


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        FAILURES.append(what)
    return cond


def run(lmp, case, tmp, extra=(), launcher=()):
    cmd = list(launcher) + [lmp, "-in", os.path.join(INPUTS, "in." + case), "-var", "inputdir", INPUTS,
           "-log", os.path.join(tmp, "log.lammps")] + list(extra) + EXTRA
    proc = subprocess.run(cmd, cwd=tmp, capture_output=True, text=True, timeout=300)
    return proc, os.path.join(tmp, "log.lammps")


def fluid_rows(path):
    """Thermo rows of the fluid stage (the block whose header has f_cfd[1]) as a dict of
    columns; the raw words, so that nan/inf are seen; plus the `hardcase: param` values."""
    cols, params, header = None, {}, None
    if not os.path.exists(path):
        return {}, {}
    with open(path) as f:
        for line in f:
            words = line.split()
            if not words:
                continue
            if words[0] == "Step":
                header = words if "f_cfd[1]" in words else None
                if header:
                    cols = {w: [] for w in header}
                continue
            if line.startswith("hardcase: param"):
                it = iter(words[2:])
                params = {k: float(v) for k, v in zip(it, it)}
            if header and len(words) == len(header) and words[0].isdigit():
                for w, v in zip(header, words):
                    cols[w].append(v)
            elif header and words[0] == "Loop":
                header = None
    return cols or {}, params


def vti_array(path, name):
    """The values of the ascii DataArray `name` of a VTK image file."""
    with open(path) as f:
        text = f.read()
    start = text.index(f'Name="{name}"')
    body = text[text.index(">", start) + 1:text.index("</DataArray>", start)]
    return [float(v) for v in body.split()]


def sign_changes(p):
    return sum(1 for a, b in zip(p, p[1:]) if a * b < 0)


def powerlaw_C(alpha, K, n):
    """Frozen bed, model A with the paper's power-law drag (doc fix_cfd_coupling):
    alpha dp/dx = n_p f_d with n_p = (1-alpha)/V_p, f_d = F_CM K u^n (1-alpha) V_p/(d^(n+1) alpha),
    u = U/alpha, so dp/dx = C U^n with C = F_CM K (1-alpha)^2/(d^(n+1) alpha^(2+n))."""
    f_cm = 150.0 / 12.0 * (9 + 3 / n) ** n * alpha ** (2 * (1 - n)) * (1 - alpha) ** n
    return f_cm * K * (1 - alpha) ** 2 / (D ** (n + 1) * alpha ** (2 + n))


def p_frozen_1d(U, alpha, K, n, L):
    return powerlaw_C(alpha, K, n) * U ** n * L


def p_frozen_radial(U, alpha, K, n, rw, R):
    """Half-disk wellbore of radius rw fed with Q = U (2 rw) b: the superficial speed at
    radius r is U 2 rw/(pi r); integrated from rw to the farthest outlet R (an upper bound:
    the side outlets are nearer)."""
    return (powerlaw_C(alpha, K, n) * (U * 2 * rw / math.pi) ** n
            * (R ** (1 - n) - rw ** (1 - n)) / (1 - n))


def common(case, proc, cols, params, p_bound, alpha_min=0.2):
    """The checks every case shares; returns the numeric columns or None."""
    ok = check(proc.returncode == 0, f"{case}: lmp_cfddem exit status 0 (got {proc.returncode})")
    if not ok:
        print("\n".join((proc.stdout + proc.stderr).splitlines()[-10:]))
        return None
    if not check(len(cols.get("Step", [])) > 10, f"{case}: fluid-stage thermo rows present"):
        return None
    num = {k: [float(v) for v in vs] for k, vs in cols.items()}
    check(all(math.isfinite(v) for vs in num.values() for v in vs),
          f"{case}: every thermo value finite ({len(num['Step'])} rows x {len(num)} columns)")
    p = num["f_cfd[1]"]
    pmax = max(abs(v) for v in p)
    check(pmax <= SAFETY * p_bound,
          f"{case}: max |p_inlet| {pmax:.4g} Pa <= {SAFETY} x closed-form bound {p_bound:.4g} Pa"
          f" (ratio {pmax / p_bound:.3f})")
    it = max(num["f_cfd[4]"])
    check(it < MAXITER, f"{case}: pressure-solver iterations <= {it:.0f} < maxiter {MAXITER}")
    mit = max(num["f_cfd[22]"])
    check(mit < MOM_MAXITER, f"{case}: momentum-solve iterations <= {mit:.0f} < maxiter {MOM_MAXITER}")
    res = max(num["f_cfd[5]"])
    check(res <= TOL, f"{case}: pressure residual <= {res:.3g} <= tol {TOL}")
    amin = min(num["f_cfd[7]"])
    check(alpha_min - 1e-12 <= amin <= 1.0, f"{case}: min void fraction {amin:.4f} in [{alpha_min}, 1]")
    vmax = max(num["c_spmax"][1:])
    check(vmax < V_BOUND, f"{case}: max particle speed {vmax:.4g} m/s < {V_BOUND} m/s")
    q_in, q_out = num["f_cfd[2]"], num["f_cfd[3]"]
    worst = max(abs(b - a) for a, b in zip(q_in, q_out)) / max(map(abs, q_in))
    check(worst <= 1e-6, f"{case}: outlet flow = inlet flow on every row (worst {worst:.2g}; "
                         "thermo prints 8 digits)")
    if "c_bonds[2]" in num:
        intact, broken = num["c_bonds[1]"], num["c_bonds[2]"]
        total = [a + b for a, b in zip(intact, broken)]
        check(all(b >= a for a, b in zip(broken, broken[1:])),
              f"{case}: broken bonds never decrease ({broken[0]:.0f} -> {broken[-1]:.0f})")
        check(all(b <= a for a, b in zip(total, total[1:])),
              f"{case}: intact + broken never increases ({total[0]:.0f} -> {total[-1]:.0f})")
        if all(a == num["Atoms"][0] for a in num["Atoms"]):
            check(all(t == total[0] for t in total),
                  f"{case}: no particle left, so intact + broken stays constant ({total[0]:.0f})")
    steps = num["f_cfd[19]"]
    # thermo every `every` steps: one fluid step per row. When the fluid stage does not start
    # at a multiple of `every`, the rows (multiples of `every`) sit a few steps off the fluid
    # steps (counted from the stage's start): the first row after the setup's may come before
    # the first fluid step, and the last row (the run's end) after the last one.
    gaps = [b - a for a, b in zip(steps, steps[1:])]
    check(all(g == 1 for g in gaps[1:-1]) and all(g in (0, 1) for g in gaps[:1] + gaps[-1:])
          and steps[-1] - steps[0] >= len(steps) - 2,
          f"{case}: one fluid step per row ({steps[-1]:.0f} done)")
    sc, n = sign_changes(p[1:]), len(p) - 2
    check(sc <= SIGN_FRACTION * n,
          f"{case}: {sc} sign changes of p_inlet in {n} fluid-step pairs (<= {SIGN_FRACTION:.0%})")
    return num


def guar_bound(params, alpha):
    return p_frozen_radial(params["U"], alpha, 11.0, 0.41, params["rw"], params["hlx"])


def stiff(lmp):
    with tempfile.TemporaryDirectory() as tmp:
        proc, log = run(lmp, "stiff", tmp)
        cols, par = fluid_rows(log)
        if not par:
            return check(False, "stiff: hardcase param line")
        num = common("stiff", proc, cols, par, guar_bound(par, min(map(float, cols["f_cfd[7]"]))))
        if num:
            broken, intact = num["c_bonds[2]"], num["c_bonds[1]"]
            check(intact[0] > 900, f"stiff: bed bonded before injection ({intact[0]:.0f} bonds)")
            check(broken[-1] - broken[0] <= 0.01 * intact[0],
                  f"stiff: no fracture: {broken[-1] - broken[0]:.0f} of {intact[0]:.0f} bonds broken"
                  f" during injection (<= 1 %)")
            s3 = num["f_sylo[2]"][-1]
            check(abs(s3 / 1e6 - 1) < 0.05, f"stiff: side wall holds sigma3 = 1e6 Pa ({s3:.4g} Pa)")


def stiff_long(lmp):
    """The stiff case run 30000 DEM steps (20x its default) at the paper's coupling interval
    (every 10) and at every 2, with nearly undamped contacts (restitution 0.98, the damping
    ratio of about 0.006 that a fixed eta_n0 gave at 1000 MPa): the bed must come to rest and
    hold the same inlet pressure at both intervals. Contacts whose period is 2-4 coupling
    intervals are what a drag answering the contact forces one interval late pumps: without
    the drag's step response of fix cfd/coupling, every 10 rattled (particles at 3.3e-2 m/s,
    p_inlet swinging 57-703 Pa) while every 2 settled at 1202 Pa."""
    tails = {}
    for every, n_fluid in ((10, 3000), (2, 15000)):
        with tempfile.TemporaryDirectory() as tmp:
            proc, log = run(lmp, "stiff", tmp, ["-var", "every", str(every), "-var", "n_fluid", str(n_fluid),
                                                "-var", "restitution", "0.98"])
            cols, par = fluid_rows(log)
            if not par:
                return check(False, f"stiff_long every {every}: hardcase param line")
            alpha = min(map(float, cols["f_cfd[7]"]))
            # The first fluid steps push the fluid at rest to U: start-up inertia rho L U/(alpha T),
            # largest at the short interval.
            inertia = 1000.0 * par["hlx"] * par["U"] / (alpha * par["every"] * par["dt"])
            num = common(f"stiff_long every {every}", proc, cols, par, guar_bound(par, alpha) + inertia)
            if not num:
                return None
            n = len(num["f_cfd[1]"])
            tails[every] = {k: v[int(0.8 * n):] for k, v in num.items()}
    for every, t in tails.items():
        p, speed = t["f_cfd[1]"], t["c_spmax"]
        check(max(speed) < 1e-4, f"stiff_long every {every}: particles at rest over the last 20 % "
                                 f"(max speed {max(speed):.3g} m/s < 1e-4)")
        mean = sum(p) / len(p)
        check((max(p) - min(p)) < 0.01 * mean, f"stiff_long every {every}: steady inlet pressure "
                                               f"({min(p):.6g}..{max(p):.6g} Pa)")
    p10, p2 = (sum(tails[e]["f_cfd[1]"]) / len(tails[e]["f_cfd[1]"]) for e in (10, 2))
    check(abs(p10 / p2 - 1) < 0.05, f"stiff_long: inlet pressure at every 10 = every 2 within 5 % "
                                    f"({p10:.6g} vs {p2:.6g} Pa)")


def xanthan_rest(lmp, extra=(), mutation=False):
    name = "mutation (xanthan_rest, continuity lagged)" if mutation else "xanthan_rest"
    with tempfile.TemporaryDirectory() as tmp:
        proc, log = run(lmp, "xanthan_rest", tmp, extra)
        cols, par = fluid_rows(log)
        if not par:
            return check(False, f"{name}: hardcase param line")
        if mutation:
            # Only the counter is under test: the lagged run may blow past the other bounds.
            p = [float(v) for v in cols["f_cfd[1]"]]
            sc, n = sign_changes(p[1:]), len(p) - 2
            return check(sc > SIGN_FRACTION * n,
                         f"{name}: the sign-change counter flags the oscillation: {sc} changes in"
                         f" {n} pairs, max |p| {max(map(abs, p)):.3g} Pa")
        alpha = min(map(float, cols["f_cfd[7]"]))
        # The inlet pressure is read on the xhi face; the outlet p = 0 is at xlo.
        L = par["hlx"]
        bound = p_frozen_1d(par["U"], alpha, 4.78, 0.15, L)
        # The sudden start: the fluid column of length L (density 1000 kg/m^3) takes the
        # interstitial speed U/alpha within one fluid step dt_c, rho L U/(alpha dt_c) on top.
        inertia = 1000.0 * L * par["U"] / (alpha * par["every"] * par["dt"])
        num = common("xanthan_rest", proc, cols, par, bound + inertia)
        if num:
            p = num["f_cfd[1]"]
            check(0 < p[0] <= bound + inertia and 0 < p[1] <= bound + inertia,
                  f"xanthan_rest: first fluid steps positive and <= frozen bed {bound:.4g} + start-up"
                  f" inertia {inertia:.4g} Pa: {p[0]:.4g}, {p[1]:.4g} Pa")
            tail = p[len(p) // 2:]
            check(all(0.3 * bound < v < SAFETY * bound for v in tail),
                  f"xanthan_rest: second half p_inlet {min(tail):.4g}..{max(tail):.4g} Pa near the"
                  f" closed form {bound:.4g} Pa (0.3..{SAFETY}x)")


# xanthan_dt: one bed (prepared at the input's dt), its fluid stage at two DEM steps with the
# same coupling interval T, compared at equal fluid times. DT_PAIR holds (dt_fluid, every).
DT_PAIR = ((5e-6, 20), (2e-5, 5))     # T = 1e-4 s
DT_FLUID_STEPS = 20                   # 2 ms of fluid time
DT_TOLERANCE = 0.02                   # relative, second half (seen 0.29 %, 0.6 % before the servo
                                      # predicted its damping force; 13-47 % with the defect)


def xanthan_dt(lmp):
    """The xanthan bed from rest is converged in the DEM step at a fixed coupling interval:
    p_inlet at dt 2e-5 s equals dt 5e-6 s within DT_TOLERANCE over the second half of 2 ms.
    The bed is moving there (its side walls have not reached it yet and it compacts at up to
    0.2 m/s), so the servo walls' motion sets the pressure: with a wall speed limit per DEM
    step (vmax auto = 0.002 r/dt) and a servo that ignored its contacts' motion, dt 2e-5 gave
    13 % less at 1 ms and 47 % less at 2 ms; with `follow no` (the input sets yes) 7-15 % less."""
    runs = {}
    for dt, every in DT_PAIR:
        with tempfile.TemporaryDirectory() as tmp:
            proc, log = run(lmp, "xanthan_rest", tmp, ["-var", "dt_fluid", str(dt), "-var", "every", str(every),
                                                       "-var", "n_fluid", str(DT_FLUID_STEPS)])
            cols, par = fluid_rows(log)
            if not check(proc.returncode == 0 and bool(par), f"xanthan_dt {dt}: run and param line"):
                print("\n".join((proc.stdout + proc.stderr).splitlines()[-10:]))
                return
            check(abs(par["dt"] / dt - 1) < 1e-9 and abs(par["every"] * par["dt"] / 1e-4 - 1) < 1e-9,
                  f"xanthan_dt {dt}: fluid stage at dt {par['dt']:.3g} s, interval {par['every'] * par['dt']:.3g} s")
            runs[dt] = {int(float(k)): float(p) for k, p in zip(cols["f_cfd[19]"], cols["f_cfd[1]"])}
    (fine, _), (coarse, _) = DT_PAIR
    steps = [k for k in sorted(runs[fine]) if k in runs[coarse] and k > DT_FLUID_STEPS // 2]
    if not check(len(steps) >= DT_FLUID_STEPS // 2 - 1, f"xanthan_dt: {len(steps)} common fluid steps"):
        return
    dev = [(runs[coarse][k] / runs[fine][k] - 1, k) for k in steps]
    worst, at = max(dev, key=lambda d: abs(d[0]))
    check(abs(worst) <= DT_TOLERANCE,
          f"xanthan_dt: p_inlet at dt {coarse:g} s = dt {fine:g} s within {DT_TOLERANCE:.0%} over fluid steps "
          f"{steps[0]}..{steps[-1]} (worst {worst:+.2%} at step {at}: {runs[coarse][at]:.5g} vs {runs[fine][at]:.5g} Pa)")


def high_rate(lmp):
    with tempfile.TemporaryDirectory() as tmp:
        proc, log = run(lmp, "high_rate", tmp)
        cols, par = fluid_rows(log)
        if not par:
            return check(False, "high_rate: hardcase param line")
        num = common("high_rate", proc, cols, par, guar_bound(par, min(map(float, cols["f_cfd[7]"]))))
        if num:
            broken = num["c_bonds[2]"][-1]
            check(broken > 0, f"high_rate: bonds break at 10x the paper's rate ({broken:.0f} broken)")
            atoms = num["Atoms"]
            check(all(a == atoms[0] for a in atoms), f"high_rate: no particle lost ({atoms[-1]:.0f} atoms)")


def alpha_bounds(lmp):
    with tempfile.TemporaryDirectory() as tmp:
        proc, log = run(lmp, "alpha_bounds", tmp)
        cols, par = fluid_rows(log)
        if not par:
            return check(False, "alpha_bounds: hardcase param line")
        num = common("alpha_bounds", proc, cols, par, guar_bound(par, 0.36), alpha_min=0.36)
        if num:
            clips = num["f_cfd[8]"]
            check(min(clips) > 0, f"alpha_bounds: clipping reported at every fluid step"
                                  f" ({min(clips):.0f}..{max(clips):.0f} cells)")
            check(all(abs(a - 0.36) < 1e-12 for a in num["f_cfd[7]"]),
                  "alpha_bounds: min void fraction = alpha_min 0.36 while clipped")
            snaps = sorted((f for f in os.listdir(tmp) if f.startswith("fluid_") and f.endswith(".vti")),
                           key=lambda f: int(f[6:-4]))
            if check(len(snaps) > 1, f"alpha_bounds: {len(snaps)} fluid snapshots written"):
                alpha = vti_array(os.path.join(tmp, snaps[-1]), "alpha")
                empty = sum(1 for a in alpha if a == 1.0)
                check(empty >= 2 and max(alpha) == 1.0 and min(alpha) >= 0.36 - 1e-12,
                      f"alpha_bounds: {snaps[-1]}: {empty} of {len(alpha)} cells at alpha = 1 (the empty"
                      f" wellbore), range {min(alpha):.4f}..{max(alpha):.4f}")


def crossing(lmp):
    with tempfile.TemporaryDirectory() as tmp:
        proc, log = run(lmp, "crossing", tmp)
        cols, par = fluid_rows(log)
        if not par:
            return check(False, "crossing: hardcase param line")
        num = common("crossing", proc, cols, par, guar_bound(par, min(map(float, cols["f_cfd[7]"]))))
        if num:
            atoms = num["Atoms"]
            check(atoms[-1] == atoms[0] - 2,
                  f"crossing: both free particles left the box ({atoms[0]:.0f} -> {atoms[-1]:.0f} atoms)")
            left = next(i for i, a in enumerate(atoms) if a == atoms[-1])
            check(len(atoms) - left > 5, f"crossing: {len(atoms) - left} fluid steps after they left")


def crossing_mpi(lmp):
    """Particles leave the box on 2 ranks: the same checks, and the same fluid as on 1 rank
    to round-off (each rank sums its own particles into the replicated grid, doc Parallel)."""
    mpiexec = os.environ.get("MPIEXEC") or shutil.which("mpiexec")
    if not check(bool(mpiexec), "crossing_mpi: mpiexec found (MPIEXEC or PATH)"):
        return
    with tempfile.TemporaryDirectory() as tmp1, tempfile.TemporaryDirectory() as tmp2:
        _, log1 = run(lmp, "crossing", tmp1)
        proc, log2 = run(lmp, "crossing", tmp2, launcher=[mpiexec, "-np", "2"])
        cols1, _ = fluid_rows(log1)
        cols, par = fluid_rows(log2)
        if not check(bool(par) and bool(cols1), "crossing_mpi: both runs print their param line"):
            return
        num = common("crossing_mpi", proc, cols, par, guar_bound(par, min(map(float, cols["f_cfd[7]"]))))
        if num:
            check(num["Atoms"][-1] == float(cols1["Atoms"][-1]) == num["Atoms"][0] - 2,
                  f"crossing_mpi: both free particles left on 2 ranks ({num['Atoms'][-1]:.0f} atoms)")
            p1 = [float(v) for v in cols1["f_cfd[1]"]]
            dev = max(abs(a - b) / max(abs(b), 1.0) for a, b in zip(num["f_cfd[1]"], p1))
            check(len(p1) == len(num["f_cfd[1]"]) and dev < 1e-6,
                  f"crossing_mpi: p_inlet on 2 ranks = 1 rank at every fluid step (max rel. diff {dev:.2g})")


CASES = {"stiff": stiff, "xanthan_rest": xanthan_rest, "xanthan_dt": xanthan_dt, "high_rate": high_rate,
         "alpha_bounds": alpha_bounds, "crossing": crossing, "crossing_mpi": crossing_mpi,
         "mutation": lambda lmp: xanthan_rest(lmp, ["-var", "cont", "lagged", "-var", "n_fluid", "30"],
                                              mutation=True)}


# Run only when named (a ctest of its own: about a minute).
LONG_CASES = {"stiff_long": stiff_long}


# --coarse: every case at the coarser setting the accuracy study recommends (docs/accuracy.md):
# the DEM step 0.177 of the grains' Rayleigh step where that is coarser than the input's, and
# a coupling interval COARSE_INTERVAL_FACTOR times the input's, over the same fluid time
# (n_fluid divided by the factor). CASE_DEFAULTS: each case's input defaults (every, n_fluid,
# dt in s, E in Pa); the grains are the paper's 2 mm spheres of 2650 kg/m^3, nu 0.3.
COARSE_INTERVAL_FACTOR = 5
COARSE_DT_FRACTION = 0.177
CASE_DEFAULTS = {"stiff": (10, 150, 1e-6, 1e9), "xanthan_rest": (10, 60, 1e-5, 1e6),
                 "high_rate": (10, 100, 1e-5, 1e6), "alpha_bounds": (10, 60, 1e-5, 1e6),
                 "crossing": (10, 60, 1e-5, 1e6)}


def coarse_setting(every0, n0, dt0, E):
    """(dt, every, n_fluid) of the recommended setting for a case with these input defaults."""
    G = E / (2.0 * 1.3)
    dt_rayleigh = math.pi * 1e-3 * math.sqrt(2650.0 / G) / (0.1631 * 0.3 + 0.8766)
    dt = max(dt0, float(f"{COARSE_DT_FRACTION * dt_rayleigh:.2g}"))
    every = max(1, round(every0 * COARSE_INTERVAL_FACTOR * dt0 / dt))
    return dt, every, max(1, n0 // COARSE_INTERVAL_FACTOR)


class HardCases(unittest.TestCase):
    """One test per case: each case's checks print an ok/FAIL line; the test fails with every
    FAIL line of its case."""
    lmp, coarse, user_extra = None, False, []


def case_test(name):
    def test(self):
        if self.coarse:
            every0, n0, dt0, E = CASE_DEFAULTS[name]
            dt, every, n_fluid = coarse_setting(every0, n0, dt0, E)
            print(f"{name}: coarse setting dt {dt:g} s, every {every} ({COARSE_INTERVAL_FACTOR} x "
                  f"the input's coupling interval), {n_fluid} fluid steps (the same fluid time)")
            EXTRA[:] = self.user_extra + ["-var", "dt", f"{dt:g}", "-var", "every", str(every),
                                          "-var", "n_fluid", str(n_fluid)]
        else:
            EXTRA[:] = self.user_extra
        before = len(FAILURES)
        {**CASES, **LONG_CASES}[name](self.lmp)
        failed = FAILURES[before:]
        self.assertEqual(failed, [], f"{name}: {len(failed)} check(s) failed: " + "; ".join(failed))
    test.__name__ = f"test_{name}"
    return test


def main():
    if len(sys.argv) < 2 or sys.argv[1].startswith("-"):
        sys.exit(__doc__)
    lmp, args = os.path.abspath(sys.argv[1]), sys.argv[2:]
    coarse = "--coarse" in args
    args = [a for a in args if a != "--coarse"]
    if "-var" in args:
        EXTRA.extend(args[args.index("-var"):])
        args = args[:args.index("-var")]
    names = args or list(CASES)
    for name in names:
        if name not in CASES and name not in LONG_CASES:
            sys.exit(f"unknown case {name}; cases: {' '.join(list(CASES) + list(LONG_CASES))}")
        if coarse and name not in CASE_DEFAULTS:
            sys.exit(f"--coarse: no defaults known for case {name}")
    HardCases.lmp, HardCases.coarse, HardCases.user_extra = lmp, coarse, list(EXTRA)
    suite = unittest.TestSuite()
    for name in names:
        setattr(HardCases, f"test_{name}", case_test(name))
        suite.addTest(HardCases(f"test_{name}"))
    result = unittest.TextTestRunner(verbosity=2, stream=sys.stdout).run(suite)
    print(f"{len(FAILURES)} failure(s)")
    return 0 if result.wasSuccessful() else 1


if __name__ == "__main__":
    sys.exit(main())
