"""Known terrain features of a scenario's ground, and plain queries of their surface.

A scenario's `ground` (drake_walk.config.GroundConfig) lists ramps, stairs and steps
(platforms) along world x. Each spans the floor's whole width (y) and changes the floor's
level along x: the ground is a profile z(x), flat at z = 0 before the first feature,

- a ramp rises (angle > 0) or falls (< 0) by length tan(angle) over `length`, and the
  floor continues flat at its far end's height; a ramp may also slope sideways
  instead (`cross_angle_degrees`: its surface rises toward +y by tan(cross angle) per
  metre, about y = 0): a sideways ramp is a strip of floor tilted about x, meeting
  the level floor at its ends with a kerb up on one side and down on the other;
- stairs climb (`direction` up) or descend (down) `count` risers of `rise` every `run`,
  and the floor continues flat at the last tread's height, the first `landing` metres of
  it reserved (no other feature may start on the landing);
- a step (platform) is a block `height` above the floor for `length`, the floor
  continuing at its old height after it.

Features must not overlap. Every surface is the top of a block that reaches down into
the ground (drake_walk.plant.ground), so none floats. A feature with `known` false is
simulated but not told to the controller (like the tilt and the tiles): the planners
see the profile of the known features only (`terrain_profile(ground, known_only=True)`).

The queries are pure functions of a `TerrainProfile` (no simulator): `height(x, y)`,
`normal(x, y)`, and `sole_surface` (which surface, if any, holds a whole sole rectangle).
"""

import bisect
import math
from dataclasses import dataclass

import numpy as np

from drake_walk.common.errors import InputError

# The steepest ramp the scenario accepts [degrees] (and it must be within friction).
MAX_RAMP_DEGREES = 20.0
# A surface boundary this close [m] to a sole's edge still counts as under the sole.
EDGE_TOLERANCE = 1e-9


@dataclass
class RampConfig:
    """A ramp along x: it starts at x = `start` and rises `length` tan(angle) by its end;
    the floor continues flat at the top."""

    start: float = 1.0  # [m], x where the ramp begins
    length: float = 1.0  # [m], horizontal length
    angle_degrees: float = 5.0  # [degrees], > 0 up along +x, < 0 down
    # [degrees], the surface's tilt about x: > 0 rises toward +y (the walker's left)
    cross_angle_degrees: float = 0.0
    known: bool = True  # told to the planners (false: a surprise to the controller)


@dataclass
class StairsConfig:
    """`count` stairs along x from x = `start`: a riser of `rise` every `run`, up or down;
    the floor continues flat at the last tread's height after it, its first `landing`
    metres kept free of other features."""

    start: float = 1.0  # [m], x of the first riser
    rise: float = 0.12  # [m], height of each riser
    run: float = 0.25  # [m], depth of each tread
    count: int = 4
    direction: str = "up"  # "up" along +x, or "down"
    landing: float = 1.0  # [m], the flat top (bottom) after the last riser
    known: bool = True


@dataclass
class StepConfig:
    """A platform `height` above the floor from x = `start` for `length`."""

    start: float = 1.0  # [m]
    length: float = 1.0  # [m]
    height: float = 0.05  # [m], > 0
    known: bool = True


def _number(name: str, value, low=None, high=None, strict_low=False) -> None:
    if isinstance(value, bool) or not isinstance(value, (int, float)) \
            or not math.isfinite(value):
        raise InputError(f"{name} = {value!r}: must be a finite number")
    if low is not None and (value <= low if strict_low else value < low):
        raise InputError(f"{name} = {value!r}: must be {'>' if strict_low else '>='} "
                         f"{low:g}")
    if high is not None and value > high:
        raise InputError(f"{name} = {value!r}: must be <= {high:g}")


