"""``aeroflutter threedof ...``: model A (pitch/flap/plunge, steady aerodynamics) commands."""
from __future__ import annotations

import math
import sys

import numpy as np

from ..models.threedof.model import PRESETS, ThreeDof, ThreeDofOptions, ThreeDofParameters
from . import output
from .args import TIME_BUDGET, UsageError, number, pairs, within_budget


def _model(args):
    params = ThreeDofParameters.preset(args.preset)
    sets = {k: number(v, k) for k, v in pairs(args.set, "--set").items()}
    if sets:
        params = params.with_values(**sets)
    zetas = {k: number(v, k) for k, v in pairs(getattr(args, "zeta", None), "--zeta").items()}
    if zetas:
        params = params.with_damping_ratios(**zetas)
    options = ThreeDofOptions.from_pairs(pairs(args.option, "--option"))
    return ThreeDof(params, options, lock=tuple(args.lock or ()))


def _header(args, model):
    """The shared header (:func:`aeroflutter.cli.output.header`): the preset and what
    --set/--zeta changed, every parameter with its units, readings, locked DOFs."""
    from ..loader import load_model
    units = {row[0]: row[1] for row in load_model("threedof").parameters}
    params = model.params.as_dict()
    return output.header(model="threedof", parameters=params,
                         units={k: units.get(k, "") for k in params}, preset=args.preset,
                         preset_values=ThreeDofParameters.preset(args.preset).as_dict(),
                         options=model.options.as_dict(), lock=list(model.lock),
                         dofs=list(model.dofs), speed_units="m/s", eigenvalue_units="1/s")


def _title(args, model) -> str:
    """``threedof seed-baseline`` or ``threedof seed-baseline, modified: k_alpha=30``."""
    return f"threedof {_header(args, model)['preset_label']}"


def _range(args):
    for flag, value in (("--v-min", args.v_min), ("--v-max", args.v_max)):
        if not math.isfinite(value):
            raise UsageError(f"`{flag}` must be finite, got {value}")
    if args.v_min < 0:
        raise UsageError(f"`--v-min` must be >= 0 m/s, got {args.v_min}")
    if not args.v_max > args.v_min:
        raise UsageError(f"the speed range must increase: --v-min {args.v_min} --v-max "
                         f"{args.v_max}")
    return args.v_min, args.v_max


def cmd_boundaries(args):
    model = _model(args)
    lo, hi = _range(args)
    result = model.boundaries(lo, hi)
    events = [{"kind": e.kind, "speed": e.speed, "frequency": e.frequency,
               "speed_error_bound": e.speed_error_bound} for e in result.events]
    if args.csv:
        output.write_csv(args.csv, {**_header(args, model), "v_range": [lo, hi],
                                    "boundaries_status": result.status,
                                    "boundaries_message": result.message,
                                    "intervals": [list(i) for i in result.intervals]}, events,
                         columns=["kind", "speed", "frequency", "speed_error_bound"])
    if args.json:
        output.print_json(_header(args, model), {
            "v_range": [lo, hi], "status": result.status, "message": result.message,
            "boundaries": events, "intervals": [{"from": a, "to": b, "state": s}
                                                for a, b, s in result.intervals]})
    else:
        print(f"model A (threedof), preset {_header(args, model)['preset_label']}, DOFs "
              f"{', '.join(model.dofs)}, readings {model.options.as_dict()}")
        print(f"speed range {lo:g} .. {hi:g} m/s: {result.message}")
        if result.events:
            print(f"  {'kind':<24}{'speed [m/s]':>16}{'frequency [rad/s]':>20}")
            for e in result.events:
                freq = f"{e.frequency:.6f}" if e.frequency is not None else "-"
                print(f"  {e.kind:<24}{e.speed:>16.9f}{freq:>20}")
        print("  intervals: " + "; ".join(f"{a:.3f}-{b:.3f} {s}" for a, b, s in result.intervals))
    if args.plot:
        from ..models.threedof.figures import labels_of, plot_root_locus
        sweep = model.eigenvalues(np.linspace(lo, hi, args.points))
        path = args.plot
        plot_root_locus(sweep, path, title=_title(args, model),
                               boundaries=result, labels=labels_of(model, sweep))
        print(f"root-locus figure written to {path}", file=sys.stderr if args.json else
              sys.stdout)
    return 0 if result.status == 0 else 1  # status 1: not decided exactly (see message)


