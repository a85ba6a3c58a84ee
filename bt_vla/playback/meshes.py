"""The robot's look for the viewer: its URDF visual (or, coarse, collision) geometry as meshcat objects.

Meshes are read once per process through Pinocchio's geometry model (coal loads DAE, STL and OBJ alike)
and sent as binary triangle arrays: float32 vertices and uint32 faces are about a fifth of the Panda's
DAE text, and the same arrays serve the live viewer and the HTML export. Materials inside a DAE file
are not carried over; each part takes the colour its URDF gives (Pinocchio's default light grey where
it gives none). ``coarse`` uses the collision meshes, a few per cent of the size, for small exports.
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import coal
import numpy as np
import pinocchio as pin

from bt_vla.errors import PlaybackError
from bt_vla.resources import mesh_package_root

ProgressFn = Callable[[int, int, str], None]  # (done, total, what)


@dataclass(frozen=True)
class Part:
    """One visual body of the robot, fixed to one joint of the full model."""

    name: str
    joint: int  # full-model joint id it rides on (0: the robot base)
    placement: np.ndarray  # 4x4, in the joint frame
    geometry: Any  # a meshcat geometry
    color: tuple[float, float, float, float]
    triangles: int  # 0 for a primitive shape


def robot_parts(urdf: Path, coarse: bool = False, progress: ProgressFn | None = None) -> tuple[Part, ...]:
    """The visual parts of the robot in ``urdf`` (cached per process)."""
    key = (str(urdf), coarse)
    if key not in _CACHE:
        _CACHE[key] = _load(str(urdf), coarse, progress)
    return _CACHE[key]


_CACHE: dict[tuple[str, bool], tuple[Part, ...]] = {}


def _load(urdf: str, coarse: bool, progress: ProgressFn | None) -> tuple[Part, ...]:
    import meshcat.geometry as mg

    model = _model(urdf)
    kind = pin.COLLISION if coarse else pin.VISUAL
    try:
        geometry = pin.buildGeomFromUrdf(model, urdf, kind, package_dirs=[mesh_package_root(Path(urdf))])
    except (RuntimeError, ValueError) as exc:
        raise PlaybackError(f"{urdf}: cannot load the robot's meshes: {exc}") from exc
    objects = list(geometry.geometryObjects)
    parts = []
    for done, obj in enumerate(objects, start=1):
        shape = _shape(obj, mg)
        if shape is not None:
            geom, local, triangles = shape
            color = tuple(float(c) for c in obj.meshColor)
            placement = obj.placement.homogeneous @ local
            parts.append(Part(obj.name, int(obj.parentJoint), placement, geom, color, triangles))
        if progress is not None:
            progress(done, len(objects), "robot meshes")
    return tuple(parts)


@functools.lru_cache(maxsize=8)
def _model(urdf: str) -> pin.Model:
    return pin.buildModelFromUrdf(urdf)


def _shape(obj: pin.GeometryObject, mg: Any) -> tuple[Any, np.ndarray, int] | None:
    """(meshcat geometry, extra placement, triangle count) of one geometry object, None if not drawable."""
    g = obj.geometry
    identity = np.eye(4)
    if isinstance(g, coal.Box):
        return mg.Box((2.0 * np.asarray(g.halfSide)).tolist()), identity, 0
    if isinstance(g, coal.Sphere):
        return mg.Sphere(float(g.radius)), identity, 0
    if isinstance(g, coal.Cylinder | coal.Capsule):
        height = 2.0 * float(g.halfLength) + (2.0 * float(g.radius) if isinstance(g, coal.Capsule) else 0.0)
        return mg.Cylinder(height, float(g.radius)), Y_TO_Z, 0  # meshcat's cylinders stand on y, coal's on z
    if isinstance(g, coal.BVHModelBase) and g.num_tris > 0:
        vertices = np.asarray(g.vertices(), dtype=float) * np.asarray(obj.meshScale, dtype=float)
        faces = np.array([_triangle(g.tri_indices(i)) for i in range(g.num_tris)], dtype=np.uint32)
        return mg.TriangularMeshGeometry(vertices, faces), identity, int(g.num_tris)
    return None


def _triangle(t: coal.Triangle) -> tuple[int, int, int]:
    return t[0], t[1], t[2]


Y_TO_Z = np.array([[1.0, 0, 0, 0], [0, 0, -1.0, 0], [0, 1.0, 0, 0], [0, 0, 0, 1.0]])  # rotation by +90° about x
