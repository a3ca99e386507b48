"""The Monte Carlo campaign's scenarios: the paper's hardware tests (Sec. V) and sweeps in the
style of the double-pendulum robustness benchmark, each a frozen description of one trial's
world. ``acromonk bench --list`` prints them."""

from __future__ import annotations

import functools
from dataclasses import dataclass, replace

from acromonk_bt.errors import UsageError

# Paper Sec. III-B: trial spread of the state at the release transitions.
SIGMA_BR0 = (0.03, 0.03, 0.08, 0.11)
SIGMA_FR0 = (0.03, 0.002, 0.42, 0.72)
SENSOR_NOISE_STD = 0.025  # paper Sec. III-D (RL training), on every state observation
BOX_SIZE_M = (0.13, 0.08, 0.28)
BOX_MASS_KG = 0.16
ADDED_MASS_KG = 0.2
ADDED_MASS_DISTANCE_M = 0.157  # mid swing arm: the paper does not say where the weight sat
MODEL_PARAMETERS = ("arm_1_mass", "arm_2_mass", "damping")
STATE_MISSIONS = ("bf_from_br0", "fb_from_fr0")  # built in code: no file, no own timeout
# A push's random time after the start on the single swing: during BR and the BF swing.
IMPULSE_WINDOW_S = (0.3, 2.0)


@dataclass(frozen=True)
class TreeMission:
    """A shipped mission file a scenario flies: its ladder's bar count, how many bars it
    must advance, and the span of its flight a push's random time covers."""

    n_bars: int
    bars_to_advance: int
    impulse_window_s: tuple[float, float]


# The multi-bar missions' unperturbed flights on the 1.9 s BF plans (pd and tvlqr, seeds
# 0-9, docs/eval.md): forward_5x 11.40-11.48 s, forward_5x_flow 10.19-10.74 s. A push's
# window is the whole flight, ended a little before it (the last landing's end check),
# so that every push lands while the tree still flies (with the 4.4 s plans' 30 s and 22 s
# windows more than half the pushes came after the mission had ended).
TREE_MISSIONS = {
    "single_bf": TreeMission(4, 1, IMPULSE_WINDOW_S),
    "forward_5x": TreeMission(7, 5, (0.3, 11.0)),
    "forward_5x_flow": TreeMission(7, 5, (0.3, 10.0)),
}
MISSIONS = (*TREE_MISSIONS, *STATE_MISSIONS)
# the missions ``acromonk bench --mission`` flies the scenarios on
BENCH_MISSIONS = tuple(m for m in TREE_MISSIONS if TREE_MISSIONS[m].bars_to_advance > 1)


@dataclass(frozen=True)
class Scenario:
    """One trial's world, apart from the seed.

    ``level`` is the perturbation size in ``unit`` for the plots of its ``family``.
    ``model_error`` = (parameter, e): the controller's value is the plant's times (1 + e).
    ``stochastic`` False: every seed gives the same trial, so a campaign runs it once.
    ``initial_sigma``: noise on a state mission's start; ``swing_start_sigma``: noise added
    to the plant's pinned state at the first tick of every BF swing of a tree mission.
    ``impulse_window_s``: the span (s after the start) of the push's random time.
    ``max_time_s`` None: the mission file's own timeout (a tree that slows down must not
    turn into a bench timeout; a copied limit went stale when forward_5x grew to 31 s).
    """

    name: str
    family: str
    mission: str = "single_bf"
    level: float = 0.0
    unit: str = ""
    stochastic: bool = False
    max_time_s: float | None = 8.0
    initial_sigma: tuple[float, float, float, float] | None = None
    sensor_std: float = 0.0
    added_mass_kg: float = 0.0
    box: bool = False
    model_error: tuple[str, float] | None = None
    torque_noise_std_nm: float = 0.0
    torque_lag_s: float = 0.0
    delay_s: float = 0.0
    impulse_ns: float = 0.0
    impulse_window_s: tuple[float, float] = IMPULSE_WINDOW_S
    swing_start_sigma: tuple[float, float, float, float] | None = None
    spacing_m: float = 0.34
    description: str = ""

    def __post_init__(self) -> None:
        if self.mission not in MISSIONS:
            raise ValueError(f"scenario {self.name}: unknown mission {self.mission!r}")
        if self.model_error is not None and self.model_error[0] not in MODEL_PARAMETERS:
            raise ValueError(f"scenario {self.name}: unknown model parameter")
        if self.max_time_s is None and self.mission in STATE_MISSIONS:
            raise ValueError(f"scenario {self.name}: {self.mission} needs a max_time_s")
        if self.swing_start_sigma is not None and self.mission in STATE_MISSIONS:
            raise ValueError(f"scenario {self.name}: a state mission's noise is initial_sigma")


