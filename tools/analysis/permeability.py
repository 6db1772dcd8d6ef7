#!/usr/bin/python3
"""Darcy permeability from a permeability run (paper eq. 12): k = Q mu L / (A dp).

Q: inlet volumetric flow (column v_q_inlet, else U A), mu: fluid viscosity (Pa s),
L: length of the sample from inlet to outlet (m), A: inlet cross-section (m^2),
dp: mean inlet pressure (column v_p_inlet) minus the outlet's p = 0, taken at the last
thermo row; the run is called steady when p changed by less than --steady-tol
(relative) over the last quarter of the rows. Parameters come from the log's
'cfddem: param' lines (mu L A U sigma3 E).

Usage: permeability.py LOG [--steady-tol 0.01]
Prints k next to the paper's Table 2 value for the run's E and sigma3 when listed.
"""
import argparse
import math
import os
import sys

if not __package__:  # run as a script: the repository root on the path makes `tools` importable
    sys.path.insert(0, os.path.abspath(__file__).rsplit(os.sep + "tools" + os.sep, 1)[0])
from tools.analysis.scene_log import LogError, SceneLog  # noqa: E402

# Paper Table 2: permeability (m^2) by (E in Pa, sigma3 in Pa).
PAPER_TABLE2 = {
    (1e6, 500.0): 2.41e-8, (1e6, 750.0): 2.30e-8, (1e6, 1000.0): 2.23e-8,
    (1e6, 1250.0): 2.16e-8, (1e6, 1500.0): 2.08e-8, (1e7, 1e4): 2.43e-8,
    (1e9, 1e6): 1.75e-8,
}


def darcy_permeability(Q, mu, L, A, dp):
    """k = Q mu L / (A dp) in m^2."""
    if dp <= 0:
        raise ValueError(f"pressure drop must be > 0 (got {dp} Pa)")
    if A <= 0 or L <= 0 or mu <= 0:
        raise ValueError(f"need A, L, mu > 0 (got A={A}, L={L}, mu={mu})")
    return Q * mu * L / (A * dp)


def paper_value(E, sigma3):
    return PAPER_TABLE2.get((float(E), float(sigma3)))


def analyse(log, steady_tol=0.01):
    p = [v for v in log.column("v_p_inlet") if not math.isnan(v)]
    if not p:
        raise LogError(f"{log.path}: no finite v_p_inlet value")
    mu, L, A = log.param("mu"), log.param("L"), log.param("A")
    if log.has("v_q_inlet"):
        Q, q_source = log.columns["v_q_inlet"][-1], "v_q_inlet"
    else:
        Q, q_source = log.param("U") * A, "U A"
    dp = p[-1]
    tail = p[-max(2, len(p) // 4):]
    drift = (max(tail) - min(tail)) / abs(dp) if dp else float("inf")
    r = {"k": darcy_permeability(Q, mu, L, A, dp), "Q": Q, "q_source": q_source,
         "mu": mu, "L": L, "A": A, "dp": dp, "drift": drift, "steady": drift < steady_tol}
    E, sigma3 = log.params.get("E"), log.params.get("sigma3")
    r["paper_k"] = paper_value(E, sigma3) if E is not None and sigma3 is not None else None
    r["E"], r["sigma3"] = E, sigma3
    return r


def report(r):
    lines = [f"dp = {r['dp']:.6g} Pa, Q = {r['Q']:.6g} m^3/s ({r['q_source']}), "
             f"mu = {r['mu']:.4g} Pa s, L = {r['L']:.6g} m, A = {r['A']:.6g} m^2",
             f"k = Q mu L/(A dp) = {r['k']:.6g} m^2"
             + ("" if r["steady"] else f"  (NOT steady: p drifted {100 * r['drift']:.3g} % over the last quarter)")]
    if r["paper_k"] is not None:
        lines.append(f"paper Table 2 (E = {r['E']:.4g} Pa, sigma3 = {r['sigma3']:.6g} Pa): "
                     f"k = {r['paper_k']:.4g} m^2, ours/paper = {r['k'] / r['paper_k']:.4g}")
    return "\n".join("permeability: " + s for s in lines)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("log")
    ap.add_argument("--steady-tol", type=float, default=0.01)
    args = ap.parse_args(argv)
    try:
        print(report(analyse(SceneLog(args.log), args.steady_tol)))
    except (LogError, ValueError, OSError) as e:
        print(f"permeability: error: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
