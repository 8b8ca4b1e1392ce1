"""Writes humanoid.urdf beside this file: the drake-walk humanoid, from the tables below.

The URDF is generated (and checked in) so that every inertia follows from its link's
shape and mass by the box / cylinder / sphere formulas, and the masses sum exactly to
the paper's 67.68 kg. Run `python models/humanoid/make_humanoid_urdf.py` after editing a
table; tests/test_robot.py checks the file's numbers.

Frames: x forward, y left, z up; every link frame sits on its parent joint's axis and is
aligned with the pelvis frame when all joints are at zero (legs and arms hanging
straight down). SI units throughout.
"""

from dataclasses import dataclass, field
from pathlib import Path

TOTAL_MASS = 67.68  # [kg], the paper's robot (Sec. VI)

# Lengths [m].
HIP_Y = 0.09            # lateral hip offset: feet at y = +-0.09 with vertical legs
HIP_YAW_Z = -0.05       # pelvis origin to the hip-yaw joint
HIP_YAW_TO_ROLL = 0.05  # hip-yaw joint down to the hip roll/pitch axes
THIGH = 0.31            # hip pitch axis to knee axis
SHANK = 0.31            # knee axis to ankle axes
ANKLE_HEIGHT = 0.09     # ankle axes above the sole plane
ANKLE_BEHIND_SOLE = 0.034  # ankle axes behind the sole center (paper: c_x(0) = 0.034)
FOOT = (0.22, 0.12)     # sole rectangle, length x width
SOLE_SPHERE_RADIUS = 0.005
SHOULDER = (0.0, 0.21, 0.32)  # left shoulder center in the pelvis frame
UPPER_ARM = 0.25        # shoulder center to elbow axis
FOREARM = 0.22          # elbow axis to wrist
HAND = 0.08             # wrist pitch axis to the palm point
TORSO_BOX = (0.22, 0.32, 0.30)
TORSO_CENTER = (0.0, 0.0, 0.20)  # in the pelvis frame
NECK_Z = 0.36           # pelvis origin up to the neck

MU = 1.0                # Coulomb friction of the sole spheres
# Rubber soles: each corner sphere's contact stiffness [N/m] and Hunt-Crossley
# dissipation [s/m]. Standing, the 8 spheres deflect about 3 mm under the robot's weight
# (4 spheres, 6 mm, on one foot), so the load shared between two planted feet follows
# the CoM instead of millimetre errors of stiff position servos.
SOLE_STIFFNESS = 3.0e5
SOLE_DISSIPATION = 20.0
LEG_DAMPING = 0.3       # [N m s/rad]
ARM_DAMPING = 0.1

COLORS = {
    "pelvis": "0.25 0.25 0.28 1", "torso": "0.15 0.35 0.70 1", "head": "0.92 0.92 0.90 1",
    "joint": "0.35 0.35 0.38 1", "limb": "0.80 0.80 0.82 1", "foot": "0.10 0.10 0.10 1",
    "hand": "0.95 0.55 0.15 1", "visor": "0.05 0.05 0.10 1",
}


@dataclass
class Shape:
    """A primitive: kind 'box' (size), 'cylinder' (radius, length along z), 'sphere'."""
    kind: str
    dims: tuple
    xyz: tuple = (0.0, 0.0, 0.0)
    color: str = "limb"

    def urdf(self) -> str:
        if self.kind == "box":
            return f'<box size="{_f(self.dims)}"/>'
        if self.kind == "cylinder":
            return f'<cylinder radius="{self.dims[0]}" length="{self.dims[1]}"/>'
        return f'<sphere radius="{self.dims[0]}"/>'

    def inertia(self, m: float) -> tuple[float, float, float]:
        """Principal moments about the shape's center [kg m^2]."""
        if self.kind == "box":
            x, y, z = self.dims
            return (m * (y * y + z * z) / 12, m * (x * x + z * z) / 12,
                    m * (x * x + y * y) / 12)
        if self.kind == "cylinder":
            r, h = self.dims
            side = m * (3 * r * r + h * h) / 12
            return (side, side, m * r * r / 2)
        r = self.dims[0]
        return (0.4 * m * r * r,) * 3


