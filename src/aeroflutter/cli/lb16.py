"""``aeroflutter lb ...``: model B (pitch/plunge, 16-state Leishman-Beddoes) commands.

Eigenvalues are printed in units of the nondimensional time S = V t / b (1/S), sorted by
decreasing real part.
"""
from __future__ import annotations

import math
import sys

from ..models.lb16.forced import MAX_CYCLES
from ..models.lb16.layout import X15
from ..models.lb16.model import LB16
from ..models.lb16.parameters import LBOptions, LBParameters
from . import output
from .args import UsageError, number, pairs, within_budget
from .sweep import executor_arguments
from .lb16_output import lb_header, lb_title




def _options(args) -> LBOptions:
    return LBOptions.from_strings(pairs(args.option, "--option"))


#: work budgets (lifted by --no-budget): rows of a Hopf-curve table, theta0 rows of
#: flutter-vs-theta0, and the span of one integration [S] (a free response at the reference
#: case takes about 1.4 s per 1e4 S)
TABLE_BUDGET = 1000
ROW_BUDGET = 200
S_BUDGET = 1e5

#: LBParameters.from_spec arguments that have flags of their own
_FLAGGED = ("theta0_deg", "mach", "omega_bar", "mu", "u_star", "u_xi")


def _sets(args) -> dict:
    """The --set values; a name that has its own flag (--mu, --mach, ...) is refused."""
    sets = {k: number(v, k) for k, v in pairs(args.set, "--set").items()}
    for k in sets:
        if k in _FLAGGED:
            flag = "--" + k.replace("_", "-")
            raise UsageError(f"`--set {k}` repeats `{flag}`: give the value once, with `{flag}`")
    return sets


def _model(args) -> LB16:
    sets = _sets(args)
    params = LBParameters.from_spec(args.theta0_deg, args.mach, args.omega_bar, args.mu,
                                    u_star=args.u_star, u_xi=args.u_xi, **sets)
    return LB16(params, _options(args))


def _print_json(obj, args, model=None) -> None:
    """``obj`` after the shared header (:func:`lb16_output.lb_header`)."""
    output.print_json(lb_header(args, model), obj)


def _csv(args, rows, model=None, columns=None, **extra) -> None:
    """``--csv``: ``rows`` after the shared header (:func:`output.write_csv`)."""
    if getattr(args, "csv", None):
        path = output.write_csv(args.csv, lb_header(args, model, **extra), rows, columns)
        print(f"table written to {path}", file=sys.stderr if args.json else sys.stdout)


def _u_star_source(args):
    if args.u_star is not None:
        return "given (--u-star)"
    if args.u_xi is not None:
        return f"U* = omega_bar U_xi with U_xi = {args.u_xi:g} (--u-xi)"
    return ("U* = omega_bar U_xi with U_xi = 3.8 M/0.3: the calibration of spec item 16 "
            "(plunge frequency held fixed)")


def _find(model, args):
    bracket = tuple(args.bracket_deg) if args.bracket_deg else None
    try:
        return model.find_fixed_point(bracket, branch=args.branch)
    except ValueError as exc:  # name the flags, not the Python arguments
        text = str(exc).replace("`branch`", "`--branch`").replace("`bracket_deg`",
                                                                  "`--bracket-deg`")
        raise UsageError(text) from None


def _fixed_point_dict(model, fp, stab, args):
    other = {"full": stab.critical_full_other_branch,
             "simplified": stab.critical_simplified_other_branch}
    return {"model": "lb16", "parameters": model.params.as_dict(),
            "U_star_source": _u_star_source(args),
            "options": model.options.describe(), "state": [float(v) for v in fp.state],
            "theta_deg": fp.theta_deg, "region": fp.region,
            "x9_minus_CN1": fp.x9_minus_CN1, "x13_minus_alpha1": fp.x13_minus_alpha1,
            "roots_theta_deg": list(fp.roots_theta_deg), "residual": fp.residual,
            "status": fp.status, "message": fp.message,
            "C_N1": model.C_N1, "alpha_1": model.alpha_1,
            "eigenvalues": {"full": stab.eigenvalues_full,         # [re, im] pairs (jsonout)
                            "simplified": stab.eigenvalues_simplified},
            "critical_other_x_hat_branch": other,
            "stability": {"status": stab.status, "message": stab.message,
                          "verdict": {k: stab.verdict(k) for k in ("full", "simplified")},
                          "rounding_bound": {"full": stab.rounding_full,
                                             "simplified": stab.rounding_simplified}},
            "eigenvalue_units": "1/S (S = V t / b)"}


def _fixed_point_row(fp, stab) -> dict:
    """The CSV row of a fixed point: theta, region, residual, the critical eigenvalue and
    verdict of each system, then the state by name."""
    from ..models.lb16.layout import STATE
    row = {"theta_deg": fp.theta_deg, "region": fp.region, "residual": fp.residual,
           "x9_minus_CN1": fp.x9_minus_CN1, "x13_minus_alpha1": fp.x13_minus_alpha1}
    for name, crit in (("full", stab.critical_full), ("simplified", stab.critical_simplified)):
        row.update({f"critical_re_{name}": crit.real, f"critical_im_{name}": crit.imag,
                    f"verdict_{name}": stab.verdict(name)})
    row.update({n: float(fp.state[i]) for n, i in STATE.items()})
    row.update({"stability_status": stab.status, "status": fp.status})
    return row


def cmd_fixed_point(args):
    model = _model(args)
    fp = _find(model, args)
    if fp.status in ("no-root", "not-converged"):
        return _no_root(fp, args)
    stab = model.stability(fp)
    code = 0 if stab.status == "ok" else 1
    _csv(args, [_fixed_point_row(fp, stab)], model)
    if args.json:
        _print_json(_fixed_point_dict(model, fp, stab, args), args, model)
        return code
    p = model.params
    print(f"model B (lb16): theta0 = {p.theta0_deg:g} deg, M = {p.M:g}, omega_bar = "
          f"{p.omega_bar:g}, mu = {p.mu:g}, U* = {p.U_star:.6g} ({_u_star_source(args)})")
    print(f"fixed point: {fp.message} [{fp.status}]")
    print(f"  roots of eq. (22) in {fp.bracket_deg[0]:g}..{fp.bracket_deg[1]:g} deg: "
          + ", ".join(f"{r:.10g}" for r in fp.roots_theta_deg))
    print(f"  x9 - C_N1 = {fp.x9_minus_CN1:+.6e}, x13 - alpha_1 = {fp.x13_minus_alpha1:+.6e} "
          f"rad, xi = {fp.state[X15]:+.6e}")
    for name, lam in (("full", stab.eigenvalues_full),
                      ("simplified", stab.eigenvalues_simplified)):
        crit = stab.critical_full if name == "full" else stab.critical_simplified
        verdict = stab.verdict(name)
        print(f"  {name:<10} critical {crit.real:+.8e} {crit.imag:+.8e}i 1/S ({verdict})")
        print("             leading: " + ", ".join(f"{z.real:+.5f}{z.imag:+.5f}i"
                                                   for z in lam[:4]))
        other = (stab.critical_full_other_branch if name == "full"
                 else stab.critical_simplified_other_branch)
        if other is not None:
            print(f"             other x_hat branch at the tie: critical {other.real:+.8e} "
                  f"{other.imag:+.8e}i 1/S")
    if stab.status != "ok":
        print(f"stability [{stab.status}]: {stab.message}")
    return code


def _no_root(fp, args):
    """No usable fixed point (no root of eq. 22, or a residual above tolerance): its
    status and message, exit 1."""
    _csv(args, [{"bracket_deg": list(fp.bracket_deg), "message": fp.message,
                 "residual": fp.residual if fp.status != "no-root" else None,
                 "status": fp.status}])
    if args.json:
        _print_json({"model": "lb16", "status": fp.status, "message": fp.message,
                     "bracket_deg": list(fp.bracket_deg),
                     "residual": fp.residual if fp.status != "no-root" else None}, args)
    else:
        print(f"fixed point: {fp.message} [{fp.status}]")
    return 1


