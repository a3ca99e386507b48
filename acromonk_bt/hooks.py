"""The passive hook (paper Sec. II-A) as capsules: fitted to the authors' meshes, or shaped
by hand.

Part of the robot's geometry, shared by the MuJoCo scene (its collision shapes), the
planner (the shell kept off the bars) and the drawings. ``HookGeometry`` is the hand-made
capsule chain, the default scene's; ``MeshHooks`` are the robot's hooks fitted to its
meshes, read from ``models/hooks.yaml`` (written by ``acromonk model hooks --write`` from
the authors' STL files, ``sim/hook_profile.py``), the mesh scene's
(``sim.scene.SceneConfig.mesh_scene``). Both give ``capsules`` and a planner ``shell_df``
in the same frame.

Geometry lives in a *canonical hook frame* (d, f), centred on the groove: ``d`` points
along the arm away from the hook (downwards when the arm hangs straight), ``f`` is ``d``
turned a quarter turn anticlockwise seen from +x, i.e. forward when the arm hangs straight. The
arm leaves the hook on the ``-f`` side (the off-centre connection); the open mouth is on the
``+f`` side, below the tip.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np
import yaml

from acromonk_bt.errors import UsageError
from acromonk_bt.resources import resource_path

# Where the hook's leg meets the arm's line, along the arm: just past the hook's 35 mm
# overall radius, so the leg is short and the arm capsule never reaches the groove.
ARM_ATTACH_D_M = 0.06
# The planner's shell: points inside the hook, every surface point within this of one.
SHELL_RADIUS_M = 0.004
HOOK_NAMES = ("hook_1", "hook_2")


@dataclass(frozen=True)
class HookCapsule:
    """One collision capsule in the canonical frame: segment ends (d, f), radius, metres.
    ``groove``: part of the bearing surface a seated bar rests on (low friction, see
    ``sim.scene.ContactParameters.groove_friction``)."""

    a_df: tuple[float, float]
    b_df: tuple[float, float]
    radius_m: float
    groove: bool


@dataclass(frozen=True)
class HookGeometry:
    """Shape of one hook, identical for both arms. Lengths in metres, angles in degrees.

    Every default was found with the feasibility prototype (issue 3) and checked by the
    tests in ``tests/test_sim_contact.py``; the paper fixes only the 20 degree incline and
    the ~35 mm overall radius.
    """

    # Wall thickness: MuJoCo has no continuous collision detection, so walls thinner than
    # the per-step travel of an arriving hook (3 m/s * 1 ms) let a bar tunnel through.
    capsule_radius_m: float = 0.004
    # Gap between the bar and the groove wall: small enough that the groove is a defined
    # pivot, large enough that a seated bar touches one or two capsules, not all of them.
    clearance_m: float = 0.0005
    # >= 8 capsules hug the bar; 4 are too coarse (the support hook falls off during BR).
    n_arc_capsules: int = 10
    # How far the tip wraps past the top of the bar with the arm hanging straight: the main
    # design knob. The back hook in B is turned 37 deg, so 52 deg here is 15 deg past the
    # top of its bar: BR releases in 0.11 s (the robot's log: ~0.11 s); 45 deg releases at
    # the first possible switch (0.05 s), 58 deg does not release within 0.3 s.
    tip_wrap_deg: float = 52.0
    # How far the groove arc runs down the shaft side of the bar, from the top.
    shaft_wrap_deg: float = 100.0
    # Paper Sec. II-A: "the slope of the inclined surface is ... 20 degrees for angle of
    # attack"; here the shaft-side wall below the groove flares out by it, a lead-in that
    # guides a bar arriving from below into the groove.
    incline_deg: float = 20.0
    # Paper Sec. II-A: "overall radius of 35 mm": where the incline ends.
    overall_radius_m: float = 0.035

    def __post_init__(self) -> None:
        if self.n_arc_capsules < 4:
            raise ValueError(f"n_arc_capsules = {self.n_arc_capsules}; use at least 4")
        if self.capsule_radius_m <= 0.0 or self.clearance_m < 0.0:
            raise ValueError("capsule radius must be positive and clearance non-negative")

    def arc_radius_m(self, bar_radius_m: float) -> float:
        """Radius of the capsules' centreline around the groove centre."""
        return bar_radius_m + self.clearance_m + self.capsule_radius_m

    def centreline_df(self, bar_radius_m: float, arm_attach_df: np.ndarray) -> np.ndarray:
        """Polyline (n, 2) in (d, f) through the capsule centres, tip first.

        Tip, then the groove arc over the top of the bar and down the shaft side, then the
        20 degree incline, then the leg to ``arm_attach_df`` (where the arm's line starts).
        """
        radius = self.arc_radius_m(bar_radius_m)
        angles = np.radians(
            np.linspace(self.tip_wrap_deg, -self.shaft_wrap_deg, self.n_arc_capsules + 1)
        )
        # angle 0 is the top of the bar (-d); positive towards the tip side (+f)
        arc = np.column_stack([-radius * np.cos(angles), radius * np.sin(angles)])
        start = arc[-1]
        direction = np.array(
            [math.cos(math.radians(self.incline_deg)), -math.sin(math.radians(self.incline_deg))]
        )
        # length along the incline until the wall reaches the overall radius
        b = float(start @ direction)
        c = float(start @ start) - self.overall_radius_m**2
        length = -b + math.sqrt(max(b * b - c, 0.0))
        incline_end = start + length * direction
        return np.vstack([arc, incline_end, np.asarray(arm_attach_df, dtype=float)])

    def outline_df(
        self, bar_radius_m: float, elbow_f_m: float, points_per_segment: int = 3
    ) -> np.ndarray:
        """Points (n, 2) in (d, f) along the capsule centreline, every capsule sampled
        ``points_per_segment`` times: the hook shell is within ``capsule_radius_m`` of them.

        ``elbow_f_m`` is the arm line's offset along f (the off-centre connection), as the
        scene builds the leg; the planner keeps these points off the bars.
        """
        line = self.centreline_df(bar_radius_m, [ARM_ATTACH_D_M, elbow_f_m])
        s = np.linspace(0.0, 1.0, points_per_segment, endpoint=False)[:, None]
        inner = [a + s * (b - a) for a, b in itertools.pairwise(line)]
        return np.vstack([*inner, line[-1:]])

    def capsules(self, hook: str, bar_radius_m: float, elbow_f_m: float) -> list[HookCapsule]:
        """The chain as capsules (the same for both hooks); the arc between the tip and the
        shaft-side wall is the groove."""
        line = self.centreline_df(bar_radius_m, [ARM_ATTACH_D_M, elbow_f_m])
        return [
            HookCapsule(tuple(a), tuple(b), self.capsule_radius_m, 0 < i < self.n_arc_capsules - 1)
            for i, (a, b) in enumerate(itertools.pairwise(line))
        ]

    def shell_df(self, hook: str, bar_radius_m: float, elbow_f_m: float) -> np.ndarray:
        """The planner's shell points (see ``SHELL_RADIUS_M``, the capsules' radius)."""
        if not math.isclose(self.capsule_radius_m, SHELL_RADIUS_M):
            raise ValueError("the planner's shell assumes capsules of SHELL_RADIUS_M")
        return self.outline_df(bar_radius_m, elbow_f_m)