@dataclass
class Link:
    """A rigid link: mass [kg], the shape its inertia comes from, extra visuals."""
    name: str
    mass: float
    body: Shape
    visuals: list = field(default_factory=list)
    collision: Shape | str | None = "body"   # "body": reuse the body shape


def _f(values) -> str:
    return " ".join(f"{v:.6g}" for v in values)


def _side_links(side: str, s: int) -> tuple[list[Link], list[tuple]]:
    """Links and joints of one side; s = +1 left, -1 right."""
    p = side + "_"
    sole_x, sole_z = ANKLE_BEHIND_SOLE, -ANKLE_HEIGHT
    foot_plate = Shape("box", (FOOT[0], FOOT[1], 0.03), (sole_x, 0, sole_z + 0.015), "foot")
    links = [
        Link(p + "hip_yaw_link", 0.8, Shape("cylinder", (0.04, 0.05), (0, 0, -0.025), "joint")),
        Link(p + "hip_roll_link", 1.2, Shape("box", (0.09, 0.07, 0.08), color="joint")),
        Link(p + "thigh", 6.0, Shape("cylinder", (0.06, THIGH), (0, 0, -THIGH / 2))),
        Link(p + "shank", 3.2, Shape("cylinder", (0.045, SHANK), (0, 0, -SHANK / 2))),
        Link(p + "ankle_link", 0.5, Shape("box", (0.05, 0.05, 0.05), color="joint"), collision=None),
        Link(p + "foot", 1.5, Shape("box", (FOOT[0], FOOT[1], 0.05), (sole_x, 0, sole_z + 0.025),
                                    "foot"),
             visuals=[foot_plate, Shape("box", (0.10, 0.08, 0.06), (0.0, 0, -0.03), "joint")],
             collision=None),
        Link(p + "shoulder_pitch_link", 0.5, Shape("sphere", (0.05,), color="joint"), collision=None),
        Link(p + "shoulder_roll_link", 0.6, Shape("box", (0.07, 0.07, 0.07), color="joint")),
        Link(p + "upper_arm", 2.2, Shape("cylinder", (0.045, UPPER_ARM), (0, 0, -UPPER_ARM / 2))),
        Link(p + "forearm", 1.3, Shape("cylinder", (0.04, FOREARM), (0, 0, -FOREARM / 2))),
        Link(p + "wrist_link", 0.3, Shape("sphere", (0.035,), color="joint"), collision=None),
        Link(p + "hand_link", 0.5, Shape("box", (0.04, 0.08, 0.10), (0, 0, -0.05), "hand")),
    ]
    # hip/shoulder roll limits are mirrored: + is outward for the left side.
    roll_leg = (-0.4, 0.8) if s > 0 else (-0.8, 0.4)
    roll_arm = (-0.3, 2.8) if s > 0 else (-2.8, 0.3)
    # (name, parent, child, xyz, axis, limits, effort [N m], velocity [rad/s], damping)
    joints = [
        (p + "hip_yaw", "pelvis", p + "hip_yaw_link", (0, s * HIP_Y, HIP_YAW_Z), (0, 0, 1),
         (-0.8, 0.8), 150, 8, LEG_DAMPING),
        (p + "hip_roll", p + "hip_yaw_link", p + "hip_roll_link", (0, 0, -HIP_YAW_TO_ROLL),
         (1, 0, 0), roll_leg, 250, 8, LEG_DAMPING),
        (p + "hip_pitch", p + "hip_roll_link", p + "thigh", (0, 0, 0), (0, 1, 0),
         (-2.0, 0.6), 250, 8, LEG_DAMPING),
        (p + "knee", p + "thigh", p + "shank", (0, 0, -THIGH), (0, 1, 0),
         (0.0, 2.4), 300, 10, LEG_DAMPING),
        (p + "ankle_pitch", p + "shank", p + "ankle_link", (0, 0, -SHANK), (0, 1, 0),
         (-1.2, 0.8), 250, 8, LEG_DAMPING),
        (p + "ankle_roll", p + "ankle_link", p + "foot", (0, 0, 0), (1, 0, 0),
         (-0.5, 0.5), 150, 8, LEG_DAMPING),
        (p + "shoulder_pitch", "torso", p + "shoulder_pitch_link",
         (SHOULDER[0], s * SHOULDER[1], SHOULDER[2]), (0, 1, 0), (-3.0, 1.0), 80, 8, ARM_DAMPING),
        (p + "shoulder_roll", p + "shoulder_pitch_link", p + "shoulder_roll_link", (0, 0, 0),
         (1, 0, 0), roll_arm, 80, 8, ARM_DAMPING),
        (p + "shoulder_yaw", p + "shoulder_roll_link", p + "upper_arm", (0, 0, 0), (0, 0, 1),
         (-1.6, 1.6), 60, 8, ARM_DAMPING),
        (p + "elbow", p + "upper_arm", p + "forearm", (0, 0, -UPPER_ARM), (0, 1, 0),
         (-2.4, 0.0), 60, 8, ARM_DAMPING),
        (p + "wrist_yaw", p + "forearm", p + "wrist_link", (0, 0, -FOREARM), (0, 0, 1),
         (-1.6, 1.6), 40, 10, ARM_DAMPING),
        (p + "wrist_pitch", p + "wrist_link", p + "hand_link", (0, 0, 0), (0, 1, 0),
         (-1.0, 1.0), 40, 10, ARM_DAMPING),
    ]
    return links, joints


