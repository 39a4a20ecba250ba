"""``halfcar presets``, ``halfcar roads`` and ``halfcar vehicle``: what the tool knows."""

from __future__ import annotations

from lti.full_car import FullCar
from lti.presets import PresetTable
from lti.quarter_car import QuarterCar
from lti.road import ISO8608_GRADES, N0
from lti.vehicle import HalfCar

from .common import emit, emit_json, package_version

__all__ = ["cmd_presets", "cmd_roads", "cmd_vehicle"]


def cmd_presets(args) -> int:
    emit(PresetTable(), args)
    return 0


def cmd_roads(args) -> int:
    if args.json:
        emit_json({"inputs": {"command": "roads", "version": package_version()}, "n0": N0,
                   "grades": {g: {"lower": lo, "mean": m, "upper": hi}
                              for g, (lo, m, hi) in ISO8608_GRADES.items()}})
        return 0
    print(f"ISO 8608 grades (Table 1): G_q(n0) in m^3 at n0 = {N0} cycle/m; "
          "--road uses the geometric mean")
    print(f"{'grade':<6}{'lower':>12}{'mean':>12}{'upper':>12}")
    for g, (lo, m, hi) in ISO8608_GRADES.items():
        print(f"{g:<6}{lo:>12.3g}{m:>12.3g}{hi:>12.3g}")
    return 0


def cmd_vehicle(args) -> int:
    car = QuarterCar() if args.quarter else FullCar() if args.full else HalfCar()
    print(car.to_toml(), end="")
    return 0
