"""The helical-tube fluid inerter: geometry and oil -> b, c1, c2 (eqs 14 and 21).

Force law (eq 9, corrected by NOTES point 13)::

    F = b x'' + c1 x'|x'| + c2 x' + f0 sgn(x')

with ``x`` the relative displacement across the device.  Eq (9) prints ``c1 x'^2``, which
pushes energy in whenever ``x' < 0``; ``x'|x'|`` always dissipates.

Geometry (NOTES point 14)
-------------------------
The paper's design text ("cylinder with a diameter of r1 = 63 mm", "piston r2 = 25 mm",
"helix tube inner diameter r3 = 2.5 mm", bend radius R = 0.05 m) mixes radii and
diameters.  We read it as a cylinder **bore diameter** of 63 mm, a piston **rod diameter** of
25 mm (double-ended rod, effective area ``A1 = pi/4 (D^2 - d^2)``), a tube **inner diameter**
of 2.5 mm (``A2 = pi/4 d_t^2``, hydraulic diameter ``D_h = d_t``) and ``R = 0.05 m``.  This
reading reproduces the ratio ``c2/b`` of Table 4 with a plausible oil viscosity
(:func:`viscosity_from_table4`), while the tube-radius reading would need an oil four
times thicker.

Oil: a mineral hydraulic oil ISO VG 46 at 40 degC, ``rho = 870 kg/m^3``,
``mu = 0.040 Pa s`` (kinematic 46 cSt).  The paper gives neither.

Friction: ``f0 = 30 N`` by default, a typical breakaway force of a well-lubricated
hydraulic rod seal of this size (20-100 N); the reports show the sensitivity.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from lti._validate import positive_finite, validate_fields
from lti.errors import InputError
from lti.paper import TABLE4
from lti.suspension import Suspension, as_suspension

__all__ = ["Oil", "HelixGeometry", "FluidInerter", "FluidParams", "DEFAULT_F0",
           "viscosity_from_table4", "table4_params", "FLUID_SETS", "fluid_for", "DEFAULT_VEPS"]

#: Default seal friction, N.
DEFAULT_F0 = 30.0
#: Default friction regularisation velocity of ``f0 tanh(v / v_eps)``, m/s.
DEFAULT_VEPS = 1e-3
#: How :func:`fluid_for` derives c1 and c2 from an inerter's b.
FLUID_SETS = ("table4", "geometry")


@dataclass(frozen=True)
class Oil:
    """Hydraulic oil: density and dynamic viscosity.

    The defaults are a mineral hydraulic oil ISO VG 46 at 40 degC (kinematic viscosity
    46 cSt); the paper gives neither value.

    Parameters
    ----------
    rho : float, default 870.0
        Density, kg/m^3, positive.
    mu : float, default 0.040
        Dynamic viscosity, Pa s, positive.

    Raises
    ------
    TypeError
        If ``rho`` or ``mu`` is not a real number.
    ValueError
        If ``rho`` or ``mu`` is not positive and finite.
    """

    rho: float = 870.0
    mu: float = 0.040

    def __post_init__(self) -> None:
        validate_fields(self, positive=("rho", "mu"))


@dataclass(frozen=True)
class HelixGeometry:
    """Cylinder and helix-tube dimensions, m (see the module docstring for the reading).

    Parameters
    ----------
    bore_diameter : float, default 0.063
        Cylinder bore D, m.
    rod_diameter : float, default 0.025
        Piston rod d, m (double-ended rod); less than ``bore_diameter``.
    tube_diameter : float, default 0.0025
        Helix tube inner diameter d_t = hydraulic diameter D_h, m.
    bend_radius : float, default 0.05
        Helix bend radius R, m.

    Raises
    ------
    TypeError
        If a dimension is not a real number.
    ValueError
        If a dimension is not positive and finite, or ``rod_diameter >= bore_diameter``.
    """

    bore_diameter: float = 0.063
    rod_diameter: float = 0.025
    tube_diameter: float = 0.0025
    bend_radius: float = 0.05

    def __post_init__(self) -> None:
        validate_fields(self, positive=("bore_diameter", "rod_diameter", "tube_diameter",
                                        "bend_radius"))
        if self.rod_diameter >= self.bore_diameter:
            raise InputError(f"rod_diameter must be less than bore_diameter, got "
                             f"{self.rod_diameter} >= {self.bore_diameter}")

    @property
    def piston_area(self) -> float:
        """Effective piston area A1, m^2."""
        return math.pi / 4 * (self.bore_diameter**2 - self.rod_diameter**2)

    @property
    def tube_area(self) -> float:
        """Tube cross-section A2, m^2."""
        return math.pi / 4 * self.tube_diameter**2


@dataclass(frozen=True)
class FluidParams:
    """Parasitic terms of one fluid inerter.

    The device force is ``F = b x'' + c1 x'|x'| + c2 x' + f0 sgn(x')``; all zero is the
    ideal inerter.

    Parameters
    ----------
    c1 : float, default 0.0
        Quadratic (turbulent) damping coefficient, N s^2/m^2, nonnegative.
    c2 : float, default 0.0
        Linear (viscous) damping coefficient, N s/m, nonnegative.
    f0 : float, default 0.0
        Coulomb seal friction, N, nonnegative.

    Raises
    ------
    TypeError
        If a term is not a real number.
    ValueError
        If a term is negative or not finite.
    """

    c1: float = 0.0
    c2: float = 0.0
    f0: float = 0.0

    def __post_init__(self) -> None:
        validate_fields(self, nonnegative=("c1", "c2", "f0"))

    @property
    def ideal(self) -> bool:
        """No parasitic terms at all."""
        return self.c1 == 0.0 and self.c2 == 0.0 and self.f0 == 0.0

    @property
    def linear(self) -> bool:
        """Only the linear parasitic damping ``c2``."""
        return self.c1 == 0.0 and self.f0 == 0.0


@dataclass(frozen=True)
class FluidInerter:
    """A helical-tube fluid inerter of a given helix length.

    Its inertance and parasitic terms follow from the geometry and the oil by eqs (14)
    and (21) of the paper (properties :attr:`b`, :attr:`c1`, :attr:`c2`).

    Parameters
    ----------
    length : float
        Helix tube length l, m, positive.
    geometry : HelixGeometry, optional
        Cylinder and tube dimensions; the paper's design by default.
    oil : Oil, optional
        The fluid; ISO VG 46 at 40 degC by default.

    Raises
    ------
    TypeError
        If ``length`` is not a real number.
    ValueError
        If ``length`` is not positive and finite.

    References
    ----------
    .. [1] "Suspension Performance Analysis of a Half Car Model with a Fluid Inerter",
       eqs (9), (14) and (21).

    Examples
    --------
    >>> from nonlinear.fluid_inerter import FluidInerter
    >>> device = FluidInerter.for_inertance(800.0)
    >>> round(device.length, 3), round(device.b, 1), f"{device.c2:.4g}"
    (0.654, 800.0, '2.064e+05')
    """

    length: float
    geometry: HelixGeometry = HelixGeometry()
    oil: Oil = Oil()

    def __post_init__(self) -> None:
        validate_fields(self, positive=("length",))

    @classmethod
    def for_inertance(cls, b: float, geometry: HelixGeometry = HelixGeometry(),
                      oil: Oil = Oil()) -> FluidInerter:
        """Build the device whose helix length gives inertance ``b``: eq (14) solved for ``l``.

        Parameters
        ----------
        b : float
            Inertance, kg, positive.
        geometry : HelixGeometry, optional
            Cylinder and tube dimensions; the paper's design by default.
        oil : Oil, optional
            The fluid; ISO VG 46 at 40 degC by default.

        Returns
        -------
        FluidInerter
            The device with ``l = b A2 / (rho A1^2)``.

        Raises
        ------
        ValueError
            If ``b`` is not positive and finite.
        """
        b = positive_finite("b", b)
        g = geometry
        return cls(b * g.tube_area / (oil.rho * g.piston_area**2), g, oil)

    @property
    def b(self) -> float:
        """Eq (14): ``b = rho l A1^2 / A2``, kg."""
        g = self.geometry
        return self.oil.rho * self.length * g.piston_area**2 / g.tube_area

    @property
    def c1(self) -> float:
        """Eq (21): ``0.03426 * 2 rho l A1 / sqrt(D_h R) * (A1/A2)^2``, N s^2/m^2."""
        g = self.geometry
        r = g.piston_area / g.tube_area
        return (0.03426 * 2 * self.oil.rho * self.length * g.piston_area
                / math.sqrt(g.tube_diameter * g.bend_radius) * r**2)

    @property
    def c2(self) -> float:
        """Eq (21): ``17.54 * 2 mu l A1 / D_h^2 * (A1/A2)``, N s/m."""
        g = self.geometry
        r = g.piston_area / g.tube_area
        return 17.54 * 2 * self.oil.mu * self.length * g.piston_area / g.tube_diameter**2 * r

    def params(self, f0: float = DEFAULT_F0) -> FluidParams:
        """Return the parasitic terms of this device.

        Parameters
        ----------
        f0 : float, default DEFAULT_F0
            Seal friction, N (30 N by default).

        Returns
        -------
        FluidParams
            ``c1`` and ``c2`` from eq (21) and the given ``f0``.
        """
        return FluidParams(self.c1, self.c2, f0)


def viscosity_from_table4(b: float, c2: float, geometry: HelixGeometry = HelixGeometry()) -> float:
    """Return the kinematic viscosity that eq (21) needs to give Table 4's ``c2/b``.

    From eqs (14) and (21), ``c2/b = 35.08 nu / D_h^2`` whatever the length.

    Parameters
    ----------
    b : float
        Inertance, kg.
    c2 : float
        Linear parasitic damping, N s/m.
    geometry : HelixGeometry, optional
        Supplies the hydraulic diameter ``D_h``; the paper's design by default.

    Returns
    -------
    float
        Kinematic viscosity ``nu``, m^2/s.

    Examples
    --------
    >>> from nonlinear.fluid_inerter import viscosity_from_table4
    >>> f"{viscosity_from_table4(800.0, 4.653e5):.3g}"  # Table 4, first row
    '0.000104'
    """
    return c2 / b * geometry.tube_diameter**2 / 35.08


def table4_params(b: float, f0: float = DEFAULT_F0) -> FluidParams:
    """Parasitic terms of the Table 4 row whose inertance is nearest to ``b`` (kg).

    Table 4 lists devices for b = 800, 471 and 361 kg, while Table 3's inerters are
    800/455, 800/800 and 343/445 kg (NOTES point 15): the paper evidently used the nearest
    device.  ``c1`` is taken in N s^2/m^2 (Table 4 prints "(Ns/m)^2").

    Parameters
    ----------
    b : float
        Inertance, kg.
    f0 : float, default DEFAULT_F0
        Seal friction, N (30 N by default).

    Returns
    -------
    FluidParams
        Table 4's ``c1`` (N s^2/m^2) and ``c2`` (N s/m) with the given ``f0``.
    """
    row = min(TABLE4, key=lambda r: abs(r[0] - b))
    return FluidParams(row[1], row[2], f0)


def fluid_for(suspension: Suspension | str, mode: str = "geometry",
              f0: float = DEFAULT_F0, *, c1: float | None = None,
              c2: float | None = None) -> dict:
    """Fluid parameters ``{(axle, inerter name): FluidParams}`` for every inerter of a design.

    Parameters
    ----------
    suspension : Suspension or str
        One design (a preset name: its Table 3 values); every element whose name starts
        with ``b`` is an inerter and gets a fluid device.
    mode : {"table4", "geometry"}
        ``"table4"``: the Table 4 row nearest each inerter's b (as the paper evidently
        did); ``"geometry"``: eqs (14) and (21) with the default oil and geometry, helix
        length chosen to give the inerter's own b.
    f0 : float
        Seal friction, N.
    c1, c2 : float, optional
        Values for every device instead of the derived ones (N s^2/m^2, N s/m); the ones
        not given keep their derived values.

    Returns
    -------
    dict
        ``(axle, inerter name) -> FluidParams`` with ``axle`` ``"front"`` or ``"rear"``;
        empty when neither strut has an inerter.

    Raises
    ------
    ValueError
        If ``mode`` is not one of :data:`FLUID_SETS`.

    See Also
    --------
    table4_params, FluidInerter.for_inertance

    Examples
    --------
    >>> from lti.network import Strut
    >>> from lti.suspension import Suspension
    >>> from nonlinear.fluid_inerter import fluid_for
    >>> front = Strut("k1 | (b - c)", {"k1": 2e4, "b": 800.0, "c": 1500.0})
    >>> rear = Strut("k1 | c", {"k1": 2e4, "c": 1500.0})
    >>> design = Suspension.of(front, rear)
    >>> for key, p in fluid_for(design, "table4").items():
    ...     print(key, p.c1, p.c2, p.f0)
    ('front', 'b') 2500.0 465300.0 30.0
    >>> p = fluid_for(design)["front", "b"]  # eqs (14) and (21)
    >>> f"{p.c1:.4g}", f"{p.c2:.4g}"
    ('2.623e+06', '2.064e+05')
    """
    if mode not in FLUID_SETS:
        raise InputError(f"fluid mode must be one of {', '.join(FLUID_SETS)}, got {mode!r}")
    s = as_suspension(suspension)
    out = {}
    for axle, strut in (("front", s.front), ("rear", s.rear)):
        for n, b in strut.as_dict().items():
            if n[0] == "b":
                p = (table4_params(b, f0) if mode == "table4"
                     else FluidInerter.for_inertance(b).params(f0))
                out[(axle, n)] = FluidParams(p.c1 if c1 is None else c1,
                                             p.c2 if c2 is None else c2, p.f0)
    return out
