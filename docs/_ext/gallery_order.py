"""The gallery's reading order (``sphinx_gallery_conf["within_subsection_order"]``).

From a first script on your own car to the searches, the fluid inerter and the events;
an example not listed here comes after these, by file name.
"""

from __future__ import annotations

__all__ = ["ORDER", "ReadingOrder"]

#: The examples in reading order.
ORDER = ("plot_your_own_car.py", "plot_real_car.py",
         "plot_which_network.py", "plot_pareto_front.py",
         "plot_operating_profile.py", "plot_fluid_inerter.py", "plot_speed_bump.py")


class ReadingOrder:
    """Sort key of sphinx-gallery: the position in :data:`ORDER`, then the file name."""

    def __init__(self, src_dir: str) -> None:
        self.src_dir = src_dir

    def __call__(self, filename: str) -> tuple[int, str]:
        return (ORDER.index(filename) if filename in ORDER else len(ORDER), filename)

    def __repr__(self) -> str:  # sphinx-gallery compares configurations by repr
        return "ReadingOrder"
