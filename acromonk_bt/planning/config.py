"""Trajectory-optimization settings, one YAML per behaviour, checked into a frozen dataclass."""

from __future__ import annotations

import math
from dataclasses import MISSING, asdict, dataclass, fields
from pathlib import Path, PurePosixPath
from typing import Any

import yaml

from acromonk_bt.errors import UsageError
from acromonk_bt.resources import resource_path

BEHAVIORS = ("ZB", "ZF", "BF", "FB")


@dataclass(frozen=True)
class TrajoptConfig:
    """Paper eq. (2): min W T + ∫ x'Qx + R u² dt s.t. dynamics, limits, ends, bar clearance,
    plus E ∫ u dq2 dt (the elbow's signed work, Table IV's energy) when ``energy_weight`` is set.

    Defaults are the authors' settings (hyperparameters_*.txt, paper Table II, Sec. III-C).
    """

    behavior: str
    x0: tuple[float, float, float, float]
    xf: tuple[float, float, float, float]
    time_weight: float  # W, cost per second
    # Durations of the straight-line initial guesses, each one start (the authors used one).
    initial_guess_durations_s: tuple[float, ...]
    state_weight_diag: tuple[float, float, float, float] = (0.0, 0.0, 1.0, 1.0)  # Q
    torque_weight: float = 100.0  # R
    # E, cost per J of the elbow's planned signed work ∫ u dq2 dt (the authors': 0). With the
    # ends fixed that work is the change of the robot's energy plus what the joints' damping
    # dissipates, so E trades joint speed (the dissipation ~ b dq^2) against T and u^2.
    energy_weight: float = 0.0
    state_limit: tuple[float, float, float, float] = (
        2.0943951023931953,
        2.8797932657906435,
        10.0,
        10.0,
    )
    torque_limit_nm: float = 3.0
    n_knots: int = 20
    # Bounds of each knot interval (the authors': at 20 knots T >= 1.9 s) ...
    min_time_step_s: float = 0.1
    max_time_step_s: float = 0.8
    # ... or of the whole duration, when set: the interval bounds are then these over
    # n_knots - 1, so that the knot count chooses the resolution and never the duration.
    min_duration_s: float | None = None
    max_duration_s: float | None = None
    zero_initial_torque: bool = True
    # Hold T at each guess's duration in the first stage: with W = 0 a free T runs to its
    # lower bound from any straight line, held durations reach other (cheaper) swings.
    hold_initial_guess_duration: bool = False
    ladder_spacing_m: float = 0.34  # support bar to the bar ahead (and behind, by default)
    # Support bar to the bar behind when it differs (an irregular ladder); None: as ahead.
    spacing_behind_m: float | None = None
    bar_clearance_m: float = 0.01  # the swing hook stays this far from the bar centres
    damping: bool = False  # plan with the URDF's joint damping (the authors planned without)
    # Per support arm, a start state replacing x0 (e.g. the release state the simulation
    # measures for that arm: the robot is asymmetric, so BR ends differently on each).
    x0_by_support: dict[str, tuple[float, float, float, float]] | None = None
    # Per support arm, an end state replacing xf (e.g. aimed higher where the scene
    # measures that arm's unactuated shoulder ending the swing behind the plan).
    xf_by_support: dict[str, tuple[float, float, float, float]] | None = None
    # When set, every point of the swing hook's shell (hooks.HookGeometry's capsules,
    # not only its groove) stays this far from the surface of both bars.
    hook_clearance_m: float | None = None
    # How much closer than x0 has it the shell may come to the bar x0 is at: the cap is x0's
    # own gap (a swing starts where it was released), so a release whose hook leaves the bar
    # almost tangentially must curve away from t = 0, u(0) = 0 fixing that curve (per-gap BF:
    # planning.retarget.for_gaps; 0: the shell never closer than at x0).
    release_shell_margin_m: float = 0.0
    # Per support arm, a plan in the plans folder (its sidecar's file name, e.g.
    # ``ZB.hook_1.yaml``, or a path under trajectories/ such as a ladder mission's
    # ``paper_ladder/BF.450-300mm.hook_1.yaml``) whose knots, their ends moved linearly onto
    # x0 and xf, start the full problem instead of the straight lines (for a solve they do
    # not bring to converge).
    initial_guess_plan_by_support: dict[str, str] | None = None
    # Start IPOPT from that plan with its barrier small and zero multipliers (its warm-start
    # options), so that the first iterations keep the plan's path round the bars; the default
    # barrier (mu 0.1) can walk the path through a bar (trajectories/BF.yaml).
    warm_start_from_plan: bool = False
    # Poses between two knots where the shell's clearance is imposed (evenly spaced).
    hook_checks_per_segment: int = 3

    def time_step_bounds_s(self) -> tuple[float, float]:
        """(lower, upper) bound of each knot interval h, s."""
        lo, hi = self.min_time_step_s, self.max_time_step_s
        if self.min_duration_s is not None:
            lo = self.min_duration_s / (self.n_knots - 1)
        if self.max_duration_s is not None:
            hi = self.max_duration_s / (self.n_knots - 1)
        return lo, hi

    def for_support(self, support: str) -> TrajoptConfig:
        """This config with x0 and xf for hanging from ``support`` (its x0_by_support and
        xf_by_support entries) and only that arm's initial_guess_plan_by_support entry."""
        key = str(getattr(support, "value", support))
        plans = self.initial_guess_plan_by_support or {}
        own_plan = {key: plans[key]} if key in plans else None
        if self.x0_by_support is None and self.xf_by_support is None and plans == (own_plan or {}):
            return self
        x0 = (self.x0_by_support or {}).get(key, self.x0)
        xf = (self.xf_by_support or {}).get(key, self.xf)
        return self.replace(
            x0=list(x0),
            xf=list(xf),
            x0_by_support=None,
            xf_by_support=None,
            initial_guess_plan_by_support=own_plan,
        )

    def to_dict(self) -> dict[str, Any]:
        """Plain YAML-ready values (tuples as lists)."""
        out = {k: list(v) if isinstance(v, tuple) else v for k, v in asdict(self).items()}
        for key in _PER_SUPPORT:
            if getattr(self, key) is not None:
                out[key] = {k: list(v) for k, v in getattr(self, key).items()}
        if self.initial_guess_plan_by_support is not None:
            out["initial_guess_plan_by_support"] = dict(self.initial_guess_plan_by_support)
        return out

    def replace(self, **changes: Any) -> TrajoptConfig:
        """A copy with some fields changed, checked like a loaded file."""
        return config_from_dict({**self.to_dict(), **changes}, "config")