def cmd_simulate(args):
    model = _model(args)
    fp = _find(model, args)
    if fp.status in ("no-root", "not-converged"):
        return _no_root(fp, args)
    if args.points < 2:
        raise UsageError(f"`--points` must be >= 2, got {args.points}")
    if args.s_end is not None:
        within_budget(args, "--s-end", args.s_end, S_BUDGET, "S of integration")
    systems = ("full", "simplified") if args.system == "both" else (args.system,)
    trajs = [model.simulate(fp, system=s, S_end=args.s_end, amplitude=args.amplitude,
                            switches=args.switches, n_out=args.points) for s in systems]
    if getattr(args, "csv", None):
        from ..models.lb16.layout import STATE
        _csv(args, [{"system": t.system, "S": float(S),
                     **{n: float(x[i]) for n, i in STATE.items()}, "status": t.status}
                    for t in trajs for S, x in zip(t.S, t.x)], model,
             responses=[{"system": t.system, "switches": t.switches,
                         "growth_rate": t.growth_rate, "message": t.message} for t in trajs])
    if args.json:
        out = _fixed_point_dict(model, fp, model.stability(fp), args)
        out["responses"] = [{"system": t.system, "switches": t.switches, "S": t.S.tolist(),
                             "x": t.x.tolist(), "growth_rate": t.growth_rate,
                             "max_real_eigenvalue": t.max_real_eigenvalue,
                             "status": t.status, "message": t.message} for t in trajs]
        _print_json(out, args, model)
    else:
        print(f"fixed point: {fp.message}")
        for t in trajs:
            rate = ("" if t.growth_rate is None
                    else f"; growth rate {t.growth_rate:+.6e} 1/S")  # else: in the message
            print(f"  {t.system:<10} switches {t.switches}, S = 0..{t.S[-1]:.4g}: "
                  f"{t.message}{rate}, max Re(lambda) "
                  f"{t.max_real_eigenvalue:+.6e} 1/S")
    if args.plot:
        from ..models.lb16.figures import plot_lb_response
        path = args.plot
        plot_lb_response(trajs, fp, args.plot)
        print(f"state-history figure written to {path}",
              file=sys.stderr if args.json else sys.stdout)
    return 0 if all(t.status == 0 for t in trajs) else 1


def cmd_forced(args):
    for k in args.k:
        if not (math.isfinite(k) and k > 0):
            raise UsageError(f"`--k` must be > 0 (reduced frequency), got {k}")
        within_budget(args, "--k", MAX_CYCLES * 2 * math.pi / k, S_BUDGET,
                      f"S of integration ({MAX_CYCLES} cycles of 2 pi/k, the cycle budget)")
    from ..models.lb16.forced import forced_sweep
    options = _options(args)
    progress = None if args.json else (lambda line: print(line, file=sys.stderr))
    cases = forced_sweep(args.theta_deg, args.k, mach=args.mach, options=options,
                         progress=progress)
    _csv(args, [c.to_dict() for c in cases], mach=args.mach)
    if args.json:
        _print_json({"model": "lb16", "mach": args.mach, "options": options.describe(),
                     "cases": [c.to_dict() for c in cases]}, args)
    else:
        print(f"forced plunge xi = sin(kS), M = {args.mach:g} (eq. 21, fractions; lag of "
              "the simplified system in S)")
        print(f"  {'theta [deg]':>11}{'k':>8}{'Delta C_L':>12}{'Delta C_M':>12}{'lag_S':>10}"
              f"{'cycles':>8}  status")
        for c in cases:
            print(f"  {c.theta_deg:>11g}{c.k:>8g}{c.delta_CL:>12.5f}{c.delta_CM:>12.5f}"
                  f"{c.lag_S_CL:>10.4f}{c.cycles:>8d}  {c.status}")
    if args.plot:
        from ..models.lb16.figures_forced import plot_forced
        path = args.plot
        plot_forced(cases, args.plot)
        print(f"figure written to {path}", file=sys.stderr if args.json else sys.stdout)
    return 0 if all(c.status == "converged" for c in cases) else 1


def _pitch_csv(args, response, errors):
    """One row per phase sample: phase_deg, alpha_deg, then C_N, C_C, C_L, C_D, C_M of each
    system (suffix _full/_simplified when both are reported), after the shared header with
    the motion and the eq. (21) errors against the data."""
    from ..models.lb16.prescribed import COEFFICIENTS

    systems = response.systems
    suffix = (lambda s: f"_{s}") if len(systems) > 1 else (lambda s: "")  # noqa: E731
    rows = []
    for j in range(response.S.size):
        row = {"phase_deg": float(response.phase_deg[j]),
               "alpha_deg": math.degrees(response.theta[j])}
        row.update({n.replace("_", "") + suffix(s): float(response.coefficient(s, n)[j])
                    for s in systems for n in COEFFICIENTS})
        rows.append(row)
    head = lb_header(args, mach=args.mach, alpha_mean_deg=args.alpha_mean_deg,
                     amplitude_deg=args.amplitude_deg, k=args.k, pitch_axis=response.axis,
                     time_constants=response.time_constants, cycle_status=response.message,
                     errors=errors)
    return output.write_csv(args.csv, head, rows)


def cmd_pitch_oscillation(args):
    from ..models.lb16.measured import eq21_errors, read_frame
    from ..models.lb16.prescribed import SinusoidalPitch, prescribed_motion, static_curves

    options = _options(args)
    motion = SinusoidalPitch(args.alpha_mean_deg, args.amplitude_deg, args.k)
    frame = None
    if args.data:
        frame = read_frame(args.data)
        frame.check_conditions(args.mach, args.k, args.alpha_mean_deg, args.amplitude_deg)
    systems = ("full", "simplified") if args.system == "both" else (args.system,)
    r = prescribed_motion(motion, args.mach, options, systems=systems, axis=args.pitch_axis,
                          time_constants=args.time_constants, max_cycles=args.max_cycles)
    errors = {}
    for system in systems:
        e = (eq21_errors(frame, r.phase_deg, r.coefficients[system]) if frame is not None
             else {"delta_CN": None, "delta_CM": None, "delta_CL": None, "delta_CD": None})
        errors[system] = e
    out = sys.stderr if args.json else sys.stdout
    if args.json:
        objs = {}
        for system in systems:
            obj = r.to_dict(system)
            obj["errors"] = errors[system]
            obj["options"] = options.describe()
            obj["data"] = None if frame is None else {**frame.describe(),
                                                      "files": [str(p) for p in args.data]}
            objs[system] = obj
        _print_json(objs if len(systems) > 1 else objs[systems[0]], args)
    else:
        print(f"pitch oscillation alpha = {args.alpha_mean_deg:g} + {args.amplitude_deg:g} "
              f"sin({args.k:g} S) deg, M = {args.mach:g}, pitch axis a_h = {r.axis:g}, "
              f"time constants {r.time_constants}: {r.message}")
        for system in systems:
            c = r.coefficients[system]
            line = (f"  {system:>10}: C_N {c['C_N'].min():.4f}..{c['C_N'].max():.4f}, "
                    f"C_M {c['C_M'].min():.4f}..{c['C_M'].max():.4f}")
            if frame is not None:
                e = errors[system]
                line += "; eq. (21) vs data: " + ", ".join(
                    f"{k[6:]} {100 * v:.1f} %" for k, v in e.items() if v is not None)
            print(line)
    if args.csv:
        print(f"cycle written to {_pitch_csv(args, r, errors)}", file=out)
    if args.plot:
        from ..models.lb16.figures_prescribed import plot_loops

        lo = args.alpha_mean_deg - args.amplitude_deg - 2.0
        hi = args.alpha_mean_deg + args.amplitude_deg + 2.0
        grid = [lo + (hi - lo) * i / 120 for i in range(121)]
        static = {"alpha_deg": grid, **static_curves(grid, args.mach, options,
                                                     time_constants=args.time_constants)}
        curves = [(f"model, {s} system", r, s) for s in systems]
        path = args.plot
        plot_loops(curves, args.plot, frame=frame, static=static,
                   title=rf"$\alpha = {args.alpha_mean_deg:g} + {args.amplitude_deg:g}"
                         rf"\sin({args.k:g}S)^\circ$, $M = {args.mach:g}$")
        print(f"figure written to {path}", file=out)
    return 0 if r.converged else 1