# The paper's numbers for comparison, per scenario and controller (success counts, Sec. V).
PAPER_SUCCESS = {
    "nominal_bf": {"pd": "5/5", "tvlqr": "5/5", "rl": "5/5"},
    "nominal_5x": {"pd": "100 %", "tvlqr": "100 %", "rl": "10 %"},
    "box": {"pd": "5/5", "tvlqr": "4/5", "rl": "1/5"},
    "added_mass_200g": {"pd": "5/5", "tvlqr": "0/5", "rl": "0/5"},
}
# Table IV (robot), per column and controller: the 5x run's max |tau| and "Average RMS
# Error" (metrics.JointErrors: the paper_rms_* keys of a trial row), energy J, duration s
# and success of the 5x run and of a single swing (5 trials, Sec. V).
PAPER_TABLE_IV = {
    "5x": {
        "pd": {
            "max_torque_nm": 3.506,
            "paper_rms_pos_rad": 0.119,
            "paper_rms_vel_rad_s": 0.682,
            "paper_rms_torque_nm": 0.709,
            "energy_j": 8.939,
            "duration_s": 11.322,
            "success": "100 %",
        },
        "tvlqr": {
            "max_torque_nm": 3.231,
            "paper_rms_pos_rad": 0.163,
            "paper_rms_vel_rad_s": 0.952,
            "paper_rms_torque_nm": 0.430,
            "energy_j": 8.640,
            "duration_s": 12.592,
            "success": "100 %",
        },
        "rl": {"max_torque_nm": 3.55, "energy_j": 6.995, "duration_s": 15.310, "success": "10 %"},
    },
    # The single swing's duration is the swing's, not a whole trial's: 1.944 s for PD and
    # TVLQR alike, their plan's length (BF_tvlqr_1x.csv: the rows that track the plan span
    # 1.939 s of the log's 2.439 s, BR and the catch the rest).
    "single": {
        "pd": {"energy_j": 1.645, "swing_duration_s": 1.944, "success": "100 %"},
        "tvlqr": {"energy_j": 1.556, "swing_duration_s": 1.944, "success": "100 %"},
        "rl": {"energy_j": 1.167, "swing_duration_s": 1.894, "success": "100 %"},
    },
}
# The campaign's scenario of each Table IV column. The single swing is issue 16's: BF from
# the scene's release state (the plan's x0, BF.yaml x0_by_support) with sigma_BR0 noise.
TABLE_IV_SCENARIOS = {"single": "initial_noise_br0", "5x": "nominal_5x"}
# Scenarios whose report rows show the robot's values of a column beside their own.
PAPER_COLUMN_OF = {"nominal_bf": "single", **{v: k for k, v in TABLE_IV_SCENARIOS.items()}}


def paper_value(scenario: str, controller: str, key: str) -> float | str | None:
    """The robot's Table IV value of ``key`` for ``scenario``'s column, if the paper has one."""
    column = PAPER_COLUMN_OF.get(scenario)
    return PAPER_TABLE_IV.get(column, {}).get(controller, {}).get(key) if column else None


def _sweep(
    family: str, unit: str, levels: tuple[float, ...], what: str, **fields
) -> list[Scenario]:
    """One scenario per level; ``fields`` maps a Scenario field to a function of the level,
    ``what`` is the description with ``{level}`` in it."""
    out = []
    for level in levels:
        values = {k: f(level) for k, f in fields.items()}
        name = f"{family}_{level:g}".replace("-", "m").replace(".", "p")
        text = what.format(level=f"{level:+g}" if unit == "%" else f"{level:g}")
        out.append(
            Scenario(name=name, family=family, level=level, unit=unit, description=text, **values)
        )
    return out


def default_scenarios() -> list[Scenario]:
    """Every scenario of ``acromonk bench``, in report order."""
    scenarios = [
        Scenario("nominal_bf", "nominal", description="one BR -> BF -> FC from B"),
        Scenario(
            "nominal_5x",
            "nominal",
            mission="forward_5x",
            max_time_s=None,
            description="five forward brachiations (Table IV)",
        ),
        Scenario(
            "initial_noise_br0",
            "initial_noise",
            mission="bf_from_br0",
            stochastic=True,
            initial_sigma=SIGMA_BR0,
            description="BF (hold 0.4 s) from the scene's release (plan start) + N(0, sigma_BR0)",
        ),
        Scenario(
            "initial_noise_fr0",
            "initial_noise",
            mission="fb_from_fr0",
            stochastic=True,
            initial_sigma=SIGMA_FR0,
            description="FB from the plan's start + N(0, sigma_FR0)",
        ),
        Scenario(
            "sensor_noise",
            "sensor_noise",
            level=SENSOR_NOISE_STD,
            stochastic=True,
            sensor_std=SENSOR_NOISE_STD,
            description="sigma 0.025 on encoder, gyro and attitude",
        ),
        Scenario(
            "added_mass_200g",
            "added_mass",
            level=ADDED_MASS_KG,
            unit="kg",
            added_mass_kg=ADDED_MASS_KG,
            description="200 g mid swing arm",
        ),
        Scenario(
            "box", "box", box=True, description="13 x 8 x 28 cm, 160 g box under the target bar"
        ),
    ]
    for parameter in MODEL_PARAMETERS:
        scenarios += _sweep(
            f"model_{parameter}",
            "%",
            (-25.0, -10.0, 10.0, 25.0),
            f"the controller's {parameter.replace('_', ' ')} is {{level}} % off the plant's",
            model_error=lambda e, p=parameter: (p, e / 100.0),
        )
    scenarios += _sweep(
        "torque_noise",
        "N m",
        (0.05, 0.1, 0.2, 0.5),
        "white noise of std {level} N m on the applied torque, per tick",
        torque_noise_std_nm=lambda s: s,
        stochastic=lambda s: True,
    )
    scenarios += _sweep(
        "torque_lag",
        "ms",
        (5.0, 10.0, 20.0, 40.0),
        "first-order torque response, time constant {level} ms",
        torque_lag_s=lambda s: s / 1e3,
    )
    scenarios += _sweep(
        "delay",
        "ms",
        (10.0, 20.0, 30.0, 40.0),
        "every reading arrives {level} ms late",
        delay_s=lambda s: s / 1e3,
    )
    scenarios += _sweep(
        "impulse",
        "N s",
        (0.05, 0.1, 0.2, 0.4),
        "one {level} N s push (10 ms, random direction, random time 0.3-2 s) on the swing arm",
        impulse_ns=lambda j: j,
        stochastic=lambda j: True,
    )
    scenarios += _sweep(
        "spacing",
        "m",
        (0.22, 0.28, 0.40, 0.46, 0.52, 0.58),
        "bars {level} m apart, flying the 0.34 m plans (the authors' approach)",
        spacing_m=lambda s: s,
    )
    return scenarios


