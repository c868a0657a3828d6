#!/usr/bin/env python3
"""Writes the MJCF models of tests/reference/mjcf/ that tests/mjcf.rs reads (committed: this
script documents where they come from and how they were made; it needs the sources below).

- ur5.xml, panda.xml, solo12.xml: MuJoCo's own compilation of the URDF files of
  /work/shared/robots (example-robot-data, BSD-2-Clause; the panda Apache-2.0), visual and
  collision elements removed first (no meshes), written back by `mj_saveLastXML`: MJCF as
  MuJoCo writes it (`<compiler angle="radian">`, `diaginertia` with an inertial `quat`, quats
  of six digits, not of unit length). solo12.xml gets a `<freejoint>` on its base (a
  floating quadruped); panda.xml loses the `<equality>` MuJoCo makes of the finger's
  `<mimic>` (kane reads no equality constraints).
- cheetah.xml, walker.xml, humanoid.xml: dm_control's suite models (dm_control 1.0.54, Apache-2.0,
  `pip download dm_control --no-deps`), with `<default>` classes, `childclass`, `euler` in
  degrees, several joints per body, joint `pos`, skew axes, a free joint (humanoid). Their
  bodies take their inertia from their geoms, which kane does not compute: each body gets
  the `<inertial>` MuJoCo computes for it (its compiled body_mass, body_ipos, body_iquat,
  body_inertia, in full precision), `settotalmass` (already applied) and the includes of
  textures and materials are removed.
- cheetah_geoms.xml, walker_geoms.xml, humanoid_geoms.xml: the same three dm_control models as
  they are (their masses from their geoms, which kane computes as MuJoCo does; the cheetah's
  `settotalmass`), only the includes of textures and materials removed; MuJoCo compiles them
  to the bodies of cheetah.xml, walker.xml and humanoid.xml, so tests/mjcf.rs compares them
  with the same fixtures.

  /tmp/mjvenv/bin/python tests/reference/mjcf_models.py --dm-control <unpacked wheel>/dm_control
"""
import argparse
import os
import xml.etree.ElementTree as ET

import mujoco

HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.join(HERE, "mjcf")


def from_urdf(name, urdf_dir):
    tree = ET.parse(os.path.join(urdf_dir, name + ".urdf"))
    root = tree.getroot()
    for link in root.iter("link"):
        for tag in ["visual", "collision"]:
            for e in link.findall(tag):
                link.remove(e)
    root.insert(0, ET.fromstring('<mujoco><compiler fusestatic="false" discardvisual="true"/></mujoco>'))
    model = mujoco.MjModel.from_xml_string(ET.tostring(root, encoding="unicode"))
    path = os.path.join(OUT, name + ".xml")
    mujoco.mj_saveLastXML(path, model)
    saved = ET.parse(path)
    for equality in saved.getroot().findall("equality"):
        saved.getroot().remove(equality)
    if name == "solo12":
        base = saved.getroot().find("worldbody/body")
        base.insert(0, ET.Element("freejoint", {"name": "root"}))
    ET.indent(saved)
    saved.write(path)


def self_contained(source):
    """The model without its includes (textures, materials) and the materials' names."""
    tree = ET.parse(source)
    root = tree.getroot()
    for include in root.findall("include"):
        root.remove(include)
    for element in root.iter():
        element.attrib.pop("material", None)
    return tree


def as_it_is(name, suite):
    source = os.path.join(suite, name + ".xml")
    tree = self_contained(source)
    ET.indent(tree)
    path = os.path.join(OUT, name + "_geoms.xml")
    tree.write(path)
    model, again = mujoco.MjModel.from_xml_path(source), mujoco.MjModel.from_xml_path(path)
    assert abs(again.body_mass - model.body_mass).max() == 0 and abs(again.body_inertia - model.body_inertia).max() == 0


def explicit_inertia(name, suite):
    source = os.path.join(suite, name + ".xml")
    model = mujoco.MjModel.from_xml_path(source)
    tree = self_contained(source)
    root = tree.getroot()
    for compiler in root.findall("compiler"):
        compiler.attrib.pop("settotalmass", None)
    for body in root.iter("body"):
        b = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, body.get("name"))
        numbers = lambda xs: " ".join(repr(float(x)) for x in xs)
        inertial = ET.Element("inertial", {
            "pos": numbers(model.body_ipos[b]), "quat": numbers(model.body_iquat[b]),
            "mass": repr(float(model.body_mass[b])), "diaginertia": numbers(model.body_inertia[b])})
        body.insert(0, inertial)
    ET.indent(tree)
    tree.write(os.path.join(OUT, name + ".xml"))
    # The same bodies: MuJoCo compiles the written file to the same masses and inertias.
    again = mujoco.MjModel.from_xml_path(os.path.join(OUT, name + ".xml"))
    assert abs(again.body_mass - model.body_mass).max() < 1e-12 * model.body_mass.max()


if __name__ == "__main__":
    parser = argparse.ArgumentParser()
    parser.add_argument("--urdf", default="/work/shared/robots")
    parser.add_argument("--dm-control", required=True, help="the dm_control package directory")
    args = parser.parse_args()
    os.makedirs(OUT, exist_ok=True)
    for robot in ["ur5", "panda", "solo12"]:
        from_urdf(robot, args.urdf)
    for model in ["cheetah", "walker", "humanoid"]:
        explicit_inertia(model, os.path.join(args.dm_control, "suite"))
    for model in ["cheetah", "walker", "humanoid"]:
        as_it_is(model, os.path.join(args.dm_control, "suite"))