def _hopf_model(args, mu):
    """LB16 at the Hopf commands' (theta0, M, omega_bar); U* mode from --u-star/--u-xi."""
    sets = _sets(args)
    params = LBParameters.from_spec(args.theta0_deg, args.mach, args.omega_bar, mu,
                                    u_star=args.u_star, u_xi=args.u_xi, **sets)
    return LB16(params, _options(args)), ("fixed" if args.u_star is not None else "tied")


def _hopf_mu_range(args):
    lo, hi = args.mu_range
    for v in (lo, hi):
        if not math.isfinite(v):
            raise UsageError(f"`--mu-range` must be finite, got {lo} {hi}")
    if lo <= 0:
        raise UsageError(f"`--mu-range` must have LO > 0 (mu is a mass ratio), got LO = {lo}")
    if not lo < hi:
        raise UsageError(f"`--mu-range` is empty or reversed: {lo} {hi}; need LO < HI")
    return lo, hi


def _systems(args):
    return ("full", "simplified") if args.system == "both" else (args.system,)


def _fmt(v, spec=".10g"):
    return "-" if v is None else format(v, spec)


def cmd_hopf(args):
    from ..models.lb16.hopf import find_hopf_points
    lo, hi = _hopf_mu_range(args)
    model, u_mode = _hopf_model(args, lo)
    out = {"full": None, "simplified": None, "delta_mu": None, "rel_delta_mu": None}
    searches = {}
    for system in _systems(args):
        res = find_hopf_points(model, system, (lo, hi), u_star=u_mode, fast=args.fast)
        searches[system] = res
        fl = res.flutter
        events = []
        for ev in res.events:
            d = ev.to_dict()
            d["flutter"] = ev is fl
            events.append(d)
        out[system] = {"mu": None if fl is None else fl.mu,
                       "omega": None if fl is None else fl.omega,
                       "region": None if fl is None else fl.region,
                       "first_lyapunov": None if fl is None else fl.l1,
                       "status": res.status, "events": events,
                       "stable_at_end": res.stable_at_end, "message": res.message}
    f, s = searches.get("full"), searches.get("simplified")
    if f is not None and s is not None and f.mu is not None and s.mu is not None:
        out["delta_mu"] = abs(f.mu - s.mu)
        out["rel_delta_mu"] = out["delta_mu"] / f.mu
    _csv(args, [{"system": system, **ev.to_dict(), "flutter": ev is res.flutter}
                for system, res in searches.items() for ev in res.events], model,
         mu_range=[lo, hi], delta_mu=out["delta_mu"], rel_delta_mu=out["rel_delta_mu"],
         searches={k: {"status": r.status, "message": r.message}
                   for k, r in searches.items()})
    if args.json:
        _print_json(out, args, model)
    else:
        p = model.params
        print(f"model B (lb16) Hopf search in mu = {lo:g}..{hi:g}: theta0 = "
              f"{p.theta0_deg:g} deg, M = {p.M:g}, omega_bar = {p.omega_bar:g} "
              f"({_u_star_source(args)})")
        for system, res in searches.items():
            print(f"{res.message} [{res.status}]")
            print(f"  {'kind':<9}{'mu':>18}{'omega [1/S]':>14}{'region':>8}  "
                  f"{'direction':<14}{'l1':>12}  detail")
            for ev in res.events:
                detail = ev.boundary or (ev.criticality or "")
                mark = " <- flutter boundary" if ev is res.flutter else ""
                print(f"  {ev.kind:<9}{ev.mu:>18.11g}{_fmt(ev.omega, '.6g'):>14}"
                      f"{ev.region:>4}->{ev.region_above:<2}  {ev.direction:<14}"
                      f"{_fmt(ev.l1, '.4g'):>12}  {detail}{mark}")
            if any(ev.kind == "hopf" for ev in res.events):
                print("  l1: first Lyapunov coefficient of the frozen-branch system (x_hat "
                      "tie, spec item 11)")
        if out["delta_mu"] is not None:
            print(f"eq. (23): Delta mu = {out['delta_mu']:.10g}, delta mu = "
                  f"{out['rel_delta_mu']:.6g}")
    bad = [r for r in searches.values() if r.status in ("not-converged", "budget-exhausted")]
    return 1 if bad else 0


_CSV_COLUMNS = ("omega_bar", "mu_f", "mu_s", "delta_mu", "rel_delta_mu", "x9_f", "x13_f",
                "region_f", "l1_f", "kind_f", "source_f", "status_f", "x9_s", "x13_s",
                "region_s", "l1_s", "kind_s", "source_s", "status_s")