def select(scenarios: list[Scenario], names: list[str] | None) -> list[Scenario]:
    """The scenarios whose name or family is in ``names`` (all for None), in order."""
    if not names:
        return scenarios
    known = {s.name for s in scenarios} | {s.family for s in scenarios}
    unknown = [n for n in names if n not in known]
    if unknown:
        raise UsageError(
            f"--scenarios {','.join(names)}",
            f"unknown scenario(s) {', '.join(unknown)}",
            "see acromonk bench --list",
        )
    return [s for s in scenarios if s.name in names or s.family in names]


# Why a scenario cannot be flown on a multi-bar mission (``on_mission``), per name.
_NOT_ON_A_MISSION = {
    "initial_noise_fr0": "sigma_FR0 is the spread at an FB's start, and a forward mission "
    "flies no FB",
    "box": "the box stands under the single swing's one target bar; a five-bar mission "
    "lands on five",
}


def on_mission(s: Scenario, mission: str) -> Scenario:
    """``s`` flown on the shipped multi-bar ``mission`` (``acromonk bench --mission``).

    The mission's own timeout; the nominal family becomes one scenario, ``nominal``;
    sigma_BR0 start noise is added at the first tick of every BF swing (the state at each
    release switch, which the paper's sigma_BR0 measures); a push's random time covers
    the whole flight (``TREE_MISSIONS``). Raises ``UsageError`` for the scenarios whose
    perturbation has no meaning there (``_NOT_ON_A_MISSION``).
    """
    if mission not in BENCH_MISSIONS:
        raise UsageError(
            f"--mission {mission}",
            "not a multi-bar bench mission",
            "one of " + ", ".join(BENCH_MISSIONS),
        )
    if s.name in _NOT_ON_A_MISSION:
        raise UsageError(
            f"--scenarios {s.name}",
            f"not flown on {mission}: {_NOT_ON_A_MISSION[s.name]}",
            "leave it out, or fly it without --mission",
        )
    moved = replace(s, mission=mission, max_time_s=None)
    if s.family == "nominal":
        return replace(moved, name="nominal", description=f"{mission}, unperturbed")
    if s.name == "initial_noise_br0":
        return replace(
            moved,
            initial_sigma=None,
            swing_start_sigma=s.initial_sigma,
            description="N(0, sigma_BR0) added to the pinned state at the start of every BF",
        )
    if s.impulse_ns > 0.0:
        window = TREE_MISSIONS[mission].impulse_window_s
        return replace(
            moved,
            impulse_window_s=window,
            description=s.description.replace(
                "0.3-2 s", f"{window[0]:g}-{window[1]:g} s, the whole flight"
            ),
        )
    return moved


@functools.cache
def _default_missions() -> dict[str, str]:
    return {s.name: s.mission for s in default_scenarios()}


def compares_to_paper(s: Scenario) -> bool:
    """Whether ``s`` flies its name's own mission, so the paper's numbers for the name
    apply (a scenario ``on_mission`` moved keeps the name, not the comparison)."""
    return _default_missions().get(s.name) == s.mission


def on_missions(
    scenarios: list[Scenario], mission: str, named: bool
) -> tuple[list[Scenario], list[str]]:
    """``scenarios`` on ``mission`` (``on_mission``), the nominal family once. ``named``:
    the user named them, so one that cannot be flown is an error; else it is left out,
    and the second list says which and why."""
    flown: dict[str, Scenario] = {}
    left_out = []
    for s in scenarios:
        if not named and s.name in _NOT_ON_A_MISSION:
            left_out.append(f"{s.name} ({_NOT_ON_A_MISSION[s.name]})")
            continue
        moved = on_mission(s, mission)
        flown.setdefault(moved.name, moved)
    return list(flown.values()), left_out
