"""The ground under the simulated robot: flat, tilted, with uneven tiles, and with
ramps, stairs and steps.

The ground is collision geometry of the plant's world body (what the soles touch) with
visual geometry drawn for the replay. The scenario's `ground`
(drake_walk.config.GroundConfig) says how it departs from a flat floor; the controller
is not told the tilt and the tiles, and is told the features marked known (their
surfaces: drake_walk.config.terrain). Every surface of a feature is the top of a box
reaching GROUND_DEPTH below the lowest level, so none floats and a riser is a box's
side; a ramp is a box rotated about y, its ends buried in the levels before and after.
"""

import math

import numpy as np
from pydrake.geometry import Box
from pydrake.math import RigidTransform, RollPitchYaw, RotationMatrix
from pydrake.multibody.plant import CoulombFriction

from drake_walk.config.perturbations import GroundConfig
from drake_walk.config.terrain import terrain_profile

GROUND_FRICTION = 1.0  # the default Coulomb coefficient
GROUND_DEPTH = 1.0  # [m], thickness of the ground box under z = 0
# Unevenness tiles reach this far beyond the sole on every side [m], so that a foot
# landing a little off its footprint still lands on its tile.
TILE_MARGIN = 0.03
# The features' boxes are drawn this far [m] before the first and after the last edge,
# and this wide [m] across y (the collision boxes reach as far as the flat floor's).
VISUAL_MARGIN = 4.0
VISUAL_WIDTH = 4.0
FLOOR_HALF_EXTENT = 100.0  # [m], half the flat floor's box side
SIDEWAYS_HALF_WIDTH = 3.0  # [m], half a sideways ramp's width across y
FEATURE_COLOR = np.array([0.68, 0.66, 0.6, 1.0])


def ground_pose(ground: GroundConfig) -> RigidTransform:
    """The tilted ground's frame (z up from its surface) in world."""
    about_x, about_y = (math.radians(a) for a in ground.tilt_degrees)
    return RigidTransform(RotationMatrix(RollPitchYaw(about_x, about_y, 0.0)),
                          np.zeros(3))


def stand_on_ground(plant, context, ground: GroundConfig) -> None:
    """Turns every floating body in the plant `context` by the ground's tilt about the
    origin (its pivot): a robot posed with its soles on z = 0 then stands with them on
    the tilted ground, as a robot that was put down on a slope and settled stands. On
    flat ground nothing moves. Without it a robot placed flat on a slope lands on one
    sole's edge and rocks for the first second (3 degrees: 8.6 cm RMS of lateral ZMP
    error over the humanoid's first second, G1 falls)."""
    if not any(ground.tilt_degrees):
        return
    X_WG = ground_pose(ground)
    for index in plant.GetFloatingBaseBodies():
        body = plant.get_body(index)
        plant.SetFreeBodyPose(context, body, X_WG @ body.EvalPoseInWorld(context))


def unevenness_tiles(ground: GroundConfig, footsteps, sole_sizes) -> list:
    """(pose (x, y, yaw), length, width, height) of a tile under each planned
    footstep (`sole_sizes`: (length, width) per side, left then right): heights
    uniform in [0, unevenness] from the seed."""
    if ground.unevenness == 0.0 or footsteps is None:
        return []
    rng = np.random.default_rng(ground.seed)
    profile = terrain_profile(ground, known_only=False)
    tiles = []
    for step in footsteps.steps:
        length, width = sole_sizes[int(step.side)]
        # On a feature a tile rests on its surface (the height is above it).
        base = 0.0 if profile.flat else float(profile.height(step.x, step.y))
        tiles.append(((step.x, step.y, step.yaw), length + 2 * TILE_MARGIN,
                      width + 2 * TILE_MARGIN,
                      base + float(rng.uniform(0.0, ground.unevenness))))
    return tiles


def feature_boxes(ground: GroundConfig) -> list[tuple[RigidTransform, np.ndarray]]:
    """(pose in the ground frame, size (3,) [m]) of a box per surface of the ground's
    profile (all features, known or not); empty on a flat floor. Level surfaces are
    boxes from their height down to GROUND_DEPTH below the lowest level; a ramp is a
    box GROUND_DEPTH thick under its slope, rotated about y."""
    profile = terrain_profile(ground, known_only=False)
    if profile.flat:
        return []
    lowest = min(min(s.z0, s.z1) for s in profile.surfaces)
    bottom = lowest - GROUND_DEPTH
    boxes = []
    for surface in profile.surfaces:
        x0 = max(surface.x0, -FLOOR_HALF_EXTENT)
        x1 = min(surface.x1, FLOOR_HALF_EXTENT)
        if surface.cross_slope != 0.0:
            boxes.append(_sideways_box(surface, x0, x1))
            continue
        if surface.slope == 0.0:
            size = np.array([x1 - x0, 2 * FLOOR_HALF_EXTENT, surface.z0 - bottom])
            boxes.append((RigidTransform([0.5 * (x0 + x1), 0.0,
                                          0.5 * (surface.z0 + bottom)]), size))
            continue
        z0, z1 = surface.z0, surface.z1
        angle = math.atan(surface.slope)
        length = math.hypot(x1 - x0, z1 - z0)
        # The top face's center at the slope's middle; the box center below it along
        # the slope's normal (-sin a, 0, cos a).
        normal = np.array([-math.sin(angle), 0.0, math.cos(angle)])
        center = np.array([0.5 * (x0 + x1), 0.0, 0.5 * (z0 + z1)]) \
            - 0.5 * GROUND_DEPTH * normal
        # A rotation about y by -angle raises the box's +x end for a rising slope.
        boxes.append((RigidTransform(RotationMatrix.MakeYRotation(-angle), center),
                      np.array([length, 2 * FLOOR_HALF_EXTENT, GROUND_DEPTH])))
    return boxes