def cmd_hopf_curve(args):
    from ..models.lb16.curves import hopf_curve
    lo, hi = _hopf_mu_range(args)
    w_lo, w_hi = args.omega_bar_range
    if not (math.isfinite(w_lo) and math.isfinite(w_hi)) or w_lo <= 0:
        raise UsageError(f"`--omega-bar-range` must be finite with LO > 0, got {w_lo} {w_hi}")
    if not w_lo < w_hi:
        raise UsageError(f"`--omega-bar-range` is empty or reversed: {w_lo} {w_hi}; need "
                         f"LO < HI")
    if not (math.isfinite(args.step) and args.step > 0):
        raise UsageError(f"`--step` must be > 0, got {args.step}")
    within_budget(args, "--step", (w_hi - w_lo) / args.step, TABLE_BUDGET,
                  "table rows (omega_bar range / step)")
    args.omega_bar = w_lo
    model, u_mode = _hopf_model(args, lo)
    system = args.system
    res = hopf_curve(model, system, (w_lo, w_hi), step=args.step, mu_range=(lo, hi),
                     fill=not args.no_fill, u_star=u_mode, fast=args.fast)
    rows = [r.to_dict() for r in res.table]
    if args.json:
        _print_json({"model": "lb16", "parameters": model.params.as_dict(),
                     "U_star_source": _u_star_source(args),
                     "options": model.options.describe(), "mu_range": [lo, hi],
                     "omega_bar_range": [w_lo, w_hi], "status": res.status,
                     "message": res.message, "rows": rows,
                     "curves": {k: [seg.to_dict() for seg in segs]
                                for k, segs in res.curves.items()}}, args, model)
    else:
        p = model.params
        print(f"model B (lb16) Hopf curves: theta0 = {p.theta0_deg:g} deg, M = {p.M:g}, "
              f"omega_bar = {w_lo:g}..{w_hi:g} ({_u_star_source(args)})")
        for name, segs in res.curves.items():
            for k, c in enumerate(segs):
                print(f"{name} segment {k + 1}: {c.status}: {c.message}")
                for ev in c.events:
                    print(f"  {ev.kind}: {ev.message}")
        print("  (l1: first Lyapunov coefficient of the frozen-branch system, x_hat tie; "
              "> 0 subcritical)")
        print(f"  {'omega_bar':>9}{'mu_f':>16}{'mu_s':>16}{'Delta mu':>13}{'delta mu':>11}"
              f"{'x9_f':>9}{'x13_f[deg]':>11}{'reg_f':>6}{'x9_s':>9}{'x13_s[deg]':>11}"
              f"{'reg_s':>6}{'l1_f':>9}{'l1_s':>9}")
        for r in res.table:
            f, s = r.full, r.simplified

            def cell(smp, attr, spec, scale=None):
                v = None if smp is None else getattr(smp, attr)
                if v is None:
                    return "-"
                return format(v if scale is None else v * scale, spec)

            note = "".join(f" [{tag}: {smp.kind or smp.status}, {smp.source}]"
                           for tag, smp in (("f", f), ("s", s))
                           if smp is not None and (smp.source != "curve"
                                                   or smp.status != "converged"))
            print(f"  {r.omega_bar:>9.4g}{cell(f, 'mu', '.10g'):>16}"
                  f"{cell(s, 'mu', '.10g'):>16}{_fmt(r.delta_mu, '.6g'):>13}"
                  f"{_fmt(r.rel_delta_mu, '.4g'):>11}{cell(f, 'x9', '.4f'):>9}"
                  f"{cell(f, 'x13', '.4f', math.degrees(1.0)):>11}{cell(f, 'region', 'd'):>6}"
                  f"{cell(s, 'x9', '.4f'):>9}{cell(s, 'x13', '.4f', math.degrees(1.0)):>11}"
                  f"{cell(s, 'region', 'd'):>6}{cell(f, 'l1', '.3g'):>9}"
                  f"{cell(s, 'l1', '.3g'):>9}{note}")
    _csv(args, [{k: r[k] for k in _CSV_COLUMNS} for r in rows], model,
         columns=list(_CSV_COLUMNS), mu_range=[lo, hi], omega_bar_range=[w_lo, w_hi],
         curves_status=res.status, curves_message=res.message)
    if args.plot:
        import numpy as np
        from ..models.lb16.figures_hopf import plot_hopf_curves
        omega_bars = np.linspace(w_lo, w_hi, 81)
        if u_mode == "tied":
            # exact boundaries mu_b(omega_bar): eq. (22) is affine in mu (models.lb16.regions)
            from ..models.lb16.regions import boundaries_omega_mu
            sets = {k: number(v, k) for k, v in pairs(args.set, "--set").items()}
            regions = boundaries_omega_mu(args.theta0_deg, args.mach, omega_bars,
                                          options=model.options, u_xi=args.u_xi,
                                          mu_range=(lo, hi), **sets)
        else:
            # a fixed U*: the fixed-point region on a grid, its zero contours drawn
            from ..models.lb16.regions import region_map
            regions = region_map(model, omega_bars[::4], np.geomspace(lo, hi, 60),
                                 u_star=u_mode)
        p = model.params
        path = args.plot
        plot_hopf_curves(res, args.plot, regions=regions, alpha_1=model.alpha_1,
                         C_N1=model.C_N1,
                         title=f"model B Hopf curves: theta0 = {p.theta0_deg:g} deg, "
                               f"M = {p.M:g} ({lb_title(args, model)})")
        print(f"figure written to {path}", file=sys.stderr if args.json else sys.stdout)
    return 0 if res.status == "ok" else 1


# ---------------------------------------------------------------------------------------------
# Section 5 studies (Figs. 11, 12, 19-20; readings)
# ---------------------------------------------------------------------------------------------
def _check_range(flag, rng, positive=True):
    lo, hi = rng
    if not (math.isfinite(lo) and math.isfinite(hi)):
        raise UsageError(f"`{flag}` must be finite, got {lo} {hi}")
    if positive and lo <= 0:
        raise UsageError(f"`{flag}` must have LO > 0, got LO = {lo}")
    if not lo < hi:
        raise UsageError(f"`{flag}` is empty or reversed: {lo} {hi}; need LO < HI")
    return float(lo), float(hi)


def _on_executor(args, fn):
    """``fn(executor)`` on the executor of ``--workers``/``--scheduler`` (the sweep engine);
    None after a one-line error (a lost scheduler, a stopped study: exit 1)."""
    from ..sweeps.calls import StudyError
    from .sweep import run_with_executor
    box = []

    def run(executor):
        try:
            box.append(fn(executor))
        except StudyError as exc:
            print(f"aeroflutter: error: {exc}", file=sys.stderr)
        return 0
    run_with_executor(args, run)
    return box[0] if box else None


def _figure_note(_figure, args):
    """One line naming the written figure (``--plot``; the plot function returns the
    Figure)."""
    print(f"figure written to {args.plot}", file=sys.stderr if args.json else sys.stdout)


def _region_rows(res) -> list:
    """One CSV row per boundary point (name, x, y, consistent); an abscissa where the
    boundary is absent is a row with y empty and status ``absent``."""
    rows = []
    for b in res.to_dict()["boundaries"]:
        rows += [{"boundary": b["name"], "x": x, "y": y, "consistent": c}
                 for x, y, c in zip(b["x"], b["y"], b["consistent"])]
        rows += [{"boundary": b["name"], "x": x, "y": None, "status": "absent"}
                 for x in b["missing"]]
    return rows


def cmd_region_map(args):
    from ..models.lb16.studies import region_study
    for flag, value in (("--points", args.points), ("--grid", args.grid)):
        if not 2 <= value <= 2000:
            raise UsageError(f"`{flag}` must be between 2 and 2000, got {value}")
    if args.plane == "omega_bar-mu":
        for flag in ("theta0_deg", "mach"):
            if getattr(args, flag) is None:
                raise UsageError(f"`--plane omega_bar-mu` needs `--{flag.replace('_', '-')}`")
        w = _check_range("--omega-bar-range", args.omega_bar_range)
        m = _check_range("--mu-range", args.mu_range)
        res = _on_executor(args, lambda ex: region_study(
            "omega_bar-mu", theta0_deg=args.theta0_deg, mach=args.mach, omega_bar_range=w,
            mu_range=m, n=args.points, grid=args.grid, options=_options(args), executor=ex))
    else:
        for flag in ("omega_bar", "mu"):
            if getattr(args, flag) is None:
                raise UsageError(f"`--plane theta0-mach` needs `--{flag.replace('_', '-')}`")
        t = _check_range("--theta0-range", args.theta0_range, positive=False)
        M = _check_range("--mach-range", args.mach_range)
        if not (0.3 <= M[0] and M[1] <= 0.8):
            raise UsageError(f"`--mach-range` must lie in 0.3..0.8 (Table 1), got {M[0]} {M[1]}")
        res = _on_executor(args, lambda ex: region_study(
            "theta0-mach", omega_bar=args.omega_bar, mu=args.mu, theta0_range=t,
            mach_range=M, n=args.points, grid=args.grid, options=_options(args), executor=ex))
    if res is None:
        return 1
    _csv(args, _region_rows(res), plane=res.plane, fixed=res.fixed)
    if args.json:
        _print_json({"model": "lb16", **res.to_dict()}, args)
    else:
        print(f"model B region boundaries in the {res.plane} plane at "
              + ", ".join(f"{k} = {v:g}" for k, v in res.fixed.items()))
        for b in res.boundaries:
            print(f"  {b.name}: " + (", ".join(f"({x:.4g}, {y:.5g})" for x, y in zip(b.x, b.y))
                                     or "not in the range")
                  + (f"; absent at {len(b.missing)} abscissae" if b.missing else ""))
    if args.plot:
        from ..models.lb16.figures_regions import plot_region_boundaries
        path = args.plot
        plot_region_boundaries(res.boundaries, args.plot, grid=(res.grid_x, res.grid_y,
                                                               res.regions),
                               title=f"model B regions ({res.plane}), " + ", ".join(
                                   f"{k} = {v:g}" for k, v in res.fixed.items()))
        _figure_note(path, args)
    return 0


def _without_events(row: dict) -> dict:
    """A Fig. 12 row for the CSV: each system's flutter value, not its list of events."""
    return {k: ({kk: vv for kk, vv in v.items() if kk != "events"} if isinstance(v, dict)
                else v) for k, v in row.items()}


