#!/usr/bin/python3
"""Scene tests: the reduced injection scene (guar) and the permeability scene run to the
end with finite, bounded state, and the analysis tools read their logs. Physics asserted
on every thermo row: the outlet flow equals the inlet flow (no particle leaves the box,
so the fluid volume is conserved); broken bonds never decrease and intact + broken stays
constant (no bond forms or heals during the injection, every bond lost is counted
broken); the permeability matches the Di Felice closed form; the injection pressure lies
in the band a finer fluid grid of the same scene gives.

Usage: test_scenes.py LMP_CFDDEM [injection|permeability]
Reduced sizes (scale 0.15, about 1000 particles, 15 x 7 fluid cells); each well under
a minute on 2 cores.
"""
import math
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.join(HERE, "..", "..")
sys.path.insert(0, os.path.join(ROOT, "tools", "analysis"))
import groups  # noqa: E402
import permeability  # noqa: E402
from scene_log import SceneLog  # noqa: E402

FAILURES = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        FAILURES.append(what)


def run(lmp, scene, tmp, extra, log_name="log.lammps"):
    inputdir = os.path.join(ROOT, "inputs", scene)
    cmd = [lmp, "-in", os.path.join(inputdir, "in." + scene), "-var", "inputdir", inputdir,
           "-var", "out", tmp, "-log", os.path.join(tmp, log_name)] + extra
    proc = subprocess.run(cmd, cwd=tmp, capture_output=True, text=True, timeout=600)
    check(proc.returncode == 0, f"{scene}: lmp_cfddem exit status 0 (got {proc.returncode})")
    if proc.returncode:
        print("\n".join((proc.stdout + proc.stderr).splitlines()[-15:]))
    return SceneLog(os.path.join(tmp, log_name))


def fluid_rows(log, cols):
    """Keep the rows with fluid columns (earlier thermo blocks, compaction, lack them)."""
    rows = [i for i, t in enumerate(log.columns["v_q_inlet"]) if not math.isnan(t)]
    # Step too: the log's times are counted in steps from the injection's start
    for c in list(cols) + [c for c in ("Step", "Time") if c in log.columns and c not in cols]:
        log.columns[c] = [log.columns[c][i] for i in rows]
    return len(rows)


def flows_balance(log, scene, rel=1e-6):
    """Outlet flow = inlet flow on every row (thermo prints 8 digits: 1e-6 relative)."""
    qi, qo = log.columns["v_q_inlet"], log.columns["v_q_outlet"]
    worst = max(abs(b - a) for a, b in zip(qi, qo)) / max(abs(a) for a in qi)
    check(worst <= rel, f"{scene}: outlet flow = inlet flow on every row (worst {worst:.2g}, "
                        f"{len(qi)} rows)")


def all_finite(log, names):
    return all(math.isfinite(v) for name in names for v in log.columns.get(name, [float("nan")]))


