"""The ladder: horizontal bars the robot brachiates along, as planar (y, z) circles."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from acromonk_bt.errors import UsageError

# The authors' bar ("stick" in their URDF): 0.062168 kg, ixx = 4.4463e-6 kg m^2 about its
# axis; a solid cylinder has ixx = m r^2 / 2, so r = sqrt(2 * 4.4463e-6 / 0.062168) = 0.012 m.
DEFAULT_BAR_RADIUS_M = 0.012
DEFAULT_SPACING_M = 0.34  # the paper's experiments (Sec. V)
MIN_SPACING_M = 0.22  # the paper's release/catch heuristics work over 0.22..0.58 m
MAX_SPACING_M = 0.58


@dataclass(frozen=True)
class Ladder:
    """Bar centres along y (forward), all at height ``height_m``, all of radius ``radius_m``.

    Irregular spacings are allowed; bars must be sorted and must not overlap.
    """

    bar_positions_m: tuple[float, ...]
    radius_m: float = DEFAULT_BAR_RADIUS_M
    height_m: float = 0.0
    where: str = "ladder"  # names the source in error messages (a file, an option)

    def __post_init__(self) -> None:
        object.__setattr__(self, "bar_positions_m", tuple(float(y) for y in self.bar_positions_m))
        if not np.isfinite(self.radius_m) or self.radius_m <= 0.0:
            raise UsageError(
                self.where, f"bar radius {self.radius_m} m is not positive", "use e.g. 0.012"
            )
        if len(self.bar_positions_m) < 1:
            raise UsageError(self.where, "a ladder needs at least one bar")
        for a, b in zip(self.bar_positions_m, self.bar_positions_m[1:], strict=False):
            if b - a <= 2.0 * self.radius_m:
                raise UsageError(
                    self.where,
                    f"bars at {a:.3f} m and {b:.3f} m overlap or are out of order "
                    f"(radius {self.radius_m:.3f} m)",
                    "list bar positions in increasing order, more than two radii apart",
                )

    @classmethod
    def uniform(
        cls,
        n_bars: int = 6,
        spacing_m: float = DEFAULT_SPACING_M,
        radius_m: float = DEFAULT_BAR_RADIUS_M,
        height_m: float = 0.0,
    ) -> Ladder:
        """``n_bars`` bars ``spacing_m`` apart, the first at y = 0 (default: the paper's six)."""
        if n_bars < 1:
            raise UsageError("ladder", f"n_bars = {n_bars}", "use at least one bar")
        return cls(tuple(i * spacing_m for i in range(n_bars)), radius_m, height_m)

    @property
    def n_bars(self) -> int:
        return len(self.bar_positions_m)

    def spacings_m(self) -> np.ndarray:
        """Distance from each bar to the next, shape (n_bars - 1,)."""
        return np.diff(np.asarray(self.bar_positions_m))

    def bar_yz(self, index: int) -> np.ndarray:
        """Planar centre (y, z) of bar ``index``."""
        if not 0 <= index < self.n_bars:
            raise IndexError(f"bar {index} is not on a ladder of {self.n_bars} bars")
        return np.array([self.bar_positions_m[index], self.height_m])

    def check_span(self, reach_m: float) -> None:
        """Refuse spacings beyond ``reach_m``, the robot's largest hook-to-hook distance."""
        for i, gap in enumerate(self.spacings_m()):
            if gap > reach_m:
                raise UsageError(
                    self.where,
                    f"bars {i} and {i + 1} are {gap:.3f} m apart; the robot spans at most "
                    f"{reach_m:.3f} m",
                    f"keep spacings within {MIN_SPACING_M}..{MAX_SPACING_M} m",
                )
