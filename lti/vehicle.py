"""The half-car of the paper's Table 2, as a validated frozen dataclass."""

from __future__ import annotations

from dataclasses import dataclass, fields

from ._validate import positive_finite

__all__ = ["HalfCar", "DEFAULT_TIRE_STIFFNESS"]

#: Default tyre stiffness, N/m.  The paper gives none (NOTES point 6).  200 kN/m is the
#: value most often used for a passenger-car half-car with these masses (unsprung 40-45 kg,
#: wheel-hop near 11 Hz).  ``reports/reproduction.md`` shows how the tables move with it.
DEFAULT_TIRE_STIFFNESS = 200_000.0


@dataclass(frozen=True)
class HalfCar:
    """Half-car vehicle parameters (bounce + pitch, two unsprung masses, tyre springs).

    Defaults are the paper's Table 2; the tyre stiffness is our documented choice.

    Parameters
    ----------
    body_mass : float
        Sprung mass ``m_v``, kg.
    pitch_inertia : float
        Pitch moment of inertia ``I_v`` about the centre of gravity, kg m^2.
    front_unsprung_mass, rear_unsprung_mass : float
        ``m_f``, ``m_r``, kg.
    a, b : float
        Distance from the centre of gravity to the front and the rear axle, m.
    front_tire_stiffness, rear_tire_stiffness : float
        ``k_tf``, ``k_tr``, N/m.

    Raises
    ------
    ValueError
        If any field is not a positive finite number; the message names the field.

    Notes
    -----
    Units: SI throughout (kg, kg m^2, m, N/m).
    """

    body_mass: float = 690.0
    pitch_inertia: float = 1222.0
    front_unsprung_mass: float = 40.0
    rear_unsprung_mass: float = 45.0
    a: float = 1.3
    b: float = 1.5
    front_tire_stiffness: float = DEFAULT_TIRE_STIFFNESS
    rear_tire_stiffness: float = DEFAULT_TIRE_STIFFNESS

    def __post_init__(self) -> None:
        for f in fields(self):
            object.__setattr__(self, f.name, positive_finite(f.name, getattr(self, f.name)))

    @property
    def wheelbase(self) -> float:
        """``a + b``, m."""
        return self.a + self.b

    def with_tire_stiffness(self, kt: float) -> HalfCar:
        """Return a copy with both tyre stiffnesses set to ``kt`` (N/m)."""
        from dataclasses import replace

        return replace(self, front_tire_stiffness=kt, rear_tire_stiffness=kt)