def _sideways_box(surface, x0: float, x1: float) -> tuple[RigidTransform, np.ndarray]:
    """A sideways ramp's box: GROUND_DEPTH thick under its plane, rotated about x,
    SIDEWAYS_HALF_WIDTH to each side of y = 0 (wider, its edges would stand metres
    above or below the floor beside the walk)."""
    angle = math.atan(surface.cross_slope)
    # Rotated about x by +angle the box's top faces (0, -sin a, cos a): rising to +y.
    normal = np.array([0.0, -math.sin(angle), math.cos(angle)])
    center = np.array([0.5 * (x0 + x1), 0.0, surface.z0]) - 0.5 * GROUND_DEPTH * normal
    return (RigidTransform(RotationMatrix.MakeXRotation(angle), center),
            np.array([x1 - x0, 2 * SIDEWAYS_HALF_WIDTH / math.cos(angle), GROUND_DEPTH]))


def _visual_box(X_GB: RigidTransform, size: np.ndarray, edges: list[float]):
    """The part of a feature box drawn for the replay: VISUAL_WIDTH wide, and the
    floor's infinite levels cut VISUAL_MARGIN beyond the features."""
    size = size.copy()
    size[1] = VISUAL_WIDTH
    center = X_GB.translation().copy()
    low, high = center[0] - size[0] / 2, center[0] + size[0] / 2
    if X_GB.rotation().IsExactlyIdentity():
        low, high = max(low, edges[0] - VISUAL_MARGIN), min(high, edges[-1] + VISUAL_MARGIN)
        center[0], size[0] = 0.5 * (low + high), high - low
    return RigidTransform(X_GB.rotation(), center), size


def add_ground(plant, ground: GroundConfig | None = None, footsteps=None,
               sole_sizes=None) -> None:
    """The ground (flat, friction GROUND_FRICTION, unless `ground` says otherwise): a box with its top at z = 0 (tilted about the origin by
    `tilt_degrees`), the friction coefficient, the unevenness tiles; and a slab to
    see. A large box rather than a HalfSpace: the same contact for the soles'
    spheres, without Drake's warning that half spaces take no part in deformable
    contact."""
    ground = ground or GroundConfig(friction=GROUND_FRICTION)
    friction = CoulombFriction(ground.friction, ground.friction)
    world = plant.world_body()
    X_WG = ground_pose(ground)
    boxes = feature_boxes(ground)
    if not boxes:
        plant.RegisterCollisionGeometry(
            world, X_WG @ RigidTransform([0.0, 0.0, -GROUND_DEPTH / 2]),
            Box(2 * FLOOR_HALF_EXTENT, 2 * FLOOR_HALF_EXTENT, GROUND_DEPTH), "ground",
            friction)
        plant.RegisterVisualGeometry(world, X_WG @ RigidTransform([0.0, 0.0, -0.01]),
                                     Box(8.0, 4.0, 0.02), "ground_visual",
                                     np.array([0.75, 0.75, 0.72, 1.0]))
    edges = terrain_profile(ground, known_only=False).edges()
    for i, (X_GB, size) in enumerate(boxes):
        plant.RegisterCollisionGeometry(world, X_WG @ X_GB, Box(*size),
                                        f"ground_surface_{i}", friction)
        X_GV, visual_size = _visual_box(X_GB, size, edges)
        # Alternate shades so that treads and risers read apart in the replay.
        color = FEATURE_COLOR * (1.0 if i % 2 == 0 else 0.9)
        color[3] = 1.0
        plant.RegisterVisualGeometry(world, X_WG @ X_GV, Box(*visual_size),
                                     f"ground_surface_{i}", color)
    for i, ((x, y, yaw), length, width, height) in enumerate(
            unevenness_tiles(ground, footsteps, sole_sizes)):
        # The tile's top at `height` above the ground; it reaches down into the ground.
        X_GT = RigidTransform(RotationMatrix.MakeZRotation(yaw),
                              [x, y, height - GROUND_DEPTH / 2])
        shape = Box(length, width, GROUND_DEPTH)
        plant.RegisterCollisionGeometry(world, X_WG @ X_GT, shape,
                                        f"ground_tile_{i}", friction)
        plant.RegisterVisualGeometry(world, X_WG @ X_GT, shape, f"ground_tile_{i}",
                                     np.array([0.6, 0.55, 0.5, 1.0]))