def cmd_eigenvalues(args):
    model = _model(args)
    lo, hi = _range(args)
    if args.points < 2:
        raise UsageError(f"`--points` must be >= 2, got {args.points}")
    sweep = model.eigenvalues(np.linspace(lo, hi, args.points))
    if args.csv:
        output.write_csv(args.csv, _header(args, model),
                         [{"speed": float(v), **{f"{p}{j}": float(x)
                                                 for j, z in enumerate(row)
                                                 for p, x in (("re", z.real), ("im", z.imag))}}
                          for v, row in zip(sweep.speeds, sweep.eigenvalues)])
    if args.json:
        output.print_json(_header(args, model), {
            "speeds": sweep.speeds.tolist(),
            "eigenvalues": sweep.eigenvalues})         # [re, im] pairs (jsonout)
    if args.plot:
        from ..models.threedof.figures import labels_of, plot_root_locus
        # the exact boundaries are those of the undamped system; a damped model has none
        marks = None if model.damping_parameters else model.boundaries(lo, hi)
        path = args.plot
        plot_root_locus(sweep, path, title=_title(args, model),
                               boundaries=marks, labels=labels_of(model, sweep))
        print(f"root-locus figure written to {path}")
    if not args.json and not args.plot and not args.csv:
        k = np.argmax(sweep.max_real)
        print(f"{args.points} speeds {lo:g}..{hi:g} m/s; max Re(lambda) = "
              f"{sweep.max_real[k]:.6g} 1/s at {sweep.speeds[k]:.4g} m/s (use --json or --plot)")
    return 0


def cmd_simulate(args):
    model = _model(args)
    if not (math.isfinite(args.speed) and args.speed >= 0):
        raise UsageError(f"`--speed` must be finite and >= 0 m/s, got {args.speed}")
    if not (math.isfinite(args.t_end) and args.t_end > 0):
        raise UsageError(f"`--t-end` must be finite and > 0 s, got {args.t_end}")
    if args.points < 2:
        raise UsageError(f"`--points` must be >= 2, got {args.points}")
    x0 = None
    if args.x0:
        x0 = np.array([number(x, "--x0") for x in args.x0])
    fastest = float(np.abs(np.linalg.eigvals(model.state_matrix(args.speed))).max())
    within_budget(args, "--t-end", args.t_end * fastest, TIME_BUDGET,
                  f"radians of the fastest mode (t_end x max|lambda| = {fastest:.4g} 1/s)")
    traj = model.simulate(args.speed, args.t_end, x0=x0, n_out=args.points)
    summary = {"speed": traj.speed, "growth_rate": traj.growth_rate,
               "max_real_eigenvalue": traj.max_real_eigenvalue, "status": traj.status,
               "message": traj.message}
    if args.csv:
        names = list(traj.dofs) + [f"{d}_dot" for d in traj.dofs]
        output.write_csv(args.csv, {**_header(args, model), **summary},
                         [{"t": float(t), **dict(zip(names, map(float, row)))}
                          for t, row in zip(traj.t, traj.x)])
    if args.json:
        output.print_json(_header(args, model), {**summary, "t": traj.t.tolist(),
                                                  "x": traj.x.tolist()})
    else:
        peak = np.abs(traj.x[:, : len(traj.dofs)]).max(axis=0)
        print(f"v = {traj.speed:g} m/s, t = 0..{traj.t[-1]:g} s: {traj.message}")
        rate = "not measurable" if traj.growth_rate is None else f"{traj.growth_rate:.6g} 1/s"
        print(f"  measured growth rate {rate}, max Re(lambda) "
              f"{traj.max_real_eigenvalue:.6g} 1/s")
        print("  peak |q|: " + ", ".join(f"{d} {p:.4g}" for d, p in zip(traj.dofs, peak)))
    if args.plot:
        from ..models.threedof.figures import plot_time_history
        path = args.plot
        plot_time_history(traj, path)
        print(f"time-history figure written to {path}", file=sys.stderr if args.json else
              sys.stdout)
    return 0 if traj.status == 0 else 1


def cmd_hopf(args):
    model = _model(args)
    lo, hi = _range(args)
    point = model.flutter_hopf(v_guess=args.v_guess, v_range=(lo, hi))
    speed = point.parameters["v"]
    rate = (point.crossing_rate or {}).get("v")
    found = {"speed": speed, "omega": point.omega, "crossing_rate": rate,
             "iterations": point.iterations, "residual": point.residual,
             "status": point.status, "message": point.message}
    extra = {"v_range": [lo, hi], "damping_ratios": model.params.damping_ratios()}
    if args.csv:
        output.write_csv(args.csv, {**_header(args, model), **extra}, [found])
    if args.json:
        output.print_json(_header(args, model), {**extra, **found})
    else:
        print(f"model A (threedof), preset {_header(args, model)['preset_label']}, DOFs "
              f"{', '.join(model.dofs)}, "
              "damping ratios " + ", ".join(f"{d} {z:.3g}" for d, z in
                                            model.params.damping_ratios().items()))
        print(f"Hopf point ({point.status}): {point.message}")
        if point.converged:
            print(f"  flutter speed {speed:.9f} m/s, frequency {point.omega:.6f} rad/s, "
                  f"d Re(lambda)/dv = {rate:.6g} 1/(s m/s)" if rate is not None else
                  f"  flutter speed {speed:.9f} m/s, frequency {point.omega:.6f} rad/s")
    return 0 if point.converged else 1


