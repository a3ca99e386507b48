"""The hooks' real shape from the authors' meshes, as 2-D profiles and capsule chains.

The authors' STL files (``upstream/models/meshes``) are read with numpy-stl and placed as
their MJCF places them: hook_1's mesh in the hook_1 body frame, hook_2's three parts
(lower, upper, upper_tip) in the hook_2 body frame, both frames the URDF's own (the groove
centre, where the bar's axis passes, at the origin). The collision shape a bar meets in the
swing plane is the union of all slices of the hook across its width, i.e. the mesh
projected on the (y, z) plane; it is expressed in the canonical hook frame (d, f) of
``acromonk_bt.hooks`` and cut to the hook itself (d below ``HOOK_END_D_M``: beyond it the
mesh is the arm's mount, which the scene's arm capsule stands for).

``capsule_cover`` fills a profile with capsules: a shell of thin capsules along the
boundary, offset inwards by their radius, so the surface is the profile to within the
simplification tolerance and the corner rounding, then thicker shells inside it so that a
fast bar cannot pass through a hollow wall. ``fit_error_m`` measures how far the capsules'
outline is from the profile, along the whole outline or near the groove and tip.
"""

from __future__ import annotations

import hashlib
import itertools
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import shapely
import yaml
from shapely.geometry import LineString, MultiPolygon, Point, Polygon, box
from shapely.ops import unary_union
from stl import mesh as stl_mesh

from acromonk_bt.atomic import atomic_write
from acromonk_bt.errors import UsageError
from acromonk_bt.hooks import SHELL_RADIUS_M
from acromonk_bt.model import Support

# The meshes each hook is made of, as the authors' MJCF names them.
HOOK_MESHES = {
    Support.HOOK_1: ("hook_1.STL",),
    Support.HOOK_2: ("hook_2_lower.STL", "hook_2_upper.STL", "hook_2_upper_tip.STL"),
}
BAR_MESH = "stick_2.STL"
HOOK_END_D_M = 0.07  # the hook ends, and the mount plate begins, ~75 mm down the arm
# "along the groove and the tip": the outline within 25 mm of the groove centre
GROOVE_TIP_RADIUS_M = 0.025


def _body_to_canonical(hook: Support) -> np.ndarray:
    """(y, z) in a hook's body frame to canonical (d, f): see ``sim.scene._canonical_to_body``
    (hook_2's body frame is the canonical one turned by pi)."""
    return np.eye(2) if hook is Support.HOOK_1 else -np.eye(2)


def read_triangles(path: Path) -> np.ndarray:
    """The triangles (n, 3, 3) of an STL file, in metres as the authors exported them."""
    try:
        return np.asarray(stl_mesh.Mesh.from_file(str(path)).vectors, dtype=float)
    except (OSError, ValueError, AssertionError) as exc:
        raise UsageError(str(path), f"cannot read the STL mesh ({exc})") from None


def bar_radius_m(mesh_dir: Path) -> float:
    """The bar's radius from the stick mesh (its cross-section across the bar's x axis)."""
    yz = read_triangles(mesh_dir / BAR_MESH).reshape(-1, 3)[:, 1:]
    return float(np.max(np.hypot(yz[:, 0], yz[:, 1])))


def hook_profile(mesh_dir: Path, hook: Support) -> Polygon:
    """The hook's outline in the swing plane, canonical (d, f), metres."""
    triangles = np.concatenate([read_triangles(mesh_dir / name) for name in HOOK_MESHES[hook]])
    df = triangles[:, :, 1:3] @ _body_to_canonical(hook).T
    shapes = [Polygon(t) for t in df if abs(_signed_area(t)) > 1e-12]
    outline = unary_union(shapes).buffer(0)
    window = box(-1.0, -1.0, HOOK_END_D_M, 1.0)
    clipped = outline.intersection(window)
    if isinstance(clipped, MultiPolygon):
        clipped = max(clipped.geoms, key=lambda g: g.area)
    if not isinstance(clipped, Polygon) or clipped.is_empty:
        raise UsageError(str(mesh_dir), f"no {hook.value} outline in the meshes")
    return Polygon(clipped.exterior)  # a hook has no holes across the swing plane


def groove_radius_m(profile: Polygon) -> float:
    """The groove's radius: the outline's distance from the groove centre at its nearest
    (the bar seats against it there)."""
    return float(profile.exterior.distance(Point(0.0, 0.0)))


def _signed_area(t: np.ndarray) -> float:
    (a, b), (c, d), (e, f) = t
    return 0.5 * ((c - a) * (f - b) - (e - a) * (d - b))


