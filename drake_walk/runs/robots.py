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


def check_report(robot: str):
    """`drake-walk robots check`: the report on a robot (a bundled name or a description
    file) with its own gait (drake_walk.robots.checks.check_robot)."""
    from drake_walk.robots.checks import check_robot

    return check_robot(load_robot_description(robot))


def draft_description(model: str, out_file: str, packages=()) -> str:
    """`drake-walk robots new`: drafts a description of `model` (drake_walk.robots.
    drafting), checks that it loads, writes it to `out_file` (a .yaml file, written
    whole or not at all) and returns what to print: where it went and the check's
    table, with its problems if any."""
    import os
    import tempfile
    from pathlib import Path

    from drake_walk.common.errors import InputError
    from drake_walk.robots.checks import check_robot
    from drake_walk.robots.drafting import draft

    target = Path(out_file)
    if target.suffix.lower() not in (".yaml", ".yml"):
        raise InputError(f"--out '{out_file}': a description is a .yaml file")
    if target.is_dir():
        raise InputError(f"--out '{out_file}' is a folder: name a .yaml file")
    if not target.resolve().parent.is_dir():
        raise InputError(f"--out '{out_file}': the folder {target.resolve().parent} "
                         f"does not exist")
    derived = target.resolve().parent / f"{target.stem}.drake_walk.urdf"
    drafted = draft(model, list(packages), derived_name=derived.name)
    folder = target.resolve().parent
    written = []
    try:
        if drafted.derived_model:
            written.append(_write_atomically(folder, derived, drafted.derived_model))
        handle, temp = tempfile.mkstemp(dir=folder, prefix=".draft-", suffix=target.suffix)
        try:
            with os.fdopen(handle, "w") as stream:
                stream.write(drafted.text)
            description = load_robot_description(temp)
            report = check_robot(description)
            os.replace(temp, target)
        finally:
            if os.path.exists(temp):
                os.unlink(temp)
    except BaseException:
        for path in written:
            path.unlink(missing_ok=True)
        raise
    lines = [f"robots new: wrote {out_file}"
             + (f" and {derived} (the model with a root link turned x forward)"
                if drafted.derived_model else ""), report.table()]
    lines += [f"check: {problem.line()}" for problem in report.problems]
    lines.append(f"robot '{report.name}': "
                 + (f"{len(report.problems)} problems: edit the file, then drake-walk "
                    f"robots check {out_file}" if report.problems else "no problem found"))
    return "\n".join(lines)


def _write_atomically(folder, path, text: str):
    import os
    import tempfile

    handle, temp = tempfile.mkstemp(dir=folder, prefix=".draft-", suffix=".urdf")
    with os.fdopen(handle, "w") as stream:
        stream.write(text)
    os.replace(temp, path)
    return path
