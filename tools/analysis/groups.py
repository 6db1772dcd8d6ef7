#!/usr/bin/python3
"""Peak pressure and the paper's dimensionless groups from an injection run.

Formulas (Kazidenov & Amanbek, eqs 11-13 and the tau2 equation):
  Pi1  = (P_peak / K) (k^(3/2) / Q)^n
  Pi2  = (sigma3 / K) (k^(3/2) / Q)^n
  tau2 = mu' v / (l E),  mu' = mu phi_i
with Q = U l b the volumetric injection rate (m^3/s); k the permeability (m^2) measured on
a sample prepared like the run's (the permeability scene at the same scale, sigma3 and E:
--k or --perm-log here, or the scene's -var k, log parameter k_measured); the paper's Table 2
value is printed beside it for comparison and never used for Pi1 or Pi2, which are not
given without a measured k; mu the power-law viscosity K gammadot^(n-1) at the solver's
shear rate averaged over the inlet cells at the time of the peak pressure; phi_i the mean
3D solid fraction of the sample before injection; v = U and l the inlet length.

The peak is reported honestly (peak_analysis): the start-up spike of the first fluid steps
(the pressure falling from its first row to a first minimum: the fluid's inertia against
the bed at rest) is reported apart and never taken as the peak, and the largest pressure
after it is the peak only once the run shows the pressure fall 5 % below it, with bonds
broken by the injection by then when the log counts bonds (a fall with every bond intact is
the bed's response to the fluid's start, not fracture); otherwise the report says "no peak
within the run" (or "no fracture peak"), gives the maximum as a lower bound and no group
built on P_peak (P_peak/sigma3, Pi1, 1/Pi1; Pi2 and tau2 do not use it). When the run shows
an earlier maximum that the pressure fell 5 % from with bonds broken, and then rose above
(a breakdown, a fall, a second rise), that first fracture peak is reported beside it
(first_fracture_peak); P_peak stays the largest pressure.

The run's regime comes from the run itself: "fracture" when the injection broke bonds
(column v_bonds_broken counted from the start of injection, the first injection row;
bonds broken earlier, while the wellbore opened, are reported apart from parameter
bonds_broken_opening), else "no fracture". The paper's criterion (fracture initiation
above 1/Pi1 = 0.06 and tau2 = 2e-7, abstract and section 3.5) is only reported beside it
and drawn on the map (plot_map.py); it never sets the label.

Usage: groups.py LOG [--k K_M2 | --perm-log PERM_LOG] [--mu MU]
Needs the thermo column v_p_inlet and the scene's 'cfddem: param' lines (K n U l b
sigma3 E phi_i). The inlet viscosity: see inlet_viscosity(), or --mu.
"""
import argparse
import math
import os
import sys

if not __package__:  # run as a script: the repository root on the path makes `tools` importable
    sys.path.insert(0, os.path.abspath(__file__).rsplit(os.sep + "tools" + os.sep, 1)[0])
from tools.analysis.scene_log import LogError, SceneLog  # noqa: E402

THRESHOLD_INV_PI1 = 0.06   # paper, abstract and section 3.5
THRESHOLD_TAU2 = 2e-7      # paper, abstract and section 3.5


def flow_rate(U, l, b):
    """Volumetric rate (m^3/s) through the inlet patch of length l (m) across gap b (m)."""
    return U * l * b


def pi_group(stress, K, n, k, Q):
    """(stress/K) (k^(3/2)/Q)^n: Pi1 with stress = P_peak, Pi2 with stress = sigma3."""
    if K <= 0 or n <= 0 or k <= 0 or Q <= 0:
        raise ValueError(f"pi_group needs K, n, k, Q > 0 (got K={K}, n={n}, k={k}, Q={Q})")
    return stress / K * (k ** 1.5 / Q) ** n


def powerlaw_viscosity(K, n, gamma_dot):
    """mu = K gammadot^(n-1) (Pa s); n = 1 gives the Newtonian mu = K."""
    if gamma_dot <= 0:
        raise ValueError(f"shear rate must be > 0 (got {gamma_dot})")
    return K * gamma_dot ** (n - 1.0)


def tau2(mu, phi_i, v, l, E):
    """Huang et al.'s dimensionless time mu phi_i v / (l E)."""
    return mu * phi_i * v / (l * E)