@dataclass(frozen=True)
class Capsule:
    """A capsule in the swing plane: segment ends (d, f) and radius, metres."""

    a: tuple[float, float]
    b: tuple[float, float]
    radius_m: float

    def shape(self) -> Polygon:
        if self.a == self.b:
            return Point(self.a).buffer(self.radius_m, quad_segs=32)
        return LineString([self.a, self.b]).buffer(self.radius_m, quad_segs=32)


def _shell(region: Polygon, radius_m: float, tolerance_m: float) -> list[Capsule]:
    """Capsules of ``radius_m`` along ``region``'s outline offset inwards by the radius."""
    inner = region.buffer(-radius_m, join_style="round")
    parts = inner.geoms if hasattr(inner, "geoms") else [inner]
    capsules = []
    for part in parts:
        if part.is_empty or not isinstance(part, Polygon):
            continue
        ring = np.asarray(part.exterior.simplify(tolerance_m).coords)
        if len(ring) < 3:
            c = part.centroid
            capsules.append(Capsule((c.x, c.y), (c.x, c.y), radius_m))
            continue
        capsules += [Capsule(tuple(p), tuple(q), radius_m) for p, q in itertools.pairwise(ring)]
    return capsules


def _pieces(region) -> list[Polygon]:
    parts = getattr(region, "geoms", [region])
    return [g for g in parts if isinstance(g, Polygon) and not g.is_empty]


def capsule_cover(
    profile: Polygon,
    surface_radius_m: float = 0.0008,
    core_radius_m: float = 0.005,
    tolerance_m: float = 0.00015,
    core_tolerance_m: float = 0.001,
    near_m: float = GROOVE_TIP_RADIUS_M + 0.002,
    rounds: int = 4,
) -> list[Capsule]:
    """Few capsules whose union is ``profile``: exact where a bar seats and lets go, coarse
    elsewhere.

    Within ``near_m`` of the groove centre a shell of thin ``surface_radius_m`` capsules
    follows the outline (simplified to ``tolerance_m``); everywhere a shell of
    ``core_radius_m`` capsules (simplified to ``core_tolerance_m``, set 0.3 mm inside the
    outline so that near the groove the thin shell alone is the surface) makes the walls
    solid; then, for up to ``rounds``, any uncovered part thicker than 1 mm gets a shell of
    the radius that fits it. The hook's walls are 15-17 mm thick: a bar arriving at 3 m/s
    (3 mm per 1 ms step) meets ~10 mm of capsules, not a thin shell it could pass through.
    """
    disc = Point(0.0, 0.0).buffer(near_m, quad_segs=64)
    capsules = [
        c
        for c in _shell(profile, surface_radius_m, tolerance_m)
        if Point(c.a).within(disc) or Point(c.b).within(disc)
    ]
    capsules += _shell(profile.buffer(-0.0003), core_radius_m, core_tolerance_m)
    inside = profile.buffer(-surface_radius_m)
    for _ in range(rounds):
        uncovered = inside.difference(unary_union([c.shape() for c in capsules]))
        added = []
        for piece in _pieces(uncovered):
            fits = shapely.maximum_inscribed_circle(piece).length
            if fits >= 0.001:
                added += _shell(piece, min(core_radius_m, 0.8 * fits), core_tolerance_m)
        if not added:
            break
        capsules += added
    return capsules


def groove_capsules(
    capsules: list[Capsule], groove_radius: float, within_m: float = 0.0013
) -> list[bool]:
    """Which capsules make the groove's bearing surface, on which a seated bar rests (the
    arc between the lips, and the lips): those whose surface is within ``within_m`` of the
    groove's circle at both ends (the distance to a segment is convex along it, so it is
    nowhere farther in between)."""
    flags = []
    for c in capsules:
        ends = np.array([c.a, c.b])
        surface = np.hypot(ends[:, 0], ends[:, 1]) - c.radius_m
        flags.append(bool(np.all(np.abs(surface - groove_radius) <= within_m)))
    return flags


def shell_points(capsules: list[Capsule], spacing_m: float = 0.005) -> np.ndarray:
    """The planner's shell (m, 2): points every ``spacing_m`` along the capsules' outline
    offset inwards by ``SHELL_RADIUS_M``; discs of that radius about them make the outline
    to spacing^2 / (8 r) (0.8 mm: few points keep the planner's NLP small), but round its
    convex corners by up to r (sqrt 2 - 1)."""
    inner = cover_shape(capsules).buffer(-SHELL_RADIUS_M)
    points = []
    for part in _pieces(inner):
        ring = part.exterior
        n = max(int(np.ceil(ring.length / spacing_m)), 3)
        points += [ring.interpolate(i / n, normalized=True).coords[0] for i in range(n)]
    return np.asarray(points)


