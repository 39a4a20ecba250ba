"""A package's public names, imported on first use (PEP 562).

``import lti`` (and ``import nonlinear``) must stay instant: the command line installs its
interrupt handler before numpy loads.  So a package's ``__init__`` lists its public names
and the module that defines each, and :func:`lazy_exports` imports a name's module only
when the name is first used.

A public function may carry the name of its own submodule (``lti.pareto`` the function,
in ``lti/pareto.py``; ``lti.sweep``, ``lti.modes``, ``lti.event_metrics``,
``nonlinear.linearise``).  Python binds a submodule to its package's namespace when it is
first imported, which would make ``lti.pareto`` the module or the function depending on
what was imported first.  Here the function keeps the name in any order: the package's
module class refuses that binding for the names it exports.  The module itself stays
importable as always (``from lti.pareto import ParetoFront``; ``sys.modules``).
"""

from __future__ import annotations

import importlib
import sys
import types
from collections.abc import Callable, Mapping

__all__ = ["lazy_exports"]


class _Package(types.ModuleType):
    """A package module whose exported names are never rebound to its submodules."""

    _exports: Mapping[str, str] = {}

    def __setattr__(self, name: str, value: object) -> None:
        if isinstance(value, types.ModuleType) and name in self._exports \
                and value.__name__ == f"{self.__name__}.{name}":
            return  # the import system binding the submodule: the function keeps the name
        super().__setattr__(name, value)


def lazy_exports(
    package: str, exports: Mapping[str, str],
) -> tuple[Callable[[str], object], Callable[[], list[str]]]:
    """``(__getattr__, __dir__)`` of a package whose public names live in its submodules.

    Parameters
    ----------
    package : str
        The package's ``__name__``.
    exports : Mapping[str, str]
        Public name -> the submodule (relative to the package) that defines it.

    Returns
    -------
    (callable, callable)
        The module-level ``__getattr__`` (imports the name's module, caches the name in
        the package) and ``__dir__``.
    """
    module = sys.modules[package]
    module.__class__ = _Package
    vars(module)["_exports"] = dict(exports)
    namespace = vars(module)

    def __getattr__(name: str) -> object:
        where = exports.get(name)
        if where is None:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        value = getattr(importlib.import_module(f".{where}", package), name)
        namespace[name] = value
        return value

    def __dir__() -> list[str]:
        # the public names, the dunders and the submodules imported so far; not the
        # helpers of the package's own ``__init__`` (annotations, TYPE_CHECKING, ...)
        own = {n for n, v in namespace.items()
               if n.startswith("__") or isinstance(v, types.ModuleType)}
        return sorted(own | set(exports))

    return __getattr__, __dir__