def _common(p, preset_required=False):
    if preset_required:
        p.add_argument("--preset", required=True,
                       help=f"parameter preset ({', '.join(sorted(PRESETS))})")
    else:
        p.add_argument("--preset", default="seed-baseline",
                       help=f"parameter preset ({', '.join(sorted(PRESETS))}); default "
                            "seed-baseline")
    p.add_argument("--set", action="extend", nargs="+", metavar="NAME=VALUE",
                   help="override parameters (SI units)")
    p.add_argument("--zeta", action="extend", nargs="+", metavar="DOF=RATIO",
                   help="structural damping ratio of a DOF alone (alpha, beta, h): sets c = "
                        "ratio * 2 sqrt(k M_ii), after --set (the seed has no damping)")
    p.add_argument("--lock", action="extend", nargs="+", metavar="DOF",
                   help="hold DOFs at zero (alpha, beta, h)")
    p.add_argument("--option", action="extend", nargs="+", metavar="NAME=VALUE",
                   help="readings: lift_sign=derived|printed, flap_beta_constant=rho8|rho7, "
                        "hinge_moment_sign=derived|flipped")


def register(sub, parser_class):
    """Add the ``threedof`` command group to the top-level subparsers ``sub``."""
    three = sub.add_parser("threedof", help="model A: pitch/flap/plunge, steady aerodynamics")
    tsub = three.add_subparsers(dest="command", required=True, parser_class=parser_class)

    b = tsub.add_parser("boundaries", help="every flutter/divergence boundary in a range")
    _common(b)
    b.add_argument("--v-min", type=float, default=0.0, help="m/s (default 0)")
    b.add_argument("--v-max", type=float, default=100.0, help="m/s (default 100)")
    b.add_argument("--json", action="store_true", help="print one JSON object")
    b.add_argument("--plot", metavar="FILE", help="also write a root-locus figure")
    b.add_argument("--csv", metavar="FILE", help="write the boundaries (kind, speed, "
                   "frequency, certified bound)")
    b.add_argument("--points", type=int, default=1001, help="speeds in the figure")
    b.set_defaults(func=cmd_boundaries)

    e = tsub.add_parser("eigenvalues", help="root locus: eigenvalues versus speed")
    _common(e, preset_required=True)
    e.add_argument("--v-min", type=float, default=0.0)
    e.add_argument("--v-max", type=float, required=True)
    e.add_argument("--points", type=int, default=501)
    g = e.add_mutually_exclusive_group()
    g.add_argument("--json", action="store_true")
    g.add_argument("--plot", metavar="FILE")
    e.add_argument("--csv", metavar="FILE", help="write speed, re/im of every eigenvalue")
    e.set_defaults(func=cmd_eigenvalues)

    s = tsub.add_parser("simulate", help="time response from initial conditions")
    _common(s, preset_required=True)
    s.add_argument("--speed", type=float, required=True, help="m/s")
    s.add_argument("--t-end", type=float, required=True, help="s")
    s.add_argument("--x0", nargs="+", metavar="X",
                   help="initial state: retained coordinates then rates (default 0.1 in the "
                        "first retained coordinate, i.e. 0.1 rad pitch unless alpha is locked)")
    s.add_argument("--points", type=int, default=4001, help="output samples")
    s.add_argument("--plot", metavar="FILE")
    s.add_argument("--json", action="store_true")
    s.add_argument("--csv", metavar="FILE", help="write t, coordinates and rates")
    s.set_defaults(func=cmd_simulate)

    h = tsub.add_parser("hopf", help="damped flutter onset: Hopf point in the airspeed "
                        "(needs damping: --zeta or --set c_alpha=...)")
    _common(h)
    h.add_argument("--v-min", type=float, default=0.0, help="m/s (default 0)")
    h.add_argument("--v-max", type=float, default=100.0, help="m/s (default 100)")
    h.add_argument("--v-guess", type=float, default=None,
                   help="initial speed for Newton (default: detected in the range)")
    h.add_argument("--json", action="store_true", help="print one JSON object")
    h.add_argument("--csv", metavar="FILE", help="write the Hopf point (one row)")
    h.set_defaults(func=cmd_hopf)