def injection(lmp):
    U, scale, sigma3 = 3e-3, 0.15, 1000.0
    with tempfile.TemporaryDirectory() as tmp:
        log = run(lmp, "injection", tmp,
                  ["-var", "scale", str(scale), "-var", "n_compact", "8000",
                   "-var", "U", str(U), "-var", "t_inject", "0.2", "-var", "fluid", "guar"])
        cols = ["v_p_inlet", "v_q_inlet", "v_q_outlet", "v_mu_max", "v_alpha_min",
                "v_bonds_intact", "v_bonds_broken"]
        check(all(c in log.columns for c in cols), "injection: thermo has the fluid and bond columns")
        if FAILURES:
            return
        # The sample comes to rest before bonding and again around the opened wellbore
        # (in.rest): a bed whose servo walls still move pumps fluid in or out of the cell.
        with open(log.path, errors="replace") as f:
            text = f.read()
        for stage in ("settle", "relax"):
            check(f"cfddem: rest {stage} after" in text and f"WARNING: {stage}: not at rest" not in text,
                  f"injection: the sample is at rest after the {stage} stage")
        nrows = fluid_rows(log, cols + ["Time"])
        check(nrows > 10, f"injection: {nrows} thermo rows of injection")
        check(all_finite(log, cols), "injection: every thermo value finite")
        Q = U * 0.05 * scale * 0.002
        q = log.columns["v_q_inlet"][1:]
        check(all(abs(v - Q) <= 1e-6 * Q for v in q), f"injection: inlet flow = U l b = {Q:.4g} m^3/s")
        flows_balance(log, "injection")
        p = log.columns["v_p_inlet"]
        check(max(abs(v) for v in p) < 1e3 * sigma3, "injection: |p_inlet| < 1000 sigma3")
        # Fluid pushed into a bed with p = 0 outlets: the mean inlet pressure is positive
        # (it is on a frozen bed); sign flips mean the coupling oscillates.
        negative = sum(1 for v in p[1:] if v < 0) / max(1, len(p) - 1)
        check(negative <= 0.05, f"injection: p_inlet >= 0 on 95 % of the rows ({100 * negative:.0f} % negative)")
        alpha = log.columns["v_alpha_min"]
        check(all(0 < a <= 1 for a in alpha), "injection: void fraction in (0, 1]")
        intact, broken = log.columns["v_bonds_intact"], log.columns["v_bonds_broken"]
        total = [a + b for a, b in zip(intact, broken)]
        check(total[0] > 0 and all(t == total[0] for t in total),
              f"injection: intact + broken bonds constant ({int(total[0])} -> {int(total[-1])}): "
              "none forms or heals during the injection, every one lost is counted broken")
        check(all(b >= a for a, b in zip(broken, broken[1:])),
              f"injection: broken bonds never decrease ({int(broken[0])} -> {int(broken[-1])})")
        check(broken[0] == 0 and total[0] == log.param("bonds_at_start"),
              f"injection: the broken count starts at 0 with the injection "
              f"({int(log.param('bonds_broken_opening'))} broken before it, while the wellbore "
              f"opened, reported apart)")
        r = groups.analyse(log)
        check(all(math.isfinite(r[k]) and r[k] > 0 for k in ("P_peak", "Pi2", "tau2")),
              "injection: groups.py gives finite positive P_peak (or maximum), Pi2, tau2")
        check((r["Pi1"] is not None) == r["peak_confirmed"]
              and (r["Pi1"] is None or (math.isfinite(r["Pi1"]) and r["Pi1"] > 0)),
              "injection: Pi1 finite and positive with a peak within the run, absent without")
        print(groups.report(r))
        check(os.path.exists(os.path.join(tmp, "bonded.restart")), "injection: bonded sample restart written")
        check(os.path.exists(os.path.join(tmp, "fluid.pvd")), "injection: fluid VTK series index written")
        if os.path.exists(os.path.join(tmp, "bonded.restart")):
            finer_grid_band(lmp, tmp, log, ["-var", "U", str(U), "-var", "scale", str(scale),
                                            "-var", "fluid", "guar"])


# The same bonded sample injected on a finer fluid grid (cells 4.5 mm instead of 6 mm) for
# 0.1 s. The inlet pressure is not grid-converged at this size (the wellbore mouth spans
# about one cell, and the pressure near a line source grows as the cells shrink); measured
# here, from t = 0.03 s on the 6 mm run gives 0.967..0.977 of the 4.5 mm run (2026-12-17, Tsuji
# damping; 0.85..0.88 with the earlier viscoelastic damping; and a 9 mm run
# 0.73..0.83). The band [0.75, 1.0] holds that with margin and fails when either run's
# pressure changes by a factor the grid cannot explain.
BAND = (0.75, 1.0)


