"""Run policy of the command line: how long a request may take before it is refused.

The library estimates (:class:`lti.budget.Estimate`, from a short measurement on the
spot) and reports the estimate to an ``on_estimate`` callback before the long work; it
never refuses because a request is long or the machine busy.  The command line decides
here: beyond :data:`lti.budget.MAX_SECONDS` it refuses, unless ``--force``
(:func:`refuse`, raising :class:`BudgetExceeded`, exit status 2).
"""

from __future__ import annotations

from lti.budget import Estimate
from lti.errors import InputError, InputTypeError

__all__ = ["BudgetExceeded", "refuse", "refuser"]


class BudgetExceeded(InputError):
    """A request whose estimate exceeds its limit; ``estimate`` holds the numbers.

    The message says ``force=True``; the command line rephrases it from :attr:`estimate`.

    Parameters
    ----------
    estimate : Estimate
        The refused estimate (kept as :attr:`estimate`).
    advice : str
        What the caller could do instead, e.g. ``"use fewer particles"`` (kept as
        :attr:`advice`); empty for none.
    """

    def __init__(self, estimate: Estimate, advice: str = ""):
        self.estimate = estimate
        self.advice = advice
        limit = (f"{estimate.limit:g} s" if estimate.unit == "s"
                 else f"{estimate.limit:g} {estimate.unit}")
        super().__init__(f"{estimate.what} would {estimate.verb} {estimate.describe()}, "
                         "more than the "
                         f"limit of {limit}: {advice + ', or ' if advice else ''}pass "
                         "force=True to start anyway")


def refuse(estimate: Estimate, force: bool, advice: str = "") -> Estimate:
    """Raise :class:`BudgetExceeded` if ``estimate`` is beyond its limit and not ``force``.

    Parameters
    ----------
    estimate : Estimate
        The predicted cost and its limit.
    force : bool
        Start anyway, whatever the estimate.
    advice : str
        Added to the refusal's message: what the caller could do instead.

    Returns
    -------
    Estimate
        ``estimate`` itself, so that a caller can report it.

    Raises
    ------
    TypeError
        If ``force`` is not a bool.
    BudgetExceeded
        If the estimate is beyond its limit and ``force`` is false.

    Examples
    --------
    >>> from lti.app.policy import BudgetExceeded, refuse
    >>> from lti.budget import Estimate
    >>> refuse(Estimate("this run", 5.0), force=False).value
    5.0
    >>> try:
    ...     refuse(Estimate("this run", 5000.0), force=False)
    ... except BudgetExceeded as exc:
    ...     print(exc)  # doctest: +ELLIPSIS
    this run would take about 5000 s on 1 worker(s), more than the limit of 600 s: ...
    """
    if not isinstance(force, bool):
        raise InputTypeError(f"force must be True or False, got {force!r}")
    if estimate.exceeded and not force:
        raise BudgetExceeded(estimate, advice)
    return estimate


def refuser(force: bool, advice: str = "", report=None):
    """An ``on_estimate`` callback for a library verb: report the estimate, then refuse it
    (:func:`refuse`) unless ``force``.

    Parameters
    ----------
    force : bool
        Start anyway, whatever the estimate (``--force``).
    advice : str
        Added to the refusal's message.
    report : callable, optional
        Called with the estimate first (e.g. to print it on stderr).

    Returns
    -------
    callable
        ``on_estimate(estimate)``.
    """
    if not isinstance(force, bool):
        raise InputTypeError(f"force must be True or False, got {force!r}")

    def on_estimate(estimate: Estimate) -> None:
        if report is not None:
            report(estimate)
        refuse(estimate, force, advice)

    return on_estimate
