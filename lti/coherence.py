"""The coherence of the left and the right road track, and its rational shaping filters.

Two wheel tracks ``t`` m apart follow the same ISO 8608 grade (eq 22); how alike they are
at wavenumber ``n`` (cycle/m) is their coherence ``gamma(n)``, the cross-spectrum over the
spectrum (real: neither track leads).  Three models (:data:`MODELS`):

``identical``
    ``gamma = 1``: both tracks the same road (the half car's assumption).
``independent``
    ``gamma = 0``.
``constant``
    ``gamma = value`` at every wavenumber, ``-1 <= value <= 1`` (a what-if between the
    two limits; :meth:`Coherence.parse` takes it as a number, ``"0.5"``).
``isotropic``
    ``gamma(n) = x K_1(x)``, ``x = 2 pi n t``: the coherence of an isotropic random surface
    whose profiles have the spectrum ``n^-2`` of eq (22) (Dodds & Robson, "The description
    of road surface roughness", J. Sound Vib. 31(2), 1973, 175-183, on isotropy; Robson,
    "Road surface description and vehicle response", Int. J. Vehicle Design 1(1), 1979).
    Derivation: an isotropic surface whose profiles have ``G(n) ~ n^-w`` has the 2-D
    spectrum ``S(kappa) ~ kappa^-(w+1)``; the cross-spectrum of two parallel profiles ``t``
    apart is ``int S(sqrt(n^2 + m^2)) cos(2 pi m t) dm``, which for ``w = 2`` is
    ``G(n) x K_1(x)`` (``tests/test_coherence.py`` integrates it numerically).  Measured
    roads are less coherent across than along (Bogsjö's thesis), so this is the upper end
    of real roads' coherence.  The eq (22) cut-off ``n1`` is left out of ``gamma``.

With ``left = s + a`` and ``right = s - a`` for independent symmetric and antisymmetric
parts of spectra ``G (1 + gamma)/2`` and ``G (1 - gamma)/2``, each track keeps ``G`` and
their cross-spectrum is ``gamma G``.  The parts are the road's shaping filter (eq 23)
followed by :func:`shaping_filters`: rational in ``s t / v`` (speed ``v``), so the RMS stays
exact by Lyapunov equations.  For the isotropic model the antisymmetric filter is a
four-pole fit of ``(1 - x K_1(x))/2`` (:data:`ISOTROPIC_ZEROS`, :data:`ISOTROPIC_POLES`)
and the symmetric one its spectral complement, so that ``|H_s|^2 + |H_a|^2 = 1`` exactly
(each track's spectrum is eq 22's) and only the coherence carries the fit's error:
:data:`ISOTROPIC_FIT_ERROR` in ``gamma``, :data:`ISOTROPIC_ANTISYMMETRIC_ERROR` relative in
the antisymmetric part (what rolls the car) for ``x >= 0.1``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from .errors import InputError, InputTypeError

__all__ = ["MODELS", "DEFAULT", "Coherence", "ISOTROPIC_ZEROS",
           "ISOTROPIC_POLES", "ISOTROPIC_FIT_ERROR",
           "ISOTROPIC_ANTISYMMETRIC_ERROR", "shaping_filters"]

#: The coherence models.
MODELS = ("identical", "independent", "isotropic", "constant")
#: The full car's coherence when none is given: real roads' upper end (the identical
#: tracks of the half car cannot roll it).
DEFAULT = "isotropic"
#: Zeros (besides the one at 0) and poles of the antisymmetric filter of the isotropic model,
#: in ``x = s t / v``: a least-squares fit of ``|H_a(j x)|^2`` to ``R_a = (1 - x K_1(x))/2``
#: on 600 log-spaced ``x`` from 1e-3 to 1e3, residuals ``(|H_a|^2 - R_a)/(R_a + 0.01)``
#: (relative where the antisymmetric part matters, absolute where it vanishes; best of 30
#: starts), rounded to 6 digits.  Four poles: three gave 2.6 % in ``R_a`` above ``x = 0.3``.
ISOTROPIC_ZEROS = (0.125206, 0.763695, 5.218202)
ISOTROPIC_POLES = (0.090617, 0.477158, 1.644416, 4.895958)
#: The fit's largest error in the coherence, ``max |gamma_fit - x K_1(x)|`` over ``x`` from
#: 1e-6 to 1e6 (measured 0.00425; ``tests/test_coherence.py`` checks it).
ISOTROPIC_FIT_ERROR = 0.0043
#: The fit's largest relative error in the antisymmetric spectrum ``(1 - gamma)/2`` for
#: ``x >= 0.1`` (wavelengths up to ``20 pi t``, 94 m on a 1.5 m track; measured 0.0077).
ISOTROPIC_ANTISYMMETRIC_ERROR = 0.008


@dataclass(frozen=True)
class Coherence:
    """A model of the coherence of the left and the right track (:data:`MODELS`).

    Parameters
    ----------
    model : {"identical", "independent", "isotropic", "constant"}
        The model.
    value : float, optional
        The constant model's ``gamma``, ``-1 <= value <= 1`` (only with ``"constant"``).

    Examples
    --------
    >>> from lti.coherence import Coherence
    >>> round(float(Coherence("isotropic").gamma(0.1, track=1.5)), 3)  # 10 m waves
    0.626
    """

    model: str = "identical"
    value: float | None = None

    def __post_init__(self) -> None:
        if not isinstance(self.model, str):
            raise InputTypeError(f"model must be a str, one of {', '.join(MODELS)}, got "
                                 f"{type(self.model).__name__}")
        if self.model not in MODELS:
            raise InputError(f"model must be one of {', '.join(MODELS)}, got "
                             f"{self.model[:40]!r}")
        if self.model != "constant":
            if self.value is not None:
                raise InputError(f"value is the constant model's coherence; the "
                                 f"{self.model} model takes none, got {self.value!r}")
            return
        v = self.value
        if isinstance(v, bool) or not isinstance(v, (int, float, np.floating)):
            raise InputTypeError(f"value must be a number between -1 and 1, got {v!r}")
        if not -1.0 <= float(v) <= 1.0:  # NaN fails too
            raise InputError(f"the coherence must lie between -1 and 1, got {float(v)!r}")
        object.__setattr__(self, "value", float(v))

    @classmethod
    def parse(cls, text: str | Coherence | None) -> Coherence:
        """A coherence from its model's name or a number (the constant model).

        Parameters
        ----------
        text : str, Coherence or None
            ``"identical"``, ``"independent"``, ``"isotropic"`` or a number between -1
            and 1 (``"0.5"``); a Coherence as is; None gives the full car's default,
            :data:`DEFAULT`.

        Returns
        -------
        Coherence
            The model.

        Raises
        ------
        ValueError
            For another name or a number outside [-1, 1].
        """
        if text is None:
            return cls(DEFAULT)
        if isinstance(text, Coherence):
            return text
        if not isinstance(text, str):
            raise InputTypeError(f"coherence must be a model's name or a number, got {text!r}")
        word = text.strip().lower()
        if word in MODELS and word != "constant":
            return cls(word)
        try:
            value = float(word)
        except ValueError:
            raise InputError(f"coherence must be one of identical, independent, isotropic or "
                             f"a number between -1 and 1, got {text[:40]!r}") from None
        return cls("constant", value)

    def __str__(self) -> str:
        return f"constant {self.value!r}" if self.model == "constant" else self.model

    def gamma(self, n: npt.ArrayLike, track: float) -> np.ndarray:
        """The coherence at wavenumbers ``n``.

        Parameters
        ----------
        n : array_like
            Wavenumbers, cycle/m (non-negative).
        track : float
            The tracks' distance, m.

        Returns
        -------
        ndarray
            ``gamma(n)``, between 0 and 1.
        """
        n = np.asarray(n, dtype=float)
        if self.model == "identical":
            return np.ones_like(n)
        if self.model == "independent":
            return np.zeros_like(n)
        if self.model == "constant":
            return np.full_like(n, self.value)
        from scipy.special import k1  # lazy: only the isotropic model needs scipy

        x = 2 * np.pi * n * _positive("track", track)
        with np.errstate(invalid="ignore"):
            return np.where(x > 0, x * k1(np.where(x > 0, x, 1.0)), 1.0)


def _positive(name: str, value: float) -> float:
    v = float(value)
    if not (np.isfinite(v) and v > 0):
        raise InputError(f"{name} must be a positive number of metres, got {value!r}")
    return v


def _complement(zeros, poles) -> np.ndarray:
    """The monic numerator ``f`` with ``|f|^2 = |d|^2 - |s g / sqrt 2|^2`` on ``s = j w``:
    the antisymmetric filter ``s g / (sqrt 2 d)``'s spectral complement over ``d``."""
    d = np.poly(-np.asarray(poles))
    g = np.poly(-np.asarray(zeros))
    num = np.polymul([1.0, 0.0], g) / np.sqrt(2)

    def mirror(p):  # p(-s)
        return p * (-1.0) ** np.arange(len(p) - 1, -1, -1)
    even = np.polysub(np.polymul(d, mirror(d)), np.polymul(num, mirror(num)))
    roots = np.roots(even)
    lhp = roots[roots.real < 0]
    on_axis = np.abs(roots.real) <= 1e-9 * np.abs(roots)
    if on_axis.any() or len(lhp) != len(poles):  # |H_a| reached 1 somewhere
        raise InputError("the antisymmetric filter's spectrum reaches 1: no symmetric "
                         "complement")
    f = np.real(np.poly(lhp))
    return f * np.sqrt(abs(even[0]))  # the leading coefficient of |f|^2