def finer_grid_band(lmp, tmp, log, extra_inject):
    failures = len(FAILURES)
    fine = run(lmp, "injection", tmp, ["-var", "stage", "inject", "-var", "sample",
                                       os.path.join(tmp, "bonded.restart"), "-var", "t_inject", "0.1",
                                       "-var", "cell", "0.0045"] + extra_inject,
               log_name="log.fine")
    if len(FAILURES) > failures:
        return
    fluid_rows(fine, ["v_q_inlet", "v_q_outlet", "v_p_inlet", "Time"])
    flows_balance(fine, "injection, finer grid")
    coarse = dict(zip((round(t, 6) for t in log.time()), log.columns["v_p_inlet"]))
    ratios = [coarse[round(t, 6)] / p for t, p in zip(fine.time(), fine.columns["v_p_inlet"])
              if t >= 0.03 and round(t, 6) in coarse]
    check(len(ratios) > 20 and all(BAND[0] <= x <= BAND[1] for x in ratios),
          f"injection: p_inlet (6 mm cells) / p_inlet (4.5 mm cells) in {BAND} from t = 0.03 s "
          f"on ({min(ratios, default=float('nan')):.3f}..{max(ratios, default=float('nan')):.3f}, "
          f"{len(ratios)} rows)")


def difelice_permeability(alpha, d=0.002, mu=1e-3, rho=1000.0, U=1e-3):
    """k of a uniform frozen bed in model A with Di Felice drag (doc fix_cfd_coupling):
    alpha dp/dx = n_p beta u, u = U/alpha, n_p = (1 - alpha)/V_p, so k = mu alpha^2/(n_p beta)
    with beta = 0.5 C_d rho (pi d^2/4) |u| alpha^(2 - chi), Re = rho d alpha |u|/mu."""
    u = U / alpha
    re = rho * d * alpha * u / mu
    cd = (0.63 + 4.8 / math.sqrt(re)) ** 2
    chi = 3.7 - 0.65 * math.exp(-0.5 * (1.5 - math.log10(re)) ** 2)
    beta = 0.5 * cd * rho * math.pi * d * d / 4 * u * alpha ** (2 - chi)
    n_p = (1 - alpha) / (math.pi * d ** 3 / 6)
    return mu * alpha ** 2 / (n_p * beta)


def permeability_scene(lmp):
    with tempfile.TemporaryDirectory() as tmp:
        log = run(lmp, "permeability", tmp,
                  ["-var", "scale", "0.15", "-var", "n_compact", "8000", "-var", "n_settle", "2000",
                   "-var", "n_fluid", "50"])
        if FAILURES:
            return
        nrows = fluid_rows(log, ["v_q_inlet", "v_q_outlet", "v_p_inlet"])
        check(nrows > 5, f"permeability: {nrows} thermo rows of the fluid stage")
        flows_balance(log, "permeability")
        r = permeability.analyse(log)
        print(permeability.report(r))
        check(math.isfinite(r["k"]) and r["k"] > 0, "permeability: k finite and > 0")
        check(r["steady"], "permeability: inlet pressure steady over the last quarter")
        # 2 mm spheres at 3D solid fraction about 0.55: Kozeny-Carman gives ~1e-8 m^2 and the
        # paper ~2e-8; a factor 10 either way would mean a broken set-up, not a model choice.
        check(1e-9 < r["k"] < 2e-7, "permeability: k within a factor 10 of the paper's 2e-8 m^2")
        # The bed's mean void fraction in the closed form; the mapped alpha varies from cell
        # to cell (walls, packing), which the mean does not see: 10 % allowed.
        k_cf = difelice_permeability(1.0 - log.param("phi"))
        check(abs(r["k"] / k_cf - 1) < 0.1,
              f"permeability: k / Di Felice closed form at the mean alpha = {r['k'] / k_cf:.4f} (within 10 %)")


def main():
    lmp = sys.argv[1]
    which = sys.argv[2:] or ["injection", "permeability"]
    if "injection" in which:
        injection(lmp)
    if "permeability" in which:
        permeability_scene(lmp)
    print(f"{len(FAILURES)} failure(s)")
    return 1 if FAILURES else 0


if __name__ == "__main__":
    sys.exit(main())
