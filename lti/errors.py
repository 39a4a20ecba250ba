"""The errors a user can cause, in one hierarchy.

Everything a caller can get wrong (a value out of range, an unknown name, a missing or
hostile file, a design without a stationary response, a request no design meets) raises an
:class:`InputError`; a wrong type raises :class:`InputTypeError`, which is an
:class:`InputError` and a :class:`TypeError`. Both are ``ValueError``\\ s, so ``except
ValueError`` keeps working. A run that started and could not finish (lost workers) raises
:class:`RunIncomplete`.

The command line maps them to its exit statuses by type, not by where they were raised:
:class:`InputError` is 2 (bad input, one ``halfcar: error:`` line), :class:`RunIncomplete`
is 1; any other exception reaching it is a bug of ours and says so. ``tests/test_errors.py``
fails on a bare ``raise ValueError(...)`` or ``raise TypeError(...)`` in ``lti/`` or
``nonlinear/``.

Examples
--------
>>> from lti.errors import InputError, InputTypeError
>>> issubclass(InputTypeError, InputError) and issubclass(InputTypeError, TypeError)
True
>>> issubclass(InputError, ValueError)
True
"""

from __future__ import annotations

__all__ = ["InputError", "InputTypeError", "RunIncomplete", "count_text", "echo", "MAX_ECHO"]

#: Digits up to which :func:`count_text` writes a count in full.
COUNT_DIGITS = 12
#: Longest piece of user text (an option's value, a profile item) echoed in a message.
MAX_ECHO = 60


class InputError(ValueError):
    """A request a user can get wrong (the command line exits 2).

    The message names the parameter, the rule and the value.
    """


class InputTypeError(InputError, TypeError):
    """An argument of the wrong type: an :class:`InputError` and a :class:`TypeError`."""


class RunIncomplete(RuntimeError):
    """A run that started and could not finish (the command line exits 1).

    Lost workers or a stalled pool; the message says what was kept.
    """


def count_text(n: int | float) -> str:
    """Write a count (steps, samples) for a message, readably however large.

    In full up to :data:`COUNT_DIGITS` digits, else with two significant digits
    (``5.0e+302``), so that no message holds a 300-digit number that an error line would
    have to cut.

    Parameters
    ----------
    n : int or float
        The count; a float is rounded to a whole number (a non-finite one is written as
        Python writes it).

    Returns
    -------
    str
        The count as text.

    Examples
    --------
    >>> from lti.errors import count_text
    >>> count_text(1303797294), count_text(5 * 10**302), count_text(2.5e15)
    ('1303797294', '5.0e+302', '2.5e+15')
    """
    from decimal import Decimal  # lazy: only for a message

    if isinstance(n, float) and n != n or n in (float("inf"), float("-inf")):
        return str(n)
    n = int(round(n))
    if len(str(abs(n))) <= COUNT_DIGITS:
        return str(n)
    return f"{Decimal(n):.1e}"


def echo(text: object) -> str:
    """Quote a piece of user text for a message, cut beyond :data:`MAX_ECHO` characters.

    Parameters
    ----------
    text : object
        What the user typed (shown as a string).

    Returns
    -------
    str
        Its ``repr``, of at most :data:`MAX_ECHO` characters of the text and ``...``.

    Examples
    --------
    >>> from lti.errors import echo
    >>> echo("B@13.9"), echo("x" * 70)[-6:]
    ("'B@13.9'", "x...'")
    """
    text = str(text)
    return repr(text if len(text) <= MAX_ECHO else text[:MAX_ECHO] + "...")
