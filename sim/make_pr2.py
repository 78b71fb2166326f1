"""Write sim/pr2.urdf: a PR2 of primitive shapes on the real robot's kinematic chain.

Joint origins, axes, limits, link masses and shape sizes come from
shared/reference/pr2_kinematics.md (from PR2/pr2_common's pr2_description,
BSD). No meshes. Run `python sim/make_pr2.py` after changing the tables.
The base is fixed (no casters), the transmission helpers and the gap
joint are left out, and the finger joints are plain revolute joints that
the sim drives together (PyBullet ignores URDF mimic tags).
"""

from __future__ import annotations

from pathlib import Path
from xml.sax.saxutils import quoteattr

PI = 3.141592653589793
GREY, DARK, WHITE, BLUE = "0.55 0.57 0.6 1", "0.15 0.15 0.17 1", "0.9 0.9 0.9 1", "0.2 0.35 0.6 1"


def box(size, xyz=(0, 0, 0), color=GREY):
    return ("box", f'size="{size[0]} {size[1]} {size[2]}"', xyz, (0, 0, 0), color)


def cylinder_x(radius, length, xyz=(0, 0, 0), color=GREY):
    return ("cylinder", f'radius="{radius}" length="{length}"', xyz, (0, PI / 2, 0), color)


def link(name, mass=0.001, com=(0, 0, 0), inertia=(1e-6, 1e-6, 1e-6), shape=None):
    """A link; frames without a body get the source's placeholder 1 g."""
    parts = [f"  <link name={quoteattr(name)}>"]
    if mass:
        parts.append(f'    <inertial><origin xyz="{com[0]} {com[1]} {com[2]}"/><mass value="{mass}"/>'
                     f'<inertia ixx="{inertia[0]}" ixy="0" ixz="0" iyy="{inertia[1]}" iyz="0" izz="{inertia[2]}"/>'
                     f"</inertial>")
    if shape:
        kind, attrs, xyz, rpy, color = shape
        origin = f'<origin xyz="{xyz[0]} {xyz[1]} {xyz[2]}" rpy="{rpy[0]} {rpy[1]} {rpy[2]}"/>'
        geometry = f"<geometry><{kind} {attrs}/></geometry>"
        parts.append(f'    <visual>{origin}{geometry}<material name="m_{name}"><color rgba="{color}"/></material></visual>')
        parts.append(f"    <collision>{origin}{geometry}</collision>")
    parts.append("  </link>")
    return "\n".join(parts)


def joint(name, kind, parent, child, xyz=(0, 0, 0), rpy=(0, 0, 0), axis=None, limits=None):
    parts = [f'  <joint name={quoteattr(name)} type="{kind}">',
             f'    <parent link="{parent}"/><child link="{child}"/>',
             f'    <origin xyz="{xyz[0]} {xyz[1]} {xyz[2]}" rpy="{rpy[0]} {rpy[1]} {rpy[2]}"/>']
    if axis:
        parts.append(f'    <axis xyz="{axis[0]} {axis[1]} {axis[2]}"/>')
    if limits:
        lower, upper, velocity, effort = limits
        lower_upper = "" if kind == "continuous" else f'lower="{lower}" upper="{upper}" '
        parts.append(f'    <limit {lower_upper}velocity="{velocity}" effort="{effort}"/>')
    parts.append("  </joint>")
    return "\n".join(parts)