def cmd_flutter_vs_theta0(args):
    from ..models.lb16.studies import flutter_vs_theta0
    t_lo, t_hi = _check_range("--theta0-range", args.theta0_range, positive=False)
    w = _check_range("--omega-bar-range", args.omega_bar_range)
    if not (math.isfinite(args.step) and args.step > 0):
        raise UsageError(f"`--step` must be > 0, got {args.step}")
    if not (math.isfinite(args.mu) and args.mu > 0):
        raise UsageError(f"`--mu` must be > 0, got {args.mu}")
    within_budget(args, "--step", (t_hi - t_lo) / args.step, ROW_BUDGET,
                  "theta0 rows (theta0 range / step), each an omega_bar search")
    n = int(math.floor((t_hi - t_lo) / args.step + 1e-9))
    thetas = [round(t_lo + i * args.step, 10) for i in range(n + 1)]
    rows = _on_executor(args, lambda ex: flutter_vs_theta0(
        args.mach, args.mu, thetas, args.system, w, options=_options(args), executor=ex))
    if rows is None:
        return 1
    mu_note = (f"mu = {args.mu:g}; the default is 100 because the paper does not give mu "
               "for Fig. 12 (100 is the out-of-plane value of Fig. 11(a))")
    route = ("detection along omega_bar (fixed point tracked, switches frozen), Newton on "
             "the augmented Hopf system with free `omega_bar` (locate_hopf)")
    _csv(args, [_without_events(r.to_dict()) for r in rows], mach=args.mach, mu=args.mu,
         mu_note=mu_note, route=route)
    if args.json:
        _print_json({"model": "lb16", "mach": args.mach, "mu": args.mu, "mu_note": mu_note,
                     "route": route, "omega_bar_range": list(w),
                     "rows": [r.to_dict() for r in rows]}, args)
    else:
        print(f"model B flutter omega_bar vs theta0: M = {args.mach:g}, mu = {args.mu:g} "
              f"({mu_note}); {route}")
        print(f"  {'theta0':>7}{'omega_bar_f':>14}{'reg':>5}{'omega_bar_s':>14}{'reg':>5}  note")
        for r in rows:
            cells, notes = [], []
            for tag, s in (("f", r.full), ("s", r.simplified)):
                if s is None or s.flutter is None:
                    cells += ["-", "-"]
                    if s is not None:
                        notes.append(f"{tag}: {s.status}")
                else:
                    cells += [f"{s.omega_bar:.8f}", str(s.flutter.region)]
                    if s.flutter.kind != "hopf":
                        notes.append(f"{tag}: {s.flutter.kind}")
            print(f"  {r.theta0_deg:>7g}{cells[0]:>14}{cells[1]:>5}{cells[2]:>14}"
                  f"{cells[3]:>5}  {'; '.join(notes)}")
    if args.plot:
        from ..models.lb16.figures_studies import plot_flutter_vs_theta0
        _figure_note(plot_flutter_vs_theta0(rows, args.plot,
                                            title=f"M = {args.mach:g}, mu = {args.mu:g}"), args)
    # no flutter crossing is a result; a failed location is not (exit 1, rows say which)
    return 1 if any(s is not None and s.status in _FAILED for r in rows
                    for s in (r.full, r.simplified)) else 0


def cmd_mach_family(args):
    from ..models.lb16.studies import mach_family
    w = _check_range("--omega-bar-range", args.omega_bar_range)
    m = _check_range("--mu-range", args.mu_range)
    if not (math.isfinite(args.step) and args.step > 0):
        raise UsageError(f"`--step` must be > 0, got {args.step}")
    for M in args.machs:
        if not (0.3 <= M <= 0.8):
            raise UsageError(f"`--machs` must lie in 0.3..0.8 (Table 1), got {M}")
    within_budget(args, "--step", len(args.machs) * (w[1] - w[0]) / args.step, TABLE_BUDGET,
                  "table rows (machs x omega_bar range / step)")
    fam = _on_executor(args, lambda ex: mach_family(
        args.theta0_deg, args.machs, w, step=args.step, mu_range=m, options=_options(args),
        executor=ex))
    if fam is None:
        return 1
    _csv(args, [{"mach": M, **{k: r.to_dict()[k] for k in _CSV_COLUMNS}}
                for M, res in fam.items() for r in res.table],
         columns=["mach"] + list(_CSV_COLUMNS), theta0_deg=args.theta0_deg,
         families={f"{M:g}": {"status": res.status, "message": res.message}
                   for M, res in fam.items()})
    if args.json:
        _print_json({"model": "lb16", "theta0_deg": args.theta0_deg,
                     "omega_bar_range": list(w), "mu_range": list(m),
                     "families": [{"mach": M, "status": res.status, "message": res.message,
                                   "rows": [r.to_dict() for r in res.table]}
                                  for M, res in fam.items()]}, args)
    else:
        for M, res in fam.items():
            print(f"M = {M:g} (theta0 = {args.theta0_deg:g} deg): {res.status}")
            print(f"  {'omega_bar':>9}{'mu_f':>14}{'mu_s':>14}{'Delta mu':>12}{'delta mu':>10}"
                  f"{'reg_f':>6}{'reg_s':>6}")
            for r in res.table:
                f, s = r.full, r.simplified
                print(f"  {r.omega_bar:>9.4g}{_fmt(f.mu if f else None, '.8g'):>14}"
                      f"{_fmt(s.mu if s else None, '.8g'):>14}{_fmt(r.delta_mu, '.5g'):>12}"
                      f"{_fmt(r.rel_delta_mu, '.4g'):>10}"
                      f"{_fmt(f.region if f else None, 'd'):>6}"
                      f"{_fmt(s.region if s else None, 'd'):>6}")
    if args.plot:
        from ..models.lb16.figures_studies import plot_mach_family
        _figure_note(plot_mach_family(fam, args.plot,
                                      title=f"theta0 = {args.theta0_deg:g} deg"), args)
    return 0 if all(r.status == "ok" for r in fam.values()) else 1


def cmd_sensitivity(args):
    from ..models.lb16.studies import NOT_VARIED, sensitivity
    m = _check_range("--mu-range", args.mu_range)
    rows = _on_executor(args, lambda ex: sensitivity(args.theta0_deg, args.mach,
                                                     args.omega_bar, mu_range=m, executor=ex))
    if rows is None:
        return 1
    _csv(args, [{**r.to_dict(), "status": f"full {r.status_f}, simplified {r.status_s}"}
                for r in rows], not_varied=NOT_VARIED)
    if args.json:
        _print_json({"model": "lb16", "theta0_deg": args.theta0_deg, "mach": args.mach,
                     "omega_bar": args.omega_bar, "mu_range": list(m),
                     "rows": [r.to_dict() for r in rows], "not_varied": NOT_VARIED}, args)
    else:
        print(f"model B Hopf mu under single-reading changes: theta0 = {args.theta0_deg:g} "
              f"deg, M = {args.mach:g}, omega_bar = {args.omega_bar:g} (sorted by |d mu_f|)")
        print(f"  {'reading':<30}{'mu_f':>12}{'mu_s':>12}{'d mu_f':>11}{'d mu_s':>11}"
              f"{'delta mu':>10}{'reg':>5}  note")
        for r in rows:
            name = "defaults" if r.option is None else f"{r.option}={r.value}"
            print(f"  {name:<30}{_fmt(r.mu_f, '.6f'):>12}{_fmt(r.mu_s, '.6f'):>12}"
                  f"{_fmt(r.d_mu_f, '+.4f'):>11}{_fmt(r.d_mu_s, '+.4f'):>11}"
                  f"{_fmt(r.rel_delta_mu, '.4f'):>10}{_fmt(r.region_f, 'd'):>5}  {r.note}")
        for k, v in NOT_VARIED.items():
            print(f"  not varied: {k}: {v}")
    return 1 if any(st in _FAILED for r in rows for st in (r.status_f, r.status_s)) else 0