def paper_criterion(inv_pi1, tau2_value):
    """True when a point lies in the paper's fracture-initiation region: above both
    1/Pi1 = 0.06 and tau2 = 2e-7. For comparison with the run's own regime only."""
    return inv_pi1 > THRESHOLD_INV_PI1 and tau2_value > THRESHOLD_TAU2


def injection_bonds(log, rows):
    """(intact at the end, broken by the injection, broken before it) from thermo rows
    `rows` of the injection: broken by the injection = last minus first value of
    v_bonds_broken (the first injection row is its start); before it = parameter
    bonds_broken_opening if the log has it (else None). None, None, None without the
    bond columns."""
    if not log.has("v_bonds_broken") or not rows:
        return None, None, None
    broken = [log.columns["v_bonds_broken"][i] for i in rows]
    intact = log.columns["v_bonds_intact"][rows[-1]] if log.has("v_bonds_intact") else None
    return intact, broken[-1] - broken[0], log.params.get("bonds_broken_opening")


def run_regime(broken_by_injection):
    """The run's regime from the run: "fracture" when the injection broke any bond,
    "no fracture" when it broke none, None when the log has no bond counts."""
    if broken_by_injection is None:
        return None
    return "fracture" if broken_by_injection > 0 else "no fracture"


# A maximum counts as the peak once the pressure has fallen this far below it later in the
# run (fraction of the maximum).
PEAK_DROP = 0.05


def startup_rows(values):
    """Rows of the start-up transient: when the first finite values fall (the fluid's inertia
    against a bed at rest gives a spike at the first fluid steps, set by the coupling
    interval), the rows up to the first local minimum; none when the pressure starts by
    rising."""
    idx = [i for i, p in enumerate(values) if not math.isnan(p)]
    if len(idx) < 2 or values[idx[1]] >= values[idx[0]]:
        return []
    end = 1
    while end + 1 < len(idx) and values[idx[end + 1]] < values[idx[end]]:
        end += 1
    return idx[:end]


def peak_analysis(values, times, drop=PEAK_DROP):
    """The injection pressure's peak, honestly: a dict with
      value, time, row  the largest pressure after the start-up transient (startup_rows);
      confirmed         True when the pressure falls to (1 - drop) of it or below later in
                        the run (the peak is past), False when the maximum is at the end or
                        the pressure has not fallen that far since: no peak within the run,
                        and value is only a lower bound of the peak;
      t_confirmed       the time it had fallen that far (None if not);
      startup           (value, time) of the start-up spike when there is one, else None.
    NaN rows are ignored. Raises LogError without a finite value after the start-up."""
    skip = set(startup_rows(values))
    best = None
    for i, p in enumerate(values):
        if i in skip or math.isnan(p):
            continue
        if best is None or p > values[best]:
            best = i
    if best is None:
        raise LogError("no finite pressure value after the start-up transient")
    t_confirmed = None
    for i in range(best + 1, len(values)):
        if not math.isnan(values[i]) and values[i] <= (1.0 - drop) * values[best]:
            t_confirmed = times[i]
            break
    startup = None
    if skip:
        first = min(skip)
        startup = (values[first], times[first])
    return {"value": values[best], "time": times[best], "row": best,
            "confirmed": t_confirmed is not None, "t_confirmed": t_confirmed, "startup": startup}


def first_break_time(log, rows, times):
    """Time of the first row of `rows` where v_bonds_broken exceeds its value at the
    injection's start (the first bond the injection broke), None if none broke or the log
    has no bond counts."""
    if not log.has("v_bonds_broken") or not rows:
        return None
    broken = log.columns["v_bonds_broken"]
    start = broken[rows[0]]
    for i in rows:
        if broken[i] > start:
            return times[i]
    return None