def shaping_filters(coherence: Coherence, track: float,
                    speed: float) -> tuple[tuple[np.ndarray, np.ndarray],
                                           tuple[np.ndarray, np.ndarray]]:
    """The symmetric and the antisymmetric part's filters, after the road's (eq 23).

    Parameters
    ----------
    coherence : Coherence
        The model.
    track : float
        The tracks' distance, m.
    speed : float
        Forward speed, m/s.

    Returns
    -------
    (num_s, den_s), (num_a, den_a) : tuple of ndarray
        Transfer functions in ``s`` (rad/s), highest power first: ``|H_s|^2 = (1 +
        gamma)/2`` and ``|H_a|^2 = (1 - gamma)/2`` on ``s = j 2 pi n v``, exactly for the
        identical and independent models and to :data:`ISOTROPIC_FIT_ERROR` in ``gamma``
        for the isotropic one, with ``|H_s|^2 + |H_a|^2 = 1`` exactly.
    """
    if not isinstance(coherence, Coherence):
        raise InputTypeError(f"coherence must be a Coherence, got {type(coherence).__name__}")
    t, v = _positive("track", track), float(speed)
    if not (np.isfinite(v) and v > 0):
        raise InputError(f"speed must be a positive number of m/s, got {speed!r}")
    if coherence.model == "identical":
        return (np.array([1.0]), np.array([1.0])), (np.array([0.0]), np.array([1.0]))
    if coherence.model == "independent":
        h = np.array([np.sqrt(0.5)])
        return (h, np.array([1.0])), (h.copy(), np.array([1.0]))
    if coherence.model == "constant":
        g = float(coherence.value or 0.0)  # set for the constant model (__post_init__)
        return ((np.array([np.sqrt((1 + g) / 2)]), np.array([1.0])),
                (np.array([np.sqrt((1 - g) / 2)]), np.array([1.0])))
    scale = v / t  # x = s t / v: a root r in x is r v / t in s
    zeros = np.array(ISOTROPIC_ZEROS) * scale
    poles = np.array(ISOTROPIC_POLES) * scale
    den = np.poly(-poles)
    num_a = np.polymul([1.0, 0.0], np.poly(-zeros)) / np.sqrt(2)
    return (_complement(zeros, poles), den), (num_a, den.copy())