def _link_xml(link: Link) -> str:
    ixx, iyy, izz = link.body.inertia(link.mass)
    out = [f'  <link name="{link.name}">',
           "    <inertial>",
           f'      <origin xyz="{_f(link.body.xyz)}" rpy="0 0 0"/>',
           f'      <mass value="{link.mass:.6g}"/>',
           f'      <inertia ixx="{ixx:.8g}" ixy="0" ixz="0" iyy="{iyy:.8g}" iyz="0" izz="{izz:.8g}"/>',
           "    </inertial>"]
    for i, shape in enumerate(link.visuals or [link.body]):
        out += [f'    <visual name="{link.name}_visual_{i}">',
                f'      <origin xyz="{_f(shape.xyz)}" rpy="0 0 0"/>',
                f"      <geometry>{shape.urdf()}</geometry>",
                f'      <material name="{shape.color}"/>',
                "    </visual>"]
    collision = link.body if link.collision == "body" else link.collision
    if collision is not None:
        out += [f'    <collision name="{link.name}_collision">',
                f'      <origin xyz="{_f(collision.xyz)}" rpy="0 0 0"/>',
                f"      <geometry>{collision.urdf()}</geometry>",
                "    </collision>"]
    if link.name.endswith("_foot"):
        sx, sz = ANKLE_BEHIND_SOLE, -ANKLE_HEIGHT + SOLE_SPHERE_RADIUS
        for cx, cy, tag in ((1, 1, "toe_left"), (1, -1, "toe_right"), (-1, 1, "heel_left"),
                            (-1, -1, "heel_right")):
            xyz = (sx + cx * FOOT[0] / 2, cy * FOOT[1] / 2, sz)
            out += [f'    <collision name="{link.name}_sole_{tag}">',
                    f'      <origin xyz="{_f(xyz)}" rpy="0 0 0"/>',
                    f'      <geometry><sphere radius="{SOLE_SPHERE_RADIUS}"/></geometry>',
                    "      <drake:proximity_properties>",
                    f'        <drake:mu_dynamic value="{MU}"/>',
                    f'        <drake:mu_static value="{MU}"/>',
                    f'        <drake:point_contact_stiffness value="{SOLE_STIFFNESS:g}"/>',
                    f'        <drake:hunt_crossley_dissipation value="{SOLE_DISSIPATION:g}"/>',
                    "      </drake:proximity_properties>",
                    "    </collision>"]
    out.append("  </link>")
    return "\n".join(out)