def arm(side: str) -> list[str]:
    s = -1.0 if side == "r" else 1.0
    p = f"{side}_"
    pan_limits = (-2.285398, 0.714602) if side == "r" else (-0.714602, 2.285398)
    roll_limits = (-3.90, 0.80) if side == "r" else (-0.80, 3.90)
    upper_arm_com = (0.21398, -0.01621, -0.0002) if side == "r" else (0.21405, 0.01658, -0.00057)
    out = [
        link(p + "shoulder_pan_link", 25.799322, (-0.001201, 0.024513, -0.098231), (0.86618, 0.87422, 0.27354),
             box((0.195, 0.254, 0.633), (-0.0295, 0, -0.1745), BLUE)),
        joint(p + "shoulder_pan_joint", "revolute", "torso_lift_link", p + "shoulder_pan_link", (0, s * 0.188, 0),
              axis=(0, 0, 1), limits=(*pan_limits, 2.088, 30)),
        link(p + "shoulder_lift_link", 2.74988, (0.02195, -0.02664, -0.03127), (0.021056, 0.021272, 0.019758),
             box((0.249, 0.153, 0.254), (0, 0, 0), GREY)),
        joint(p + "shoulder_lift_joint", "revolute", p + "shoulder_pan_link", p + "shoulder_lift_link", (0.1, 0, 0),
              axis=(0, 1, 0), limits=(-0.5236, 1.3963, 2.082, 30)),
        link(p + "upper_arm_roll_link", 0.1, inertia=(0.01, 0.01, 0.01)),
        joint(p + "upper_arm_roll_joint", "revolute", p + "shoulder_lift_link", p + "upper_arm_roll_link",
              axis=(1, 0, 0), limits=(*roll_limits, 3.27, 30)),
        link(p + "upper_arm_link", 6.01769, upper_arm_com, (0.015377, 0.074737, 0.076088),
             cylinder_x(0.08, 0.4, (0.216, 0, 0), WHITE)),
        joint(p + "upper_arm_joint", "fixed", p + "upper_arm_roll_link", p + "upper_arm_link"),
        link(p + "elbow_flex_link", 1.90327, (0.01014, 0.00032, -0.01211), (0.0034654, 0.0044161, 0.0035916),
             box((0.12, 0.093, 0.16), (0, 0, 0), GREY)),
        joint(p + "elbow_flex_joint", "revolute", p + "upper_arm_link", p + "elbow_flex_link", (0.4, 0, 0),
              axis=(0, 1, 0), limits=(-2.3213, 0.0, 3.3, 30)),
        link(p + "forearm_roll_link", 0.1, inertia=(0.01, 0.01, 0.01)),
        joint(p + "forearm_roll_joint", "continuous", p + "elbow_flex_link", p + "forearm_roll_link",
              axis=(1, 0, 0), limits=(0, 0, 3.6, 30)),
        link(p + "forearm_link", 2.57968, (0.18791, -0.00017, -0.00912), (0.0036486, 0.0150774, 0.0165931),
             cylinder_x(0.06, 0.2, (0.19, 0, 0.006), WHITE)),
        joint(p + "forearm_joint", "fixed", p + "forearm_roll_link", p + "forearm_link"),
        link(p + "wrist_flex_link", 0.61402, (-0.00157, 0, -0.00075), (0.00065166, 0.00019824, 0.0006445),
             box((0.065, 0.043, 0.078), (0, 0, 0), GREY)),
        joint(p + "wrist_flex_joint", "revolute", p + "forearm_link", p + "wrist_flex_link", (0.321, 0, 0),
              axis=(0, 1, 0), limits=(-2.18, 0.0, 3.078, 10)),
        link(p + "wrist_roll_link", 0.1, inertia=(0.01, 0.01, 0.01)),
        joint(p + "wrist_roll_joint", "continuous", p + "wrist_flex_link", p + "wrist_roll_link",
              axis=(1, 0, 0), limits=(0, 0, 3.6, 10)),
        link(p + "gripper_palm_link", 0.58007, (0.06623, 0.00053, -0.00119), (0.00035224, 0.00067741, 0.00086563),
             box((0.07, 0.101, 0.0485), (0.085, 0, 0), DARK)),
        joint(p + "gripper_palm_joint", "fixed", p + "wrist_roll_link", p + "gripper_palm_link"),
        link(p + "gripper_tool_frame"),
        joint(p + "gripper_tool_joint", "fixed", p + "gripper_palm_link", p + "gripper_tool_frame", (0.18, 0, 0)),
    ]
    for finger, y, sign in (("l", 0.01, 1), ("r", -0.01, -1)):
        name = f"{p}gripper_{finger}_finger"
        out += [
            link(name + "_link", 0.17, (0.036, sign * 0.0173, 0), (7.7e-5, 1.97e-4, 1.81e-4),
                 box((0.07, 0.02, 0.05), (0.05, sign * 0.012, 0), DARK)),
            joint(name + "_joint", "revolute", p + "gripper_palm_link", name + "_link", (0.07691, y, 0),
                  axis=(0, 0, sign), limits=(0.0, 0.548, 0.5, 1000)),
            link(name + "_tip_link", 0.04419, (0.00423, sign * 0.00284, 0), (8.37e-6, 9.871e-6, 1.5418e-5),
                 box((0.05, 0.012, 0.022), (0.0025, sign * 0.0065, 0), DARK)),
            joint(name + "_tip_joint", "revolute", name + "_link", name + "_tip_link", (0.09137, sign * 0.00495, 0),
                  axis=(0, 0, -sign), limits=(0.0, 0.548, 0.5, 1000)),
        ]
    return out