def cmd_uncertainty(args):
    from ..models.lb16.uncertainty import read_distributions, uncertainty_study
    if args.samples < 1:
        raise UsageError(f"`--samples` must be >= 1, got {args.samples}")
    if args.distributions is not None and args.spread is not None:
        raise UsageError("give either `--spread` or `--distributions`, not both")
    spread = 0.05 if args.spread is None else args.spread
    if not (math.isfinite(spread) and 0 <= spread < 1):
        raise UsageError(f"`--spread` must be a relative standard deviation in [0, 1), got "
                         f"{spread}")
    m = _check_range("--mu-range", args.mu_range)
    dists = (read_distributions(args.distributions, args.mach)
             if args.distributions is not None else None)
    study = _on_executor(args, lambda ex: uncertainty_study(
        args.theta0_deg, args.mach, args.omega_bar, args.samples, spread=spread,
        seed=args.seed, distributions=dists, system=args.system, mu_range=m,
        options=_options(args), executor=ex, out=args.csv, progress=not args.json))
    if study is None:
        return 1
    if args.json:
        _print_json(study.to_dict(), args)
    else:
        c = study.case
        print(f"model B flutter-boundary uncertainty: theta0 = {c['theta0_deg']:g} deg, M = "
              f"{c['mach']:g}, omega_bar = {c['omega_bar']:g}; {c['samples']} samples "
              f"(seed {study.seed}), " + ("constants from " + str(args.distributions)
                                          if dists else f"every Table 1 constant normal with "
                                          f"relative sd {spread:g}"))
        print(f"  {'':<10}{'n':>6}{'q05':>12}{'median':>12}{'q95':>12}{'sd':>12}")
        for q, s in study.summary.items():
            print(f"  {q:<10}{s['n']:>6}{_fmt(s['q05'], '.6g'):>12}"
                  f"{_fmt(s['median'], '.6g'):>12}{_fmt(s['q95'], '.6g'):>12}"
                  f"{_fmt(s['sd'], '.4g'):>12}")
        print(f"  failures: {study.failures['count']}"
              + "".join(f", {n} {st}" for st, n in study.failures["by_status"].items()))
        print("  Spearman rank correlation with mu_f / mu_s / delta_mu (largest |rho| on "
              "mu_f first):")
        order = sorted(study.rank_correlations.items(),
                       key=lambda kv: -abs(kv[1]["mu_f"] or 0.0))
        for name, r in order:
            print(f"    {name:<14}" + "".join(f"{_fmt(r[q], '+.3f'):>9}"
                                             for q in ("mu_f", "mu_s", "delta_mu")))
    if args.csv:
        print(f"samples written to {args.csv}", file=sys.stderr if args.json else sys.stdout)
    if args.plot:
        from ..models.lb16.figures_uncertainty import plot_uncertainty
        _figure_note(plot_uncertainty(study, args.plot,
                                      title=f"theta0 = {args.theta0_deg:g} deg, M = "
                                            f"{args.mach:g}, omega_bar = {args.omega_bar:g}"),
                     args)
    # failures are counted in the output; no sample with a boundary at all is a failure
    return 0 if study.summary["mu_f" if args.system != "simplified" else "mu_s"]["n"] else 1


#: search statuses that mean a computation failed (exit 1), as opposed to "no crossing"
_FAILED = ("not-converged", "budget-exhausted")


def cmd_lco(args):
    """LCO branches along mu: with ``--switches live`` shooting with the switch crossings as
    events, continued by pseudo-arclength from the settled motion of free responses; with
    ``--switches frozen`` collocation from every frozen-branch Hopf point and free response
    (``System.lco``). Every reported orbit passed its residual and time-integration checks;
    exit 1 when no orbit is confirmed."""
    from ..models.lb16.lco import lco_branch, lco_frozen
    lo, hi = _hopf_mu_range(args)
    if not 1 <= args.starts <= 50:
        raise UsageError(f"`--starts` must be between 1 and 50, got {args.starts}")
    if args.switches == "frozen" and (args.step is not None or args.max_steps is not None):
        raise UsageError("`--step` and `--max-steps` set the live (shooting) continuation; "
                         "the frozen route (collocation) chooses its own steps")
    step = 0.05 if args.step is None else args.step
    max_steps = 60 if args.max_steps is None else args.max_steps
    if not (math.isfinite(step) and step > 0):
        raise UsageError(f"`--step` must be > 0, got {step}")
    if not 1 <= max_steps <= 1000:
        raise UsageError(f"`--max-steps` must be between 1 and 1000, got {max_steps}")
    sets = _sets(args)

    def progress(text):
        print(f"[lb lco] {text}", file=sys.stderr, flush=True)
    common = dict(system=args.system, options=_options(args), u_star=args.u_star,
                  u_xi=args.u_xi, progress=None if args.quiet else progress, **sets)
    if args.switches == "live":
        res = lco_branch(args.theta0_deg, args.mach, args.omega_bar, (lo, hi),
                         starts=args.starts, step=step, max_steps=max_steps, **common)
    else:
        res = lco_frozen(args.theta0_deg, args.mach, args.omega_bar, (lo, hi),
                         simulations=args.starts, **common)
    _csv(args, [o.to_dict(b.id) for b in res.branches for o in b.orbits])
    if args.json:
        _print_json(res.to_dict(), args)
    else:
        print(f"model B (lb16) LCOs in mu = {lo:g}..{hi:g}: theta0 = {args.theta0_deg:g} deg, "
              f"M = {args.mach:g}, omega_bar = {args.omega_bar:g}, {args.system} system, "
              f"switches {args.switches} [{res.status}]")
        for h in res.hopf:
            print(f"  frozen-branch Hopf point at mu = {h['mu']:.8g}: l1 = {h['l1']}, "
                  f"{h['criticality']}")
        for mu, st in res.starts.items():
            print(f"  start at mu = {mu:g}: {st}")
        for b in res.branches:
            print(f"branch {b.id} ({b.origin}, from mu = {b.start_mu:g}, switches {b.label}): "
                  f"{b.message} [{b.status}]")
            print(f"  {'mu':>10}{'amp [deg]':>12}{'mean [deg]':>12}{'period [S]':>14}"
                  f"{'stable':>8}{'max|m|':>10}  crossings")
            for o in b.orbits:
                big = max((abs(z) for z in o.floquet if abs(z - 1) > 1e-6), default=0.0)
                cross = ", ".join(f"{k} {v}" for k, v in o.switch_crossings.items()) or "-"
                print(f"  {o.mu:>10.6g}{o.amplitude_deg:>12.6g}{o.mean_deg:>12.6g}"
                      f"{o.period_S:>14.8g}{str(o.stable):>8}{big:>10.4g}  {cross}")
            for e in b.events:
                print(f"  event {e['kind']} at mu = {e['mu']}: {e['message']}")
    if args.plot and any(b.orbits for b in res.branches):
        from ..models.lb16.figures_lco import plot_lco_branches
        _figure_note(plot_lco_branches(res, args.plot), args)
    elif args.plot:
        print(f"no figure: no confirmed orbit to draw in {args.plot}", file=sys.stderr)
    return 1 if res.status == "failed" else 0