def validate_features(ground) -> None:
    """InputError naming the field (`ground.ramps[0].angle_degrees`, ...) for a feature
    out of range, a ramp steeper than the ground's friction holds, or two features
    that overlap."""
    for i, ramp in enumerate(ground.ramps):
        name = f"ground.ramps[{i}]"
        _number(f"{name}.start", ramp.start)
        _number(f"{name}.length", ramp.length, 0.0, strict_low=True)
        _number(f"{name}.angle_degrees", ramp.angle_degrees)
        _number(f"{name}.cross_angle_degrees", ramp.cross_angle_degrees)
        for field_name in ("angle_degrees", "cross_angle_degrees"):
            value = getattr(ramp, field_name)
            if abs(value) > MAX_RAMP_DEGREES:
                raise InputError(f"{name}.{field_name} = {value!r}: must be within "
                                 f"+-{MAX_RAMP_DEGREES:g} degrees")
        if (ramp.angle_degrees == 0) == (ramp.cross_angle_degrees == 0):
            raise InputError(f"{name}.cross_angle_degrees = {ramp.cross_angle_degrees!r}"
                             f": a ramp slopes along x (angle_degrees) or sideways "
                             f"(cross_angle_degrees): exactly one of them nonzero")
        # Standing still on the ramp needs tan(steepest slope) <= mu; walking needs
        # some margin.
        limit = math.degrees(math.atan(ground.friction))
        steepest = math.degrees(math.atan(math.hypot(
            math.tan(math.radians(ramp.angle_degrees)),
            math.tan(math.radians(ramp.cross_angle_degrees)))))
        if steepest >= limit:
            field_name = ("angle_degrees" if abs(ramp.angle_degrees)
                          >= abs(ramp.cross_angle_degrees) else "cross_angle_degrees")
            raise InputError(f"{name}.{field_name} = {getattr(ramp, field_name)!r}: "
                             f"steeper than ground.friction = {ground.friction:g} holds "
                             f"(a sole slides beyond {limit:.3g} degrees of slope)")
    for i, stairs in enumerate(ground.stairs):
        name = f"ground.stairs[{i}]"
        _number(f"{name}.start", stairs.start)
        # rise 0: flat treads (a campaign's zero), merged into one surface.
        _number(f"{name}.rise", stairs.rise, 0.0, 0.5)
        _number(f"{name}.run", stairs.run, 0.0, 2.0, strict_low=True)
        if isinstance(stairs.count, bool) or not isinstance(stairs.count, int) \
                or not 1 <= stairs.count <= 100:
            raise InputError(f"{name}.count = {stairs.count!r}: must be an integer in "
                             f"[1, 100]")
        if stairs.direction not in ("up", "down"):
            raise InputError(f"{name}.direction = {stairs.direction!r}: must be 'up' or "
                             f"'down'")
        _number(f"{name}.landing", stairs.landing, 0.0)
    for i, step in enumerate(ground.steps):
        name = f"ground.steps[{i}]"
        _number(f"{name}.start", step.start)
        _number(f"{name}.length", step.length, 0.0, strict_low=True)
        # A platform of no height or below the floor is not one (a pit would be a hole
        # in the floor's block, which the ground does not model).
        _number(f"{name}.height", step.height, 0.0, 0.5, strict_low=True)
    extents = sorted(feature_extents(ground))
    for (start_a, end_a, name_a), (start_b, _, name_b) in zip(extents, extents[1:]):
        if start_b < end_a:
            raise InputError(f"{name_b}.start = {start_b!r}: overlaps {name_a} (from "
                             f"{start_a:g} to {end_a:g} m); features must not overlap")


def feature_extents(ground) -> list[tuple[float, float, str]]:
    """(start, end, field name) [m] along x of every feature (stairs with landing)."""
    extents = [(r.start, r.start + r.length, f"ground.ramps[{i}]")
               for i, r in enumerate(ground.ramps)]
    extents += [(s.start, s.start + s.count * s.run + s.landing, f"ground.stairs[{i}]")
                for i, s in enumerate(ground.stairs)]
    extents += [(s.start, s.start + s.length, f"ground.steps[{i}]")
                for i, s in enumerate(ground.steps)]
    return extents


@dataclass(frozen=True)
class Surface:
    """One plane of the profile, for x in [x0, x1): z = z0 + slope (x - x0) +
    cross_slope y."""

    x0: float  # [m], -inf for the first
    x1: float  # [m], +inf for the last
    z0: float  # [m], height at x0 and y = 0 (at x1 for the first, which is level)
    slope: float  # dz/dx
    cross_slope: float = 0.0  # dz/dy

    def height(self, x: float, y: float = 0.0) -> float:
        # A level surface has no x0 to measure from (the first starts at -inf).
        z = self.z0 + self.slope * (x - self.x0) if self.slope != 0.0 else self.z0
        return z + self.cross_slope * y if self.cross_slope != 0.0 else z

    @property
    def z1(self) -> float:
        return self.z0 + self.slope * (self.x1 - self.x0) if self.slope else self.z0