@dataclass(frozen=True)
class MeshHook:
    """One hook fitted to its mesh: capsules, the planner's shell points (every point of
    the capsules' surface within ``SHELL_RADIUS_M`` of one, to the sampling's 0.3 mm),
    and the fit as measured when the file was made."""

    capsules: tuple[HookCapsule, ...]
    shell_points_df: tuple[tuple[float, float], ...]
    groove_radius_m: float
    fit_error_groove_tip_m: float
    fit_error_outline_m: float


@dataclass(frozen=True)
class MeshHooks:
    """The robot's two hooks from ``models/hooks.yaml`` and where they came from."""

    hooks: tuple[tuple[str, MeshHook], ...]  # (hook name, hook), hook_1 first
    bar_radius_m: float  # the stick mesh's
    provenance: str
    path: Path

    def hook(self, name: str) -> MeshHook:
        return dict(self.hooks)[name]

    def capsules(self, hook: str, bar_radius_m: float, elbow_f_m: float) -> list[HookCapsule]:
        """The fitted capsules (the mesh fixes them: bar radius and arm offset unused)."""
        return list(self.hook(hook).capsules)

    def shell_df(self, hook: str, bar_radius_m: float, elbow_f_m: float) -> np.ndarray:
        return np.asarray(self.hook(hook).shell_points_df, dtype=float)


def default_hooks_path() -> Path:
    """The shipped hook file."""
    return resource_path("models", "hooks.yaml")


@lru_cache(maxsize=8)
def load_mesh_hooks(path: Path | None = None) -> MeshHooks:
    """Read a hook file (the shipped one by default); one line naming the key if it is bad."""
    path = Path(path) if path is not None else default_hooks_path()
    hint = "write one with 'acromonk model hooks MESH_DIR --write PATH'"
    try:
        document = yaml.safe_load(path.read_text(encoding="utf-8"))
    except OSError as exc:
        raise UsageError(str(path), f"cannot read ({exc.strerror})", hint) from None
    except yaml.YAMLError as exc:
        raise UsageError(str(path), f"not YAML ({exc.__class__.__name__})", hint) from None
    if not isinstance(document, dict) or not isinstance(document.get("hooks"), dict):
        raise UsageError(str(path), "no 'hooks' mapping", hint)
    hooks = []
    for name in HOOK_NAMES:
        entry = document["hooks"].get(name)
        if not isinstance(entry, dict):
            raise UsageError(str(path), f"no hooks.{name} mapping", hint)
        try:
            capsules = tuple(
                HookCapsule((float(da), float(fa)), (float(db), float(fb)), float(r), bool(g))
                for da, fa, db, fb, r, g in entry["capsules"]
            )
            shell = tuple((float(d), float(f)) for d, f in entry["shell_points"])
            hook = MeshHook(
                capsules,
                shell,
                float(entry["groove_radius_m"]),
                float(entry["fit_error_groove_tip_m"]),
                float(entry["fit_error_outline_m"]),
            )
        except KeyError as exc:
            raise UsageError(str(path), f"hooks.{name} has no key {exc.args[0]}", hint) from None
        except (TypeError, ValueError):
            raise UsageError(
                str(path),
                f"hooks.{name}: capsules are [d_a, f_a, d_b, f_b, radius, groove], "
                "shell_points [d, f], the rest numbers",
                hint,
            ) from None
        if not capsules or not shell or any(c.radius_m <= 0.0 for c in capsules):
            raise UsageError(str(path), f"hooks.{name} has no capsules, no shell or a radius <= 0")
        hooks.append((name, hook))
    try:
        bar = float(document["bar_radius_m"])
        provenance = str(document["provenance"])
    except (KeyError, TypeError, ValueError):
        raise UsageError(str(path), "needs bar_radius_m (a number) and provenance", hint) from None
    return MeshHooks(tuple(hooks), bar, provenance, path)
