"""The ``halfcar`` command line: ``check``, ``optimize`` and ``simulate``.

Bad input exits with status 2 and a one-line message on stderr.
"""

from __future__ import annotations

import argparse
import json
import sys

__all__ = ["main"]


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, status 2
        self.exit(2, f"halfcar: error: {message}\n")


def _add_design_args(p):
    p.add_argument("--layout", default="S1",
                   help="preset S0, S1, S2, S3, S3b or a network expression, e.g. 'k | (b - c)'")
    p.add_argument("--front", default="", help="front values, e.g. k=10000,c=1500,b=300")
    p.add_argument("--rear", default="", help="rear values, same form")
    p.add_argument("--kt", type=float, default=None, help="tyre stiffness of both wheels, N/m")


def _add_road_args(p):
    p.add_argument("--road", default="A", help="ISO 8608 grade A-H (geometric mean)")
    p.add_argument("--speed", type=float, default=10.0, help="speed, m/s")
    p.add_argument("--n1", type=float, default=None, help="road filter cut-off, cycle/m")
    p.add_argument("--independent", action="store_true",
                   help="independent front/rear road inputs instead of the wheelbase delay")


def _vehicle(args):
    from .vehicle import HalfCar

    return HalfCar() if args.kt is None else HalfCar().with_tire_stiffness(args.kt)


def _road(args):
    from .road import DEFAULT_N1, Road

    return Road.iso(args.road, n1=DEFAULT_N1 if args.n1 is None else args.n1)


def _design(args):
    """(network, front Strut, rear Strut) from --layout/--front/--rear."""
    from .network import Network, Strut, parse_values
    from .presets import LAYOUTS

    front = parse_values(args.front, option="--front")
    rear = parse_values(args.rear, option="--rear")
    if args.layout in LAYOUTS:
        lay = LAYOUTS[args.layout]
        fv, rv = lay.front.as_dict(), lay.rear.as_dict()
        fv.update(front)
        rv.update(rear)
        net = lay.network
    else:
        net = Network(args.layout)
        if not args.front or not args.rear:
            raise ValueError(f"--layout {args.layout!r} is not a preset, so --front and --rear "
                             f"must give values for {', '.join(net.names)}")
        fv, rv = front, rear
    return net, Strut(net, fv, "--front"), Strut(net, rv, "--rear")


def _baseline(vehicle, road, speed, independent):
    from .norm import rms
    from .presets import LAYOUTS

    s0 = LAYOUTS["S0"]
    return rms(vehicle, s0.front, s0.rear, road, speed, independent=independent)


def cmd_check(args) -> int:
    import numpy as np

    from .fitness import fitness
    from .model import OUTPUT_UNITS, OUTPUTS
    from .norm import rms

    vehicle, road = _vehicle(args), _road(args)
    net, front, rear = _design(args)
    r = rms(vehicle, front, rear, road, args.speed, independent=args.independent)
    base = _baseline(vehicle, road, args.speed, args.independent)
    J = float(fitness(np.array([r[k] for k in OUTPUTS]), np.array([base[k] for k in OUTPUTS]))[0])
    if args.json:
        print(json.dumps({**r, "J": J}))
        return 0
    print(f"layout {args.layout}  network {net.expression}")
    print(f"front {front.as_dict()}")
    print(f"rear  {rear.as_dict()}")
    print(f"road {road.name} (G_q(n0) = {road.gq0:.3g} m^3, n1 = {road.n1} 1/m), "
          f"speed {args.speed:g} m/s, kt = {vehicle.front_tire_stiffness:g} N/m, "
          f"{'independent inputs' if args.independent else 'wheelbase delay'}")
    print(f"{'output':<16}{'unit':<9}{'RMS':>12}{'S0':>12}{'change':>9}")
    for k in OUTPUTS:
        print(f"{k:<16}{OUTPUT_UNITS[k]:<9}{r[k]:>12.5g}{base[k]:>12.5g}"
              f"{100 * (r[k] / base[k] - 1):>8.1f}%")
    print(f"J (eq 24, S0 = 1): {J:.4f}")
    return 0


def build_parser() -> argparse.ArgumentParser:
    p = _Parser(prog="halfcar", description="Half-car inerter suspensions: exact RMS on ISO 8608 "
                "roads, PSO tuning and fluid-inerter simulation.")
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)
    c = sub.add_parser("check", help="exact RMS of one design against S0, and J of eq (24)")
    _add_design_args(c)
    _add_road_args(c)
    c.add_argument("--json", action="store_true", help="print one JSON object (SI units)")
    c.set_defaults(func=cmd_check)
    try:
        from .cli_more import add_commands
    except ImportError:  # pragma: no cover
        pass
    else:
        add_commands(sub, _add_design_args, _add_road_args)
    return p


def main(argv=None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return args.func(args)
    except ValueError as e:  # bad input, unstable design, malformed network ...
        print(f"halfcar: error: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
