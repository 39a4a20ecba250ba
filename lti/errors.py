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

__all__ = ["InputError", "InputTypeError", "RunIncomplete"]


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