def _hopf_arguments(p, omega_bar=True):
    p.add_argument("--theta0-deg", type=float, required=True, help="spring offset angle")
    p.add_argument("--mach", type=float, required=True, help="Mach number, 0.3..0.8")
    if omega_bar:
        p.add_argument("--omega-bar", type=float, required=True,
                       help="omega_xi/omega_theta")
    p.add_argument("--mu-range", type=float, nargs=2, default=(1.0, 5000.0),
                   metavar=("LO", "HI"), help="mass-ratio search range (default 1 5000)")
    p.add_argument("--system", choices=("full", "simplified", "both"), default="both")
    g = p.add_mutually_exclusive_group()
    g.add_argument("--u-star", type=float, help="a fixed U* = 2V/(c omega_theta) (does not "
                   "follow omega_bar)")
    g.add_argument("--u-xi", type=float, help="U_xi = 2V/(c omega_xi); U* = omega_bar U_xi "
                   "(default: U_xi = 3.8 M/0.3, spec item 16)")
    p.add_argument("--set", action="extend", nargs="+", metavar="NAME=VALUE",
                   help="structure: x_theta, r_theta, a_h, zeta_xi, zeta_theta, c [m], "
                        "a_sound [m/s]")
    _option_argument(p)
    p.add_argument("--fast", action="store_true",
                   help="the quick search route: 31-point grid in ln(mu), compiled fixed-point "
                        "sweeps, Newton from brackets a quarter of the spacing wide (same "
                        "located values; narrow features between grid points can be missed)")
    p.add_argument("--json", action="store_true", help="print one JSON object")


def _flow_arguments(p):
    p.add_argument("--theta0-deg", type=float, required=True, help="spring offset angle")
    p.add_argument("--mach", type=float, required=True, help="Mach number, 0.3..0.8")
    p.add_argument("--omega-bar", type=float, required=True, help="omega_xi/omega_theta")
    p.add_argument("--mu", type=float, required=True, help="mass ratio m/(rho pi b^2)")
    g = p.add_mutually_exclusive_group()
    g.add_argument("--u-star", type=float, help="U* = 2V/(c omega_theta) (fixed)")
    g.add_argument("--u-xi", type=float, help="U_xi = 2V/(c omega_xi); U* = omega_bar U_xi "
                   "(default: U_xi = 3.8 M/0.3, spec item 16)")
    p.add_argument("--set", action="extend", nargs="+", metavar="NAME=VALUE",
                   help="structure: x_theta, r_theta, a_h, zeta_xi, zeta_theta, c [m], "
                        "a_sound [m/s]")
    p.add_argument("--bracket-deg", type=float, nargs=2, metavar=("LO", "HI"),
                   help="theta interval searched for roots of eq. (22) (default theta0 -+ 30)")
    p.add_argument("--branch", type=int, default=None,
                   help="index of the root to use (increasing theta; default: the root "
                        "nearest theta0, spec item 17)")
    _option_argument(p)


def _option_argument(p):
    p.add_argument("--option", action="extend", nargs="+", metavar="NAME=VALUE",
                   help="readings of docs/readings/lb16.md: " + ", ".join(LBOptions.names()))