def robot() -> str:
    parts = [
        '<?xml version="1.0"?>',
        "<!-- Generated by sim/make_pr2.py from shared/reference/pr2_kinematics.md; do not edit by hand. -->",
        '<robot name="pr2">',
        link("base_footprint"),
        link("base_link", 116.0, (-0.061, 0, 0.1465), (5.6522, 5.6695, 3.6832),
             box((0.668, 0.668, 0.23), (0, 0, 0.115), DARK)),
        joint("base_footprint_joint", "fixed", "base_footprint", "base_link", (0, 0, 0.051)),
        link("torso_lift_link", 36.248046, (-0.1, 0, -0.0885), (2.7717, 2.51, 0.5264),
             box((0.4, 0.527, 0.157), (-0.088, 0, 0.2355), GREY)),
        joint("torso_lift_joint", "prismatic", "base_link", "torso_lift_link", (-0.05, 0, 0.739675),
              axis=(0, 0, 1), limits=(0.0, 0.33, 0.013, 10000)),
        link("torso_column_link", 0.001, shape=box((0.27, 0.33, 0.663), (-0.152, 0, -0.1745), GREY)),
        joint("torso_column_joint", "fixed", "torso_lift_link", "torso_column_link"),
        link("head_pan_link", 6.339, (0.010907, 0.031693, 0.090507), (0.032498, 0.046546, 0.057653),
             box((0.258, 0.321, 0.145), (0.016, 0.001, 0.007), GREY)),
        joint("head_pan_joint", "revolute", "torso_lift_link", "head_pan_link", (-0.01707, 0, 0.38145),
              axis=(0, 0, 1), limits=(-3.007, 3.007, 6.0, 2.645)),
        link("head_tilt_link", 4.479, (0.001716, -0.019556, 0.055002), (0.024223, 0.054723, 0.067306),
             box((0.264, 0.294, 0.109), (-0.051, 0, 0.101), WHITE)),
        joint("head_tilt_joint", "revolute", "head_pan_link", "head_tilt_link", (0.068, 0, 0),
              axis=(0, 1, 0), limits=(-0.471238, 1.39626, 5.0, 18)),
        link("head_plate_frame"),
        joint("head_plate_frame_joint", "fixed", "head_tilt_link", "head_plate_frame", (0.0232, 0, 0.0645)),
        link("wide_stereo_link"),
        joint("wide_stereo_frame_joint", "fixed", "head_plate_frame", "wide_stereo_link", (0.045, 0.03, 0.0501)),
        link("wide_stereo_optical_frame"),
        joint("wide_stereo_optical_frame_joint", "fixed", "wide_stereo_link", "wide_stereo_optical_frame",
              rpy=(-PI / 2, 0, -PI / 2)),
        *arm("r"),
        *arm("l"),
        "</robot>",
    ]
    return "\n".join(parts) + "\n"


if __name__ == "__main__":
    (Path(__file__).parent / "pr2.urdf").write_text(robot())