_VECTORS = {"x0", "xf", "state_weight_diag", "state_limit"}
_PER_SUPPORT = ("x0_by_support", "xf_by_support")
_SUPPORTS = ("hook_1", "hook_2")
_REQUIRED = tuple(f.name for f in fields(TrajoptConfig) if f.default is MISSING)


def _number(where: str, key: str, value: Any) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise UsageError(where, f"key '{key}' = {value!r} is not a finite number")
    return float(value)


def _per_support(
    where: str, key: str, value: Any
) -> dict[str, tuple[float, float, float, float]] | None:
    """``x0_by_support`` or ``xf_by_support``: a mapping hook_1/hook_2 -> 4 numbers (or null)."""
    if value is None:
        return None
    if not isinstance(value, dict) or not set(value) <= set(_SUPPORTS):
        raise UsageError(
            where, f"key '{key}' = {value!r}", "a mapping of hook_1/hook_2 to 4 numbers"
        )
    out = {}
    for support, x in value.items():
        if not isinstance(x, list | tuple) or len(x) != 4:
            raise UsageError(where, f"key '{key}.{support}' = {x!r} is not 4 numbers")
        out[support] = tuple(_number(where, f"{key}.{support}", v) for v in x)
    return out


def _guess_plans(where: str, key: str, value: Any) -> dict[str, str] | None:
    """``initial_guess_plan_by_support``: a mapping hook_1/hook_2 -> a sidecar file name."""
    if value is None:
        return None
    if not isinstance(value, dict) or not set(value) <= set(_SUPPORTS):
        raise UsageError(
            where, f"key '{key}' = {value!r}", "a mapping of hook_1/hook_2 to a plan's .yaml"
        )
    for support, name in value.items():
        path = PurePosixPath(name) if isinstance(name, str) else None
        if path is None or path.is_absolute() or ".." in path.parts or path.suffix != ".yaml":
            raise UsageError(
                where,
                f"key '{key}.{support}' = {name!r} is not a sidecar file name",
                "e.g. ZB.hook_1.yaml or paper_ladder/BF.450-300mm.hook_1.yaml (looked up in "
                "the plans folder, then under trajectories/)",
            )
    return dict(value)


def config_from_dict(data: Any, where: str) -> TrajoptConfig:
    """Check a mapping (as read from YAML) and build the config; errors name the key."""
    if not isinstance(data, dict):
        raise UsageError(where, "expected a mapping of settings", "see trajectories/BF.yaml")
    names = {f.name: f for f in fields(TrajoptConfig)}
    unknown = sorted(set(data) - set(names))
    if unknown:
        raise UsageError(
            where, f"unknown key '{unknown[0]}'", "known keys: " + ", ".join(sorted(names))
        )
    missing = [k for k in _REQUIRED if k not in data]
    if missing:
        raise UsageError(where, f"missing key '{missing[0]}'")
    values: dict[str, Any] = {}
    for key, value in data.items():
        if key == "behavior":
            if value not in BEHAVIORS:
                raise UsageError(
                    where, f"key 'behavior' = {value!r}", "one of " + ", ".join(BEHAVIORS)
                )
            values[key] = value
        elif key == "initial_guess_durations_s":
            if not isinstance(value, list | tuple) or not value:
                raise UsageError(where, f"key '{key}' = {value!r} is not a list of durations")
            values[key] = tuple(_number(where, key, v) for v in value)
        elif key in _VECTORS:
            if not isinstance(value, list | tuple) or len(value) != 4:
                raise UsageError(where, f"key '{key}' = {value!r} is not a list of 4 numbers")
            values[key] = tuple(_number(where, key, v) for v in value)
        elif key in _PER_SUPPORT:
            values[key] = _per_support(where, key, value)
        elif key == "initial_guess_plan_by_support":
            values[key] = _guess_plans(where, key, value)
        elif key in ("hook_clearance_m", "spacing_behind_m", "min_duration_s", "max_duration_s"):
            values[key] = None if value is None else _number(where, key, value)
        elif key in (
            "zero_initial_torque",
            "damping",
            "hold_initial_guess_duration",
            "warm_start_from_plan",
        ):
            if not isinstance(value, bool):
                raise UsageError(where, f"key '{key}' = {value!r} is not true/false")
            values[key] = value
        elif key == "n_knots":
            if isinstance(value, bool) or not isinstance(value, int) or value < 3:
                raise UsageError(where, f"key 'n_knots' = {value!r}", "an integer >= 3")
            values[key] = value
        elif key == "hook_checks_per_segment":
            if isinstance(value, bool) or not isinstance(value, int) or value < 1:
                raise UsageError(where, f"key '{key}' = {value!r}", "an integer >= 1")
            values[key] = value
        else:
            values[key] = _number(where, key, value)
    config = TrajoptConfig(**values)
    _check_ranges(config, where)
    return config