def inlet_viscosity(log, row, t_peak, K, n, U=None, k=None, phi_i=None):
    """mu averaged over the inlet cells at the peak (thermo row `row`, time t_peak), from the
    first source available: thermo column v_mu_inlet; v_gdot_inlet through the power law;
    the fluid snapshot nearest t_peak (parameters vtk, y_in_lo, y_in_hi: the .pvd index
    relative to the log's folder and the inlet patch on xhi); K for a Newtonian fluid; else
    the Christopher-Middleman in-situ shear rate 0.78 U/sqrt(k (1 - phi_i)), an estimate
    (the scenes print the same). Returns (mu, description of the source)."""
    if log.has("v_mu_inlet"):
        return log.columns["v_mu_inlet"][row], "v_mu_inlet"
    if log.has("v_gdot_inlet"):
        return powerlaw_viscosity(K, n, log.columns["v_gdot_inlet"][row]), "K gdot^(n-1), v_gdot_inlet"
    pvd = log.params.get("vtk")
    if isinstance(pvd, str):
        pvd = os.path.join(os.path.dirname(os.path.abspath(log.path)), pvd)
        if os.path.exists(pvd):
            from tools.analysis.fluid_vtk import ImageData, inlet_mean, nearest_snapshot
            t_snap, vti = nearest_snapshot(pvd, t_peak)
            mu = inlet_mean(ImageData(vti), "mu", log.param("y_in_lo"), log.param("y_in_hi"))
            return mu, f"inlet cells of {os.path.basename(vti)} at t = {t_snap:.4g} s"
    if n == 1.0:
        return K, "Newtonian"
    if U is not None and k is not None and phi_i is not None:
        gdot = 0.78 * U / math.sqrt(k * (1.0 - phi_i))
        return powerlaw_viscosity(K, n, gdot), f"estimate at the CM shear rate {gdot:.4g} 1/s"
    raise LogError(f"{log.path}: no inlet viscosity (v_mu_inlet, v_gdot_inlet, vtk); pass --mu")


def first_fracture_peak(values, times, broken=None, drop=PEAK_DROP):
    """The first maximum the run shows the pressure fall from (breakdown): scanning from the
    end of the start-up transient, the running maximum at the first row where the pressure is
    (1 - drop) of it or below, with bonds broken by the injection by that row when `broken`
    (the v_bonds_broken values, same rows) is given; a fall with every bond intact is passed
    over and the running maximum kept. A dict of value, time, t_confirmed, or None when the
    run shows no such fall. It differs from peak_analysis's peak when the pressure later rose
    above it (a breakdown, a fall, then a rise to a higher level, e.g. as the bed compacts)."""
    skip = set(startup_rows(values))
    best = None
    start = None
    for i, p in enumerate(values):
        if i in skip or math.isnan(p):
            continue
        if broken is not None and start is None and not math.isnan(broken[i]):
            start = broken[i]
        if best is None or p > values[best]:
            best = i
            continue
        if p <= (1.0 - drop) * values[best]:
            if broken is None or (start is not None and broken[i] > start):
                return {"value": values[best], "time": times[best], "t_confirmed": times[i]}
    return None


def fracture_peak(log, p=None, times=None):
    """peak_analysis of the run's inlet pressure, with the fracture rule: when the log counts
    bonds, the fall after the maximum must come with bonds broken by the injection by the time
    the pressure is 5 % below it; a fall with every bond intact is the bed's response to the
    fluid's start, not fracture (e.g. the overshoot of a stiff bed in its first milliseconds),
    and gives no peak. Adds the key without_breakage (True when that rule withdrew the peak)."""
    p = log.column("v_p_inlet") if p is None else p
    times = log.time() if times is None else times
    pk = dict(peak_analysis(p, times), without_breakage=False)
    rows = [i for i, v in enumerate(p) if not math.isnan(v)]
    if pk["confirmed"] and log.has("v_bonds_broken") and rows:
        broken = log.columns["v_bonds_broken"]
        by_then = [broken[i] for i in rows if times[i] <= pk["t_confirmed"] + 1e-12]
        if by_then and by_then[-1] <= broken[rows[0]]:
            pk.update(confirmed=False, t_confirmed=None, without_breakage=True)
    return pk