def register(sub, parser_class):
    """Add the ``lb`` command group to the top-level subparsers ``sub``."""
    from ..models.lb16.prescribed import TIME_CONSTANT_RULES
    lb = sub.add_parser("lb", help="model B: pitch/plunge with the 16-state "
                        "Leishman-Beddoes model")
    lsub = lb.add_subparsers(dest="command", required=True, parser_class=parser_class)

    f = lsub.add_parser("fixed-point", help="fixed point (eq. 22), region and eigenvalues")
    _flow_arguments(f)
    f.add_argument("--json", action="store_true", help="print one JSON object")
    f.set_defaults(func=cmd_fixed_point)

    s = lsub.add_parser("simulate", help="free response from a perturbed fixed point")
    _flow_arguments(s)
    s.add_argument("--system", choices=("full", "simplified", "both"), default="both")
    s.add_argument("--switches", choices=("frozen", "live"), default="frozen",
                   help="discontinuities frozen at the fixed point or live")
    s.add_argument("--s-end", type=float, default=None,
                   help="end time in S (default 20 periods of the critical mode)")
    s.add_argument("--amplitude", type=float, default=1e-6,
                   help="perturbation of theta along the critical mode [rad]")
    s.add_argument("--points", type=int, default=4001, help="output samples")
    s.add_argument("--json", action="store_true")
    s.add_argument("--plot", metavar="FILE", help="write a figure of the states")
    s.set_defaults(func=cmd_simulate)

    o = lsub.add_parser("forced", help="forced plunge oscillation (Section 4, eq. 21)")
    o.add_argument("--theta-deg", type=float, nargs="+", required=True)
    o.add_argument("--k", type=float, nargs="+", required=True, help="reduced frequencies")
    o.add_argument("--mach", type=float, default=0.3)
    _option_argument(o)
    g = o.add_mutually_exclusive_group()
    g.add_argument("--json", action="store_true")
    g.add_argument("--plot", metavar="FILE")
    o.set_defaults(func=cmd_forced)

    po = lsub.add_parser("pitch-oscillation", help="the LB aerodynamics under a prescribed "
                         "pitch oscillation (Section 3), against measured frames (eq. 21)")
    po.add_argument("--mach", type=float, required=True, help="Mach number, 0.3..0.8")
    po.add_argument("--alpha-mean-deg", type=float, required=True, help="a0 [deg]")
    po.add_argument("--amplitude-deg", type=float, required=True, help="a1 [deg]")
    po.add_argument("--k", type=float, required=True,
                    help="reduced frequency omega b/V (alpha = a0 + a1 sin(kS))")
    po.add_argument("--system", choices=("simplified", "full", "both"), default="simplified",
                    help="default simplified, as Section 3 uses (footnote 3)")
    po.add_argument("--pitch-axis", default="quarter-chord", metavar="AXIS",
                    help="quarter-chord (default), mid-chord, three-quarter-chord or a number "
                         "of semichords aft of mid-chord in (-1, 1)")
    po.add_argument("--time-constants", choices=TIME_CONSTANT_RULES, default="switched",
                    help="switched: T_f = Tf_factor T_f0 while |x9| > C_N1 (item 12, "
                         "default); fixed: T_f = T_f0 throughout (as Section 4); lb89: "
                         "T_f0/2 while the vortex is on the chord, 4 T_f0 for one passage "
                         "time after (Leishman & Beddoes 1989)")
    po.add_argument("--max-cycles", type=int, default=40, help="cycle budget (default 40)")
    _option_argument(po)
    po.add_argument("--data", nargs="+", metavar="FILE",
                    help="measured frame: CSV file(s) with a '# mach = ...' header, or a "
                         "JSON sidecar (README, 'Measured frames')")
    po.add_argument("--json", action="store_true", help="print one JSON object")
    po.add_argument("--plot", metavar="FILE", help="write the loops (C_N, C_M vs alpha and "
                    "phase) over the data, with the static curves")
    po.add_argument("--csv", metavar="FILE", help="write the cycle as CSV")
    po.set_defaults(func=cmd_pitch_oscillation)

    lc = lsub.add_parser("lco", help="limit-cycle branches along mu: live switches by "
                         "shooting and pseudo-arclength from settled free responses, frozen "
                         "switches by collocation from Hopf points and free responses")
    lc.add_argument("--theta0-deg", type=float, required=True, help="spring offset angle")
    lc.add_argument("--mach", type=float, required=True, help="Mach number, 0.3..0.8")
    lc.add_argument("--omega-bar", type=float, required=True, help="omega_xi/omega_theta")
    lc.add_argument("--mu-range", type=float, nargs=2, required=True, metavar=("LO", "HI"))
    lc.add_argument("--system", choices=("full", "simplified"), default="full")
    lc.add_argument("--switches", choices=("live", "frozen"), default="live",
                    help="live: every switch crossing located along the orbit (saltation "
                         "matrices); frozen: switches fixed at the Hopf point or the fixed "
                         "point of the free response (smooth, collocation)")
    lc.add_argument("--starts", type=int, default=3,
                    help="free responses started at this many mu values (default 3; live: "
                         "evenly spaced, ends included)")
    lc.add_argument("--step", type=float, default=None,
                    help="live: first arclength step, about mu (default 0.05)")
    lc.add_argument("--max-steps", type=int, default=None,
                    help="live: continuation steps per direction of a branch (default 60)")
    lc.add_argument("--quiet", action="store_true", help="no progress lines on stderr")
    g = lc.add_mutually_exclusive_group()
    g.add_argument("--u-star", type=float, help="U* = 2V/(c omega_theta) (fixed)")
    g.add_argument("--u-xi", type=float, help="U_xi = 2V/(c omega_xi); U* = omega_bar U_xi "
                   "(default: U_xi = 3.8 M/0.3, spec item 16)")
    lc.add_argument("--set", action="extend", nargs="+", metavar="NAME=VALUE",
                    help="structure: x_theta, r_theta, a_h, zeta_xi, zeta_theta, c [m], "
                         "a_sound [m/s]")
    _option_argument(lc)
    lc.add_argument("--json", action="store_true", help="print one JSON object")
    lc.add_argument("--plot", metavar="FILE", help="write the bifurcation diagram")
    lc.set_defaults(func=cmd_lco)

    h = lsub.add_parser("hopf", help="Hopf points and the flutter boundary along mu "
                        "(every crossing classified: hopf, boundary or real)")
    _hopf_arguments(h)
    h.set_defaults(func=cmd_hopf)

    c = lsub.add_parser("hopf-curve", help="Hopf curves in the (omega_bar, mu) plane and "
                        "the eq. (23) table")
    _hopf_arguments(c, omega_bar=False)
    c.add_argument("--omega-bar-range", type=float, nargs=2, required=True,
                   metavar=("LO", "HI"))
    c.add_argument("--step", type=float, default=0.05, help="table spacing in omega_bar")
    c.add_argument("--no-fill", action="store_true",
                   help="leave table entries off the continued curve empty (default: a "
                        "pointwise search there)")
    c.add_argument("--plot", metavar="FILE", help="write the figure (Figs. 13-18 layout)")
    c.add_argument("--csv", metavar="FILE", help="write the table as CSV")
    c.set_defaults(func=cmd_hopf_curve)
    r = lsub.add_parser("region-map", help="discontinuity boundaries x9 = C_N1, x13 = alpha_1 "
                        "(Fig. 11)")
    r.add_argument("--plane", choices=("omega_bar-mu", "theta0-mach"), required=True)
    r.add_argument("--theta0-deg", type=float, help="(omega_bar-mu plane)")
    r.add_argument("--mach", type=float, help="(omega_bar-mu plane)")
    r.add_argument("--omega-bar", type=float, help="(theta0-mach plane)")
    r.add_argument("--mu", type=float, help="(theta0-mach plane)")
    r.add_argument("--omega-bar-range", type=float, nargs=2, default=(0.4, 1.2),
                   metavar=("LO", "HI"))
    r.add_argument("--mu-range", type=float, nargs=2, default=(1.0, 100.0), metavar=("LO", "HI"))
    r.add_argument("--theta0-range", type=float, nargs=2, default=(0.0, 15.0),
                   metavar=("LO", "HI"), help="[deg]")
    r.add_argument("--mach-range", type=float, nargs=2, default=(0.3, 0.5), metavar=("LO", "HI"))
    r.add_argument("--points", type=int, default=17, help="abscissae of the boundaries")
    r.add_argument("--grid", type=int, default=9, help="region samples per axis (shading)")
    _option_argument(r)
    r.add_argument("--json", action="store_true")
    r.add_argument("--plot", metavar="FILE")
    executor_arguments(r)
    r.set_defaults(func=cmd_region_map)

    t = lsub.add_parser("flutter-vs-theta0", help="flutter omega_bar vs theta0 at fixed mu "
                        "(Fig. 12)")
    t.add_argument("--mach", type=float, required=True)
    t.add_argument("--mu", type=float, default=100.0, help="mass ratio (default 100: not "
                   "given by the paper; Fig. 11(a)'s out-of-plane value)")
    t.add_argument("--theta0-range", type=float, nargs=2, default=(0.0, 20.0),
                   metavar=("LO", "HI"), help="[deg]")
    t.add_argument("--step", type=float, default=1.0, help="theta0 step [deg]")
    t.add_argument("--omega-bar-range", type=float, nargs=2, default=(0.2, 2.0),
                   metavar=("LO", "HI"), help="omega_bar search range")
    t.add_argument("--system", choices=("full", "simplified", "both"), default="both")
    _option_argument(t)
    t.add_argument("--json", action="store_true")
    t.add_argument("--plot", metavar="FILE")
    executor_arguments(t)
    t.set_defaults(func=cmd_flutter_vs_theta0)

    mf = lsub.add_parser("mach-family", help="Hopf curves of both systems per Mach number "
                         "(Figs. 19-20)")
    mf.add_argument("--theta0-deg", type=float, required=True)
    mf.add_argument("--machs", type=float, nargs="+", default=(0.35, 0.40, 0.45))
    mf.add_argument("--omega-bar-range", type=float, nargs=2, required=True,
                    metavar=("LO", "HI"))
    mf.add_argument("--step", type=float, default=0.05)
    mf.add_argument("--mu-range", type=float, nargs=2, default=(1.0, 5000.0),
                    metavar=("LO", "HI"))
    _option_argument(mf)
    mf.add_argument("--json", action="store_true")
    mf.add_argument("--plot", metavar="FILE")
    executor_arguments(mf)
    mf.set_defaults(func=cmd_mach_family)

    se = lsub.add_parser("sensitivity", help="Hopf mu under each single-reading change")
    se.add_argument("--theta0-deg", type=float, required=True)
    se.add_argument("--mach", type=float, required=True)
    se.add_argument("--omega-bar", type=float, required=True)
    se.add_argument("--mu-range", type=float, nargs=2, default=(1.0, 5000.0),
                    metavar=("LO", "HI"))
    se.add_argument("--json", action="store_true")
    executor_arguments(se)
    se.set_defaults(func=cmd_sensitivity)

    u = lsub.add_parser("uncertainty", help="Monte Carlo of the flutter boundaries mu_f, mu_s "
                        "over the Table 1 constants (quantiles, rank correlations)")
    u.add_argument("--theta0-deg", type=float, required=True)
    u.add_argument("--mach", type=float, required=True, help="Mach number, 0.3..0.8")
    u.add_argument("--omega-bar", type=float, required=True)
    u.add_argument("--samples", type=int, required=True, help="number of draws")
    u.add_argument("--spread", type=float, default=None,
                   help="relative standard deviation of every constant (default 0.05)")
    u.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    u.add_argument("--distributions", metavar="FILE", default=None,
                   help="TOML or CSV file of distributions of some constants (the others "
                        "fixed at Table 1), instead of --spread")
    u.add_argument("--system", choices=("full", "simplified", "both"), default="both")
    u.add_argument("--mu-range", type=float, nargs=2, default=(1.0, 5000.0),
                   metavar=("LO", "HI"))
    _option_argument(u)
    executor_arguments(u)
    u.add_argument("--json", action="store_true", help="print one JSON object")
    u.add_argument("--plot", metavar="FILE", help="write the histograms")
    u.add_argument("--csv", metavar="FILE", help="the samples' rows (resumable sweep file)")
    u.set_defaults(func=cmd_uncertainty)
    for cmd, what in ((f, "the fixed point (one row: region, critical eigenvalues, state)"),
                      (s, "S and the 16 states of each system's response"),
                      (o, "one row per (theta, k) case"), (h, "every event of each system"),
                      (r, "the boundary points (absent abscissae as empty rows)"),
                      (t, "one row per theta0"), (mf, "the eq. (23) table of each Mach"),
                      (se, "one row per reading"), (lc, "one row per orbit")):
        cmd.add_argument("--csv", metavar="FILE", help=f"write {what}")
    return lb