def _joint_xml(name, parent, child, xyz, axis, limits, effort, velocity, damping) -> str:
    return "\n".join([
        f'  <joint name="{name}" type="revolute">',
        f'    <parent link="{parent}"/>', f'    <child link="{child}"/>',
        f'    <origin xyz="{_f(xyz)}" rpy="0 0 0"/>', f'    <axis xyz="{_f(axis)}"/>',
        f'    <limit lower="{limits[0]}" upper="{limits[1]}" effort="{effort}" '
        f'velocity="{velocity}"/>',
        f'    <dynamics damping="{damping}" friction="0"/>', "  </joint>",
        f'  <transmission type="SimpleTransmission" name="{name}_transmission">',
        f'    <actuator name="{name}_actuator"/>', f'    <joint name="{name}"/>',
        "    <mechanicalReduction>1</mechanicalReduction>", "  </transmission>"])


def _fixed_xml(name, parent, child, xyz) -> str:
    return (f'  <joint name="{name}" type="fixed">\n    <parent link="{parent}"/>\n'
            f'    <child link="{child}"/>\n    <origin xyz="{_f(xyz)}" rpy="0 0 0"/>\n'
            "  </joint>")


def build() -> str:
    """The URDF text."""
    pelvis = Link("pelvis", 10.5, Shape("box", (0.18, 0.26, 0.12), color="pelvis"))
    links, joints = [pelvis], []
    for side, s in (("left", 1), ("right", -1)):
        side_links, side_joints = _side_links(side, s)
        links += side_links
        joints += side_joints
    limbs_mass = sum(link.mass for link in links)
    head_mass = 3.8
    torso_mass = TOTAL_MASS - limbs_mass - head_mass   # the rest of the body's mass
    torso = Link("torso", torso_mass, Shape("box", TORSO_BOX, TORSO_CENTER, "torso"))
    head = Link("head", head_mass, Shape("sphere", (0.10,), (0, 0, 0.12), "head"),
                visuals=[Shape("sphere", (0.10,), (0, 0, 0.12), "head"),
                         Shape("cylinder", (0.035, 0.06), (0, 0, 0.01), "joint"),
                         Shape("box", (0.03, 0.14, 0.05), (0.085, 0, 0.13), "visor")])
    links[1:1] = [torso, head]
    out = ['<?xml version="1.0"?>',
           "<!-- Generated by make_humanoid_urdf.py; edit that file, not this one. -->",
           '<robot name="drake_walk_humanoid" xmlns:drake="http://drake.mit.edu">']
    out += [f'  <material name="{k}"><color rgba="{v}"/></material>' for k, v in COLORS.items()]
    out += [_link_xml(link) for link in links]
    out += [_fixed_xml("torso_joint", "pelvis", "torso", (0, 0, 0)),
            _fixed_xml("neck_joint", "torso", "head", (0, 0, NECK_Z))]
    out += [_joint_xml(*j) for j in joints]
    for side in ("left", "right"):
        out.append(f'  <frame name="{side}_sole" link="{side}_foot" '
                   f'xyz="{_f((ANKLE_BEHIND_SOLE, 0, -ANKLE_HEIGHT))}" rpy="0 0 0"/>')
        out.append(f'  <frame name="{side}_hand" link="{side}_hand_link" xyz="0 0 {-HAND}" rpy="0 0 0"/>')
    # The humanoid never collides with itself: only with the world (ground contact, falls).
    out.append('  <drake:collision_filter_group name="humanoid_self">')
    out += [f'    <drake:member link="{link.name}"/>' for link in links]
    out += ['    <drake:ignored_collision_filter_group name="humanoid_self"/>',
            "  </drake:collision_filter_group>", "</robot>", ""]
    return "\n".join(out)


if __name__ == "__main__":
    path = Path(__file__).resolve().parent / "humanoid.urdf"
    path.write_text(build())
    print(f"wrote {path}")