def _check_ranges(c: TrajoptConfig, where: str) -> None:
    positive = {
        "torque_weight": c.torque_weight,
        "torque_limit_nm": c.torque_limit_nm,
        "min_time_step_s": c.min_time_step_s,
        "ladder_spacing_m": c.ladder_spacing_m,
        "bar_clearance_m": c.bar_clearance_m,
        "initial_guess_durations_s": min(c.initial_guess_durations_s),
    }
    for key, value in positive.items():
        if value <= 0.0:
            raise UsageError(where, f"key '{key}' = {value} must be positive")
    if c.time_weight < 0.0 or min(c.state_weight_diag) < 0.0 or c.energy_weight < 0.0:
        raise UsageError(
            where, "weights 'time_weight', 'state_weight_diag' and 'energy_weight' must be >= 0"
        )
    if min(c.state_limit) <= 0.0:
        raise UsageError(where, f"key 'state_limit' = {list(c.state_limit)} must be positive")
    if c.max_time_step_s < c.min_time_step_s:
        raise UsageError(
            where,
            f"key 'max_time_step_s' = {c.max_time_step_s} < min_time_step_s = {c.min_time_step_s}",
        )
    for key in ("min_duration_s", "max_duration_s"):
        value = getattr(c, key)
        if value is not None and value <= 0.0:
            raise UsageError(where, f"key '{key}' = {value} must be positive")
    lo, hi = c.time_step_bounds_s()
    if hi < lo:
        raise UsageError(
            where,
            f"the time-step bounds cross: {lo:.4g} s > {hi:.4g} s",
            "check min_duration_s/max_duration_s (or min/max_time_step_s)",
        )
    if c.spacing_behind_m is not None and c.spacing_behind_m <= 0.0:
        raise UsageError(where, f"key 'spacing_behind_m' = {c.spacing_behind_m} must be positive")
    if c.release_shell_margin_m < 0.0:
        raise UsageError(
            where, f"key 'release_shell_margin_m' = {c.release_shell_margin_m} is negative"
        )
    if c.hook_clearance_m is not None and c.hook_clearance_m < 0.0:
        raise UsageError(where, f"key 'hook_clearance_m' = {c.hook_clearance_m} is negative")
    per_support = [
        (f"{name}.{k}", v) for name in _PER_SUPPORT for k, v in (getattr(c, name) or {}).items()
    ]
    for key, x in (("x0", c.x0), ("xf", c.xf), *per_support):
        over = [i for i in range(4) if abs(x[i]) > c.state_limit[i]]
        if over:
            i = over[0]
            raise UsageError(
                where,
                f"key '{key}'[{i}] = {x[i]} is outside state_limit ±{c.state_limit[i]}",
                "widen state_limit or change the boundary state",
            )


def load_config(path: str | Path) -> TrajoptConfig:
    """Read one behaviour's YAML; a malformed file or key fails with a one-line message."""
    path = Path(path)
    if not path.is_file():
        raise UsageError(str(path), "no such configuration file", "see trajectories/*.yaml")
    try:
        data = yaml.safe_load(path.read_text())
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        line = f":{mark.line + 1}" if mark is not None else ""
        problem = getattr(exc, "problem", None) or type(exc).__name__
        raise UsageError(f"{path}{line}", f"not valid YAML ({problem})") from None
    return config_from_dict(data, str(path))


def default_config_path(behavior: str) -> Path:
    """The shipped configuration of ``behavior`` (``trajectories/<B>.yaml``)."""
    return resource_path("trajectories", f"{behavior}.yaml")


def authors_config_path(behavior: str) -> Path:
    """The authors' own settings of ``behavior`` (the benchmark anchor): the shipped file,
    unless the shipped plans needed changes (then ``trajectories/authors/<B>.yaml``)."""
    path = resource_path("trajectories", "authors", f"{behavior}.yaml")
    return path if path.is_file() else default_config_path(behavior)