@dataclass(frozen=True)
class TerrainProfile:
    """The ground's surfaces along x, in order (module docstring); flat: one surface."""

    surfaces: tuple[Surface, ...]

    @property
    def flat(self) -> bool:
        return len(self.surfaces) == 1 and self.surfaces[0].z0 == 0.0 \
            and self.surfaces[0].cross_slope == 0.0

    def _index(self, x: float) -> int:
        starts = [s.x0 for s in self.surfaces[1:]]
        return bisect.bisect_right(starts, x)

    def height(self, x, y=None):
        """z [m] of the ground at world (x, y) (arrays too; y matters on a sideways
        slope only, and is 0 when not given)."""
        x_array = np.asarray(x, dtype=float)
        y_value = 0.0 if y is None else y
        if x_array.ndim == 0:
            return float(self.surfaces[self._index(float(x_array))].height(
                float(x_array), float(y_value)))
        # Vectorised for the swing checks, which ask at thousands of sole points.
        starts = np.array([s.x0 for s in self.surfaces[1:]])
        k = np.searchsorted(starts, x_array, side="right")
        x0 = np.array([s.x0 if s.slope else 0.0 for s in self.surfaces])[k]
        z0 = np.array([s.z0 for s in self.surfaces])[k]
        slope = np.array([s.slope for s in self.surfaces])[k]
        cross = np.array([s.cross_slope for s in self.surfaces])[k]
        return z0 + slope * (x_array - x0) + cross * np.broadcast_to(
            np.asarray(y_value, dtype=float), x_array.shape)

    def normal(self, x, y=None) -> np.ndarray:
        """The unit upward normal (3,) of the surface at x (the one starting there at
        an edge)."""
        surface = self.surfaces[self._index(float(x))]
        n = np.array([-surface.slope, -surface.cross_slope, 1.0])
        return n / np.linalg.norm(n)

    def sole_surface(self, x: float, y: float, yaw: float, length: float,
                     width: float) -> int | None:
        """The index of the surface that holds the whole sole rectangle (centered at
        (x, y), heading yaw, length x width [m]), or None if it lies across an edge."""
        half = 0.5 * (abs(math.cos(yaw)) * length + abs(math.sin(yaw)) * width)
        low, high = x - half, x + half
        k = self._index(x)
        surface = self.surfaces[k]
        if low >= surface.x0 - EDGE_TOLERANCE and high <= surface.x1 + EDGE_TOLERANCE:
            return k
        return None

    def edges(self) -> list[float]:
        """x [m] of every edge between surfaces."""
        return [s.x0 for s in self.surfaces[1:]]


def terrain_profile(ground, known_only: bool = True) -> TerrainProfile:
    """The profile of the ground's features (the known ones only, by default)."""
    features = []
    for ramp in ground.ramps:
        features.append((ramp.start, "ramp", ramp))
    for stairs in ground.stairs:
        features.append((stairs.start, "stairs", stairs))
    for step in ground.steps:
        features.append((step.start, "step", step))
    features.sort(key=lambda f: f[0])
    # Breakpoints (x, z at x and y = 0, slope and cross slope after x), level 0
    # before the first feature.
    pieces: list[tuple[float, float, float, float]] = []
    level = 0.0
    for start, kind, feature in features:
        if known_only and not feature.known:
            continue
        if kind == "ramp":
            slope = math.tan(math.radians(feature.angle_degrees))
            cross = math.tan(math.radians(feature.cross_angle_degrees))
            pieces.append((start, level, slope, cross))
            level += slope * feature.length
            pieces.append((start + feature.length, level, 0.0, 0.0))
        elif kind == "stairs":
            sign = 1.0 if feature.direction == "up" else -1.0
            for j in range(feature.count):
                level += sign * feature.rise
                pieces.append((start + j * feature.run, level, 0.0, 0.0))
        else:
            pieces.append((start, level + feature.height, 0.0, 0.0))
            pieces.append((start + feature.length, level, 0.0, 0.0))
    surfaces = []
    previous_x, previous_z, previous_slope, previous_cross = -math.inf, 0.0, 0.0, 0.0
    for x, z, slope, cross in pieces:
        if slope == previous_slope == 0.0 and cross == previous_cross == 0.0 \
                and z == previous_z:
            continue  # the same level goes on (stairs of rise 0): one surface
        surfaces.append(Surface(previous_x, x, previous_z, previous_slope, previous_cross))
        previous_x, previous_z, previous_slope, previous_cross = x, z, slope, cross
    surfaces.append(Surface(previous_x, math.inf, previous_z, previous_slope,
                            previous_cross))
    # The first surface is level at 0: its z0 is its height everywhere.
    return TerrainProfile(tuple(surfaces))