@dataclass(frozen=True)
class FittedHook:
    """One hook's profile, its capsules and their fit."""

    profile: Polygon
    capsules: list[Capsule]
    groove: list[bool]
    shell: np.ndarray
    groove_radius_m: float
    fit_error_groove_tip_m: float
    fit_error_outline_m: float


def fit_hook(
    mesh_dir: Path, hook: Support, surface_radius_m: float = 0.0008, core_radius_m: float = 0.005
) -> FittedHook:
    """Slice, cover and measure one hook."""
    profile = hook_profile(mesh_dir, hook)
    capsules = capsule_cover(profile, surface_radius_m, core_radius_m)
    groove = groove_radius_m(profile)
    return FittedHook(
        profile,
        capsules,
        groove_capsules(capsules, groove),
        shell_points(capsules),
        groove,
        fit_error_m(profile, capsules, GROOVE_TIP_RADIUS_M),
        fit_error_m(profile, capsules),
    )


def write_hook_file(
    path: Path, mesh_dir: Path, fitted: dict[Support, FittedHook], command: str
) -> None:
    """The shipped hook file (read by ``hooks.load_mesh_hooks``), atomically, with its
    provenance: the command, and each mesh file's SHA-256."""
    names = [BAR_MESH, *(n for hook in fitted for n in HOOK_MESHES[hook])]
    digests = ", ".join(
        f"{n} sha256:{hashlib.sha256((mesh_dir / n).read_bytes()).hexdigest()[:16]}" for n in names
    )
    document = {
        "provenance": f"generated by '{command}' from the authors' meshes ({digests}); "
        "profile = the mesh projected on the swing plane, cut at d = "
        f"{HOOK_END_D_M * 1e3:.0f} mm (acromonk_bt/sim/hook_profile.py)",
        "bar_radius_m": round(bar_radius_m(mesh_dir), 7),
        "hooks": {
            hook.value: {
                "groove_radius_m": round(float(f.groove_radius_m), 7),
                "fit_error_groove_tip_m": round(float(f.fit_error_groove_tip_m), 7),
                "fit_error_outline_m": round(float(f.fit_error_outline_m), 7),
                "capsules": [
                    [*(round(float(v), 7) for v in (*c.a, *c.b, c.radius_m)), g]
                    for c, g in zip(f.capsules, f.groove, strict=True)
                ],
                "shell_points": [[round(float(v), 7) for v in p] for p in f.shell],
            }
            for hook, f in fitted.items()
        },
    }
    with atomic_write(path) as handle:
        handle.write(
            "# The hooks' collision capsules in the canonical hook frame (d down the arm, f\n"
            "# forward; metres): [d_a, f_a, d_b, f_b, radius, groove]. Generated: do not edit.\n"
        )
        yaml.safe_dump(document, handle, sort_keys=False, width=100, default_flow_style=None)


def cover_shape(capsules: list[Capsule]) -> Polygon:
    """The union of the capsules in the swing plane (one piece: they overlap)."""
    union = unary_union([c.shape() for c in capsules])
    return max(union.geoms, key=lambda g: g.area) if isinstance(union, MultiPolygon) else union


def _outline_points(shape: Polygon, step_m: float = 0.0001) -> np.ndarray:
    return shapely.get_coordinates(shapely.segmentize(shape.exterior, step_m))


def fit_error_m(
    profile: Polygon,
    capsules: list[Capsule],
    within_m: float | None = None,
    max_d_m: float | None = None,
) -> float:
    """Largest distance between the profile's outline and the capsules' outline, both ways
    (Hausdorff), over the outline points within ``within_m`` of the groove centre and above
    ``max_d_m`` down the arm (all of them for None)."""
    cover = cover_shape(capsules)
    worst = 0.0
    for points_of, other in ((profile, cover), (cover, profile)):
        points = _outline_points(points_of)
        if within_m is not None:
            points = points[np.hypot(points[:, 0], points[:, 1]) <= within_m]
        if max_d_m is not None:
            points = points[points[:, 0] <= max_d_m]
        if points.size:
            distances = shapely.distance(other.exterior, shapely.points(points))
            worst = max(worst, float(np.max(distances)))
    return worst
