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

import itertools
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import shapely
from shapely.geometry import LineString, MultiPolygon, Point, Polygon, box
from shapely.ops import unary_union
from stl import mesh as stl_mesh

from acromonk_bt.errors import UsageError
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
    surface_radius_m: float = 0.0005,
    core_radius_m: float = 0.003,
    tolerance_m: float = 0.0002,
    rounds: int = 8,
) -> list[Capsule]:
    """Capsules whose union is ``profile``: a shell of ``surface_radius_m`` capsules along
    the outline, then, for up to ``rounds``, a shell inside each part still uncovered, of
    ``core_radius_m`` or, where that part is thinner, of the radius that fits it."""
    capsules = _shell(profile, surface_radius_m, tolerance_m)
    inside = profile.buffer(-surface_radius_m)
    for _ in range(rounds):
        uncovered = inside.difference(unary_union([c.shape() for c in capsules]))
        added = []
        for piece in _pieces(uncovered):
            fits = shapely.maximum_inscribed_circle(piece).length
            if fits >= 0.5 * surface_radius_m:
                added += _shell(piece, min(core_radius_m, 0.8 * fits), tolerance_m)
        if not added:
            break
        capsules += added
    return capsules


def cover_shape(capsules: list[Capsule]) -> Polygon:
    """The union of the capsules in the swing plane (one piece: they overlap)."""
    union = unary_union([c.shape() for c in capsules])
    return max(union.geoms, key=lambda g: g.area) if isinstance(union, MultiPolygon) else union


def _outline_points(shape: Polygon, step_m: float = 0.0001) -> np.ndarray:
    return shapely.get_coordinates(shapely.segmentize(shape.exterior, step_m))


def fit_error_m(profile: Polygon, capsules: list[Capsule], within_m: float | None = None) -> float:
    """Largest distance between the profile's outline and the capsules' outline, both ways
    (Hausdorff), over the outline points within ``within_m`` of the groove centre (all of
    them for None)."""
    cover = cover_shape(capsules)
    worst = 0.0
    for points_of, other in ((profile, cover), (cover, profile)):
        points = _outline_points(points_of)
        if within_m is not None:
            points = points[np.hypot(points[:, 0], points[:, 1]) <= within_m]
        if points.size:
            distances = shapely.distance(other.exterior, shapely.points(points))
            worst = max(worst, float(np.max(distances)))
    return worst
