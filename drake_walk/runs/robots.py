"""`drake-walk robots`: the bundled robots and the figures a user chooses one by."""


from drake_walk.robots import bundled_robots, load_robot_description, make_robot_plant


def robot_facts(name: str) -> dict:
    """Mass, joints per limb, leg length, sole size, nominal CoM height and the model of
    a robot (a bundled name or a description file), measured on its model."""
    description = load_robot_description(name)
    plant, robot = make_robot_plant(description)
    context = plant.CreateDefaultContext()
    return dict(
        name=description.name,
        mass_kg=float(plant.CalcTotalMass(context)),
        leg_joints=[len(limb.joint_names) for limb in robot.legs],
        arm_joints=[len(limb.joint_names) for limb in robot.arms],
        held_joints=len(description.held_joints),
        leg_length_m=robot.leg_length(),
        sole_m=(description.legs[0].sole.length, description.legs[0].sole.width),
        nominal_com_height_m=description.nominal_com_height,
        model=description.model)


def robots_table(names=None) -> str:
    """A Markdown table of robots (default: every bundled one; see robot_facts)."""
    rows = ["| robot | mass | joints: legs / arms / other | leg (hip-ankle, joints at "
            "zero) | sole (length x width) | nominal CoM height | model |",
            "| --- | --- | --- | --- | --- | --- | --- |"]
    for name in names or bundled_robots():
        f = robot_facts(name)
        limbs = " / ".join(" + ".join(str(n) for n in counts) or "0"
                           for counts in (f["leg_joints"], f["arm_joints"]))
        rows.append(
            f"| {f['name']} | {f['mass_kg']:.2f} kg | {limbs} / {f['held_joints']} | "
            f"{f['leg_length_m']:.3f} m | {f['sole_m'][0]:.3f} x {f['sole_m'][1]:.3f} m "
            f"| {f['nominal_com_height_m']:.3f} m | `{f['model']}` |")
    return "\n".join(rows)