def analyse(log, k=None, mu=None):
    """Dict of the run's headline numbers and groups."""
    p = log.column("v_p_inlet")
    times = log.time()
    pk = fracture_peak(log, p, times)
    p_peak, t_peak, row = pk["value"], pk["time"], pk["row"]
    K, n = log.param("K"), log.param("n")
    U, l, b = log.param("U"), log.param("l"), log.param("b")
    sigma3, E, phi_i = log.param("sigma3"), log.param("E"), log.param("phi_i")
    # the permeability measured on the sample: given here, or passed to the scene (-var k);
    # the paper's Table 2 value only for comparison and the inlet viscosity's last-resort
    # estimate, never for Pi1 or Pi2
    if k is None and isinstance(log.params.get("k_measured"), float):
        k = log.params["k_measured"]
    from tools.analysis.permeability import paper_value
    k_scene = paper_value(log.param("E"), log.param("sigma3"))
    Q = flow_rate(U, l, b)
    mu_source = "--mu"
    if mu is None:
        mu, mu_source = inlet_viscosity(log, row, t_peak, K, n, U,
                                        k if k is not None else k_scene, phi_i)
        if k is None and mu_source.startswith("estimate"):
            mu_source += " with the paper's Table 2 k"
    result = {
        "P_peak": p_peak, "t_peak": t_peak, "sigma3": sigma3, "ratio": p_peak / sigma3,
        "K": K, "n": n, "k": k, "k_scene": k_scene, "Q": Q, "U": U, "l": l, "E": E,
        "phi_i": phi_i, "mu": mu, "mu_source": mu_source,
        "Pi1": pi_group(p_peak, K, n, k, Q) if k is not None else None,
        "Pi2": pi_group(sigma3, K, n, k, Q) if k is not None else None,
        "tau2": tau2(mu, phi_i, U, l, E),
    }
    # the injection's rows: those with an inlet pressure (earlier blocks have no such column)
    rows = [i for i, v in enumerate(p) if not math.isnan(v)]
    result["peak_without_breakage"] = pk["without_breakage"]
    result["peak_confirmed"] = pk["confirmed"]
    result["t_confirmed"] = pk["t_confirmed"]
    result["startup"] = pk["startup"]
    if pk["confirmed"] and k is not None:
        result["inv_Pi1"] = 1.0 / result["Pi1"] if result["Pi1"] > 0 else float("inf")
        result["paper_criterion_fracture"] = paper_criterion(result["inv_Pi1"], result["tau2"])
    elif pk["confirmed"]:
        result["inv_Pi1"] = None      # no measured k: no Pi1
        result["paper_criterion_fracture"] = None
    else:
        # no peak within the run: the maximum is only a lower bound of P_peak, so the groups
        # built on P_peak are not given (Pi2 and tau2 do not use it)
        result["P_max"] = p_peak
        result["ratio"] = result["Pi1"] = result["inv_Pi1"] = None
        result["paper_criterion_fracture"] = None
    intact, broken, opening = injection_bonds(log, rows)
    if intact is not None:
        result["bonds_intact"] = intact
    if broken is not None:
        result["bonds_broken"] = broken
    if opening is not None:
        result["bonds_broken_opening"] = opening
    result["regime"] = run_regime(broken)
    first = first_fracture_peak(p, times, log.columns.get("v_bonds_broken"))
    # reported apart only when it is not the peak above (the pressure rose above it later)
    result["first_peak"] = first if first and abs(first["time"] - t_peak) > 1e-12 else None
    result["t_first_break"] = first_break_time(log, rows, times)
    return result


