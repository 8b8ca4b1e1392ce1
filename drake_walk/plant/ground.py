"""The ground under the simulated robot: flat, tilted, or with uneven tiles.

The ground is collision geometry of the plant's world body (what the soles touch) with
a slab drawn for the replay. The scenario's `ground` (drake_walk.config.GroundConfig)
says how it departs from a flat floor; the controller is not told.
"""

import math

import numpy as np
from pydrake.geometry import Box
from pydrake.math import RigidTransform, RollPitchYaw, RotationMatrix
from pydrake.multibody.plant import CoulombFriction

from drake_walk.config.perturbations import GroundConfig

GROUND_FRICTION = 1.0  # the default Coulomb coefficient
GROUND_DEPTH = 1.0  # [m], thickness of the ground box under z = 0
# Unevenness tiles reach this far beyond the sole on every side [m], so that a foot
# landing a little off its footprint still lands on its tile.
TILE_MARGIN = 0.03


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
    tiles = []
    for step in footsteps.steps:
        length, width = sole_sizes[int(step.side)]
        tiles.append(((step.x, step.y, step.yaw), length + 2 * TILE_MARGIN,
                      width + 2 * TILE_MARGIN,
                      float(rng.uniform(0.0, ground.unevenness))))
    return tiles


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
    plant.RegisterCollisionGeometry(
        world, X_WG @ RigidTransform([0.0, 0.0, -GROUND_DEPTH / 2]),
        Box(200.0, 200.0, GROUND_DEPTH), "ground", friction)
    plant.RegisterVisualGeometry(world, X_WG @ RigidTransform([0.0, 0.0, -0.01]),
                                 Box(8.0, 4.0, 0.02), "ground_visual",
                                 np.array([0.75, 0.75, 0.72, 1.0]))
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