def report(r):
    if r.get("peak_confirmed", True):
        head = (f"peak injection pressure P_peak = {r['P_peak']:.6g} Pa at t = {r['t_peak']:.6g} s"
                + (f" (past: {100 * PEAK_DROP:g} % below it by t = {r['t_confirmed']:.6g} s)"
                   if r.get("t_confirmed") is not None else ""))
    elif r.get("peak_without_breakage"):
        head = (f"no fracture peak within the run: the pressure is highest at t = "
                f"{r['t_peak']:.6g} s ({r['P_peak']:.6g} Pa) and fell {100 * PEAK_DROP:g} % below "
                "it with no bond broken by the injection (the bed's response to the fluid's "
                "start, not fracture); no P_peak-based groups (P_peak/sigma3, Pi1, 1/Pi1)")
    else:
        head = (f"no peak within the run: the pressure is highest at t = {r['t_peak']:.6g} s "
                f"({r['P_peak']:.6g} Pa, a lower bound of the peak) and has not fallen "
                f"{100 * PEAK_DROP:g} % below it since; no P_peak-based groups (P_peak/sigma3, "
                "Pi1, 1/Pi1)")
    lines = [head]
    fp = r.get("first_peak")
    if fp:
        lines.append(f"first fracture peak (breakdown) {fp['value']:.6g} Pa at t = {fp['time']:.6g} s: "
                     f"{100 * PEAK_DROP:g} % below it by t = {fp['t_confirmed']:.6g} s with bonds "
                     f"broken, then the pressure rose above it (to {r['P_peak']:.6g} Pa at t = "
                     f"{r['t_peak']:.6g} s)")
    if r.get("startup"):
        t0 = r["startup"][1] if abs(r["startup"][1]) > 1e-12 else 0.0    # round-off of t - t0
        lines.append(f"start-up spike {r['startup'][0]:.6g} Pa at t = {t0:.6g} s "
                     "(the fluid's inertia against the bed at rest; not a peak)")
    if "bonds_broken" in r:
        tb = r.get("t_first_break")
        lines.append("first bond broken by the injection: "
                     + (f"t = {tb:.6g} s" if tb is not None else "none"))
    lines += [
        (f"P_peak/sigma3 = {r['ratio']:.4g} (sigma3 = {r['sigma3']:.6g} Pa)" if r["ratio"] is not None
         else f"P_peak/sigma3: - (no peak; sigma3 = {r['sigma3']:.6g} Pa)"),
        f"Q = {r['Q']:.6g} m^3/s, "
        + (f"k = {r['k']:.6g} m^2 (measured on the sample)" if r["k"] is not None
           else "k: not measured on this sample")
        + (f", the paper's Table 2 k = {r['k_scene']:.6g} m^2 for comparison"
           if r.get("k_scene") is not None else "")
        + f", K = {r['K']:.6g} Pa s^n, n = {r['n']:.4g}",
        f"mu at inlet = {r['mu']:.6g} Pa s ({r['mu_source']}), phi_i = {r['phi_i']:.4g}",
        (f"Pi1 = {r['Pi1']:.6g}  1/Pi1 = {r['inv_Pi1']:.6g}  Pi2 = {r['Pi2']:.6g}"
         if r["Pi1"] is not None and r.get("inv_Pi1") is not None
         else f"Pi1: -  1/Pi1: - (no peak)  Pi2 = {r['Pi2']:.6g}" if r["Pi2"] is not None
         else "Pi1, 1/Pi1, Pi2: - (they need k measured on this sample: --k or --perm-log with "
              "a run of inputs/permeability/in.permeability at the same scale, sigma3 and E)")
        + f"  tau2 = {r['tau2']:.6g}",
    ]
    if r.get("regime"):
        lines.append(f"regime (from the run): {r['regime']}, {int(r['bonds_broken'])} bonds broken "
                     "by the injection (counted from its start)")
    else:
        lines.append("regime (from the run): unknown (no bond counts in the log)")
    if "bonds_broken" in r:
        opening = r.get("bonds_broken_opening")
        lines.append(f"bonds intact {int(r.get('bonds_intact', 0))}, broken by the injection "
                     f"{int(r['bonds_broken'])}, broken before it while the wellbore opened "
                     + (f"{int(opening)}" if opening is not None else "not reported"))
    side = r["paper_criterion_fracture"]
    lines.append(f"paper's criterion (fracture above 1/Pi1 = {THRESHOLD_INV_PI1} and tau2 = "
                 f"{THRESHOLD_TAU2:g}), for comparison only: "
                 + (("- (no 1/Pi1 without a peak)" if r["k"] is not None
                     else "- (no 1/Pi1 without a measured k)") if side is None
                    else "fracture" if side else "no fracture"))
    return "\n".join("groups: " + s for s in lines)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("log", nargs="+", help="log.lammps of an injection run, then the logs of "
                    "its continuations from restart files (-var continue yes), in order")
    ap.add_argument("--k", type=float, help="permeability (m^2) measured on the run's sample; without it "
                    "(or --perm-log) Pi1 and Pi2 are not given")
    ap.add_argument("--perm-log", help="log.lammps of a permeability run to take k from")
    ap.add_argument("--mu", type=float, help="inlet viscosity (Pa s) instead of the log's")
    args = ap.parse_args(argv)
    try:
        k = args.k
        if args.perm_log:
            from tools.analysis.permeability import analyse as perm_analyse
            k = perm_analyse(SceneLog(args.perm_log))["k"]
        print(report(analyse(SceneLog(*args.log), k=k, mu=args.mu)))
    except (LogError, ValueError, OSError) as e:
        print(f"groups: error: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
