# Tests of loading vendor files as shipped: locked joints, mimic fingers, package folders, duplicate materials, and Drake's messages at the user's line.
"""Tests of :func:`drake_manip.robots.user_robot.add_user_robot` on vendor-style files.

Expected values: the kinematics and mass matrix of the full model (every joint
free, loaded from the unchanged file on a discrete plant) at the locked values,
the mimic relation written in the file, the motion x = F t^2 / (2 (m1 + m2)) of two
coupled fingers pushed apart in the hand, line numbers found by searching the
files' text, and the messages Drake's own parser gives for the unchanged files.
"""

import logging
import math
import shutil
import warnings
from pathlib import Path

import numpy as np
import pytest
from pydrake.geometry import Role
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import (AddMultibodyPlantSceneGraph, DiscreteContactApproximation,
                                     MultibodyPlant)
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder

from drake_manip.robots.user_robot import (UserRobotWarning, add_user_robot, add_user_robot_to_builder,
                                           make_user_plant)
from drake_manip.robots.urdf_sources import read_source, write_source

DATA = Path(__file__).parent / "data"
PACKAGE = DATA / "vendor_panda"
PANDA = PACKAGE / "urdf" / "panda_fingers.urdf"
DUPLICATE = PACKAGE / "urdf" / "duplicate_material.urdf"
CASES = DATA / "vendor_cases"
ARM = [f"panda_joint{i}" for i in range(1, 8)]
FINGERS = ("panda_finger_joint1", "panda_finger_joint2")
Q_ARM = np.array([0.3, -0.4, 0.2, -1.9, 0.1, 1.6, 0.5])  # inside every joint's limits


def _line_of(path, text, occurrence=1):
    """The 1-based line of the ``occurrence``-th line of ``path`` that contains ``text``."""
    hits = [n for n, line in enumerate(Path(path).read_text().splitlines(), 1) if text in line]
    return hits[occurrence - 1]


def _full_model():
    """The unchanged Panda-like file on a discrete plant: every joint free, the fingers coupled."""
    plant = MultibodyPlant(1e-3)
    Parser(plant).AddModels(str(PANDA))
    plant.WeldFrames(plant.world_frame(), plant.GetFrameByName("panda_link0"))
    plant.Finalize()
    return plant


def _set_joints(plant, context, values):
    for name, value in values.items():
        plant.GetJointByName(name).set_angle(context, value) if plant.GetJointByName(name).type_name() \
            == "revolute" else plant.GetJointByName(name).set_translation(context, value)


def test_locked_fingers_leave_no_constraint_and_the_full_models_kinematics_and_inertia():
    plant, robot = make_user_plant(PANDA, lock_joints={"panda_finger_joint1": 0.02})
    assert robot.locked_joints == {"panda_finger_joint1": 0.02, "panda_finger_joint2": 0.02}
    assert plant.num_positions() == plant.num_velocities() == plant.num_actuators() == 7
    assert plant.num_constraints() == 0
    assert robot.added_actuators == tuple(f"{j}_actuator" for j in ARM)
    full = _full_model()
    c, cf = plant.CreateDefaultContext(), full.CreateDefaultContext()
    plant.SetPositions(c, Q_ARM)
    _set_joints(full, cf, {**dict(zip(ARM, Q_ARM)), FINGERS[0]: 0.02, FINGERS[1]: 0.02})
    for body in ("panda_leftfinger", "panda_rightfinger", "panda_grasp", "panda_hand"):
        np.testing.assert_allclose(plant.GetFrameByName(body).CalcPoseInWorld(c).GetAsMatrix4(),
                                   full.GetFrameByName(body).CalcPoseInWorld(cf).GetAsMatrix4(), atol=1e-12)
    # Locking removes the fingers' coordinates: M and g of the arm are the full model's arm block.
    arm = [full.GetJointByName(j).velocity_start() for j in ARM]
    np.testing.assert_allclose(plant.CalcMassMatrix(c), full.CalcMassMatrix(cf)[np.ix_(arm, arm)],
                               rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(plant.CalcGravityGeneralizedForces(c),
                               full.CalcGravityGeneralizedForces(cf)[arm], rtol=1e-12, atol=1e-12)


def test_a_revolute_joint_locked_at_a_value_is_fixed_at_that_angle():
    locks = {"panda_joint7": 0.7, "panda_finger_joint1": 0.0}
    plant, robot = make_user_plant(PANDA, lock_joints=locks)
    assert plant.num_positions() == 6
    full = _full_model()
    c, cf = plant.CreateDefaultContext(), full.CreateDefaultContext()
    plant.SetPositions(c, Q_ARM[:6])
    _set_joints(full, cf, {**dict(zip(ARM[:6], Q_ARM[:6])), **locks, FINGERS[1]: 0.0})
    np.testing.assert_allclose(plant.GetFrameByName("panda_grasp").CalcPoseInWorld(c).GetAsMatrix4(),
                               full.GetFrameByName("panda_grasp").CalcPoseInWorld(cf).GetAsMatrix4(),
                               atol=1e-12)


def test_locking_the_mimic_follower_frees_the_leader_of_its_constraint():
    plant, robot = make_user_plant(PANDA, lock_joints={"panda_finger_joint2": 0.01})
    assert robot.locked_joints == {"panda_finger_joint2": 0.01}
    assert plant.num_positions() == 8 and plant.num_constraints() == 0  # a continuous plant loads it
    assert plant.HasJointActuatorNamed("panda_finger_joint1_actuator")


def test_bad_locks_name_the_joint_and_what_is_accepted():
    with pytest.raises(ValueError, match=r"lock_joints names 'finger', which is not a joint of .*"
                                         r"panda_fingers.urdf; its joints are \['panda_joint1', "):
        make_user_plant(PANDA, lock_joints={"finger": 0.0})
    line = _line_of(PANDA, '<joint name="panda_finger_joint1"')
    with pytest.raises(ValueError, match=r"lock_joints\['panda_finger_joint1'\] must lie within the joint's "
                                         rf"limits \[0.0, 0.04\] \(.*panda_fingers.urdf:{line}\), got 0.05"):
        make_user_plant(PANDA, lock_joints={"panda_finger_joint1": 0.05})
    with pytest.raises(ValueError, match=r"joint 'panda_hand_joint' is 'fixed'"):
        make_user_plant(PANDA, lock_joints={"panda_hand_joint": 0.0})
    with pytest.raises(TypeError, match=r"lock_joints\['panda_joint1'\] must be a real number"):
        make_user_plant(PANDA, lock_joints={"panda_joint1": "zero"})
    with pytest.raises(ValueError, match=r"lock_joints\['panda_joint1'\] must be finite"):
        make_user_plant(PANDA, lock_joints={"panda_joint1": math.nan})
    with pytest.raises(ValueError, match="lock_joints must be a mapping"):
        make_user_plant(PANDA, lock_joints=["panda_joint1"])


def test_mimic_fingers_on_a_continuous_plant_are_refused_at_load_time_with_the_remedies():
    message = (r"panda_fingers.urdf couples joints \('panda_finger_joint2' mimics 'panda_finger_joint1'\), "
               r"and a continuous plant \(time_step=0\) does not support constraints. Either lock the joints "
               r"\(lock_joints=\{'panda_finger_joint1': 0.0\}\) or use a discrete plant \(time_step > 0")
    with pytest.raises(ValueError, match=message):
        make_user_plant(PANDA)
    builder = DiagramBuilder()
    with pytest.raises(ValueError, match=message):
        add_user_robot_to_builder(builder, PANDA, time_step=0.0)
    tamsi = MultibodyPlant(1e-3)
    tamsi.set_discrete_contact_approximation(DiscreteContactApproximation.kTamsi)
    with pytest.raises(ValueError, match="TAMSI contact approximation does not support constraints"):
        add_user_robot(tamsi, PANDA)
    assert tamsi.num_bodies() == 1  # refused before anything was added


def test_on_a_discrete_plant_the_second_finger_follows_the_first():
    h, t_end, force = 1e-3, 0.1, 0.05
    plant = MultibodyPlant(h)
    robot = add_user_robot(plant, PANDA, geometry="none")
    plant.mutable_gravity_field().set_gravity_vector([0.0, 0.0, 0.0])
    plant.Finalize()
    assert plant.num_constraints() == 1 and plant.num_actuators() == 9
    tau = np.zeros(9)
    tau[plant.GetJointActuatorByName("panda_finger_joint1_actuator").input_start()] = force
    context = plant.CreateDefaultContext()
    q0 = 0.01
    _set_joints(plant, context, {**dict(zip(ARM, Q_ARM)), FINGERS[0]: q0, FINGERS[1]: q0})
    plant.get_actuation_input_port().FixValue(context, tau)
    simulator = Simulator(plant, context)
    simulator.AdvanceTo(t_end)
    q1 = plant.GetJointByName(FINGERS[0]).get_translation(context)
    q2 = plant.GetJointByName(FINGERS[1]).get_translation(context)
    assert q2 == pytest.approx(1.0 * q1 + 0.0, abs=2e-5)  # the file's mimic: multiplier 1, offset 0
    # The fingers push apart symmetrically in the hand, so the hand feels no net force:
    # both accelerate at F / (m1 + m2), discrete steps add (n + 1) / n to t^2 / 2.
    n = round(t_end / h)
    expected = q0 + force / (2 * 0.015) * h * h * n * (n + 1) / 2
    assert q1 == pytest.approx(expected, rel=0.03)
    assert robot.locked_joints == {}


def test_meshes_of_a_package_that_calls_itself_otherwise_resolve_in_the_folder_holding_the_file():
    builder = DiagramBuilder()
    plant, scene_graph, robot = add_user_robot_to_builder(
        builder, PANDA, time_step=1e-3, lock_joints={"panda_finger_joint1": 0.0})
    assert robot.dropped_geometry == ()
    text = PANDA.read_text()
    assert text.count('filename="package://vendor_description/') == 22
    inspector = scene_graph.model_inspector()
    assert inspector.num_geometries() == 22
    meshes = {Path(inspector.GetShape(g).source().path()) for g in inspector.GetAllGeometryIds()}
    assert meshes == {PACKAGE.resolve() / "meshes" / name for name in ("link.obj", "hand.obj", "finger.obj")}


def test_package_map_maps_a_package_name_to_a_folder(tmp_path):
    (tmp_path / "meshes").mkdir()
    shutil.copy(PACKAGE / "meshes" / "link.obj", tmp_path / "meshes" / "link.obj")
    plant, robot = make_user_plant(PANDA, geometry="readable", time_step=1e-3,
                                   package_map={"vendor_description": tmp_path})
    # The hand and finger meshes are not in the mapped folder: 3 links, a visual and a collision each.
    assert len(robot.dropped_geometry) == 6
    assert all(f"no file {tmp_path.resolve()}/meshes/" in line and "from package_map" in line
               for line in robot.dropped_geometry)
    with pytest.raises(ValueError, match=r"package_map\['vendor_description'\] must be an existing folder"):
        make_user_plant(PANDA, package_map={"vendor_description": tmp_path / "missing"})
    with pytest.raises(ValueError, match="package_map must be a mapping"):
        make_user_plant(PANDA, package_map=[tmp_path])


def test_a_material_defined_twice_loads_with_one_warning_at_its_real_line():
    builder = DiagramBuilder()
    plant, scene_graph = AddMultibodyPlantSceneGraph(builder, 0.0)
    # As shipped, Drake refuses the file as soon as the visuals' package resolves.
    parser = Parser(plant)
    parser.package_map().Add("vendor_description", str(PACKAGE))
    with pytest.raises(RuntimeError, match="Material 'carbon_fibre' was previously defined"):
        parser.AddModels(str(DUPLICATE))
    builder = DiagramBuilder()
    with pytest.warns(UserRobotWarning) as record:
        plant, scene_graph, robot = add_user_robot_to_builder(builder, DUPLICATE)
    line = _line_of(DUPLICATE, '<material name="carbon_fibre">', occurrence=2)
    first = _line_of(DUPLICATE, '<material name="carbon_fibre">', occurrence=1)
    assert [str(w.message) for w in record] == [
        f"{DUPLICATE}:{line}: material 'carbon_fibre' is defined again, differently (first at "
        f"{DUPLICATE}:{first}); the first definition is kept"]
    assert plant.num_positions() == 3 and robot.dropped_geometry == ()
    inspector = scene_graph.model_inspector()
    visuals = inspector.GetGeometries(plant.GetBodyFrameIdOrThrow(plant.GetBodyByName("shoulder_link").index()),
                                      Role.kIllustration)
    diffuse = inspector.GetIllustrationProperties(visuals[0]).GetProperty("phong", "diffuse")
    np.testing.assert_allclose([diffuse.r(), diffuse.g(), diffuse.b(), diffuse.a()], [0.792, 0.820, 0.933, 1.0])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        make_user_plant(DUPLICATE)  # dynamics only: the visual's redefinition is left out with it


def _drake_messages(path):
    """Drake's own warnings (its logger) and error for the unchanged file, on a plant without geometry."""
    records = []

    class Keep(logging.Filter):
        def filter(self, record):
            records.append(record.getMessage())
            return False

    keep = Keep()
    logging.getLogger("drake").addFilter(keep)
    plant = MultibodyPlant(0.0)
    try:
        Parser(plant).AddModels(str(path))
        error = None
    except RuntimeError as err:
        error = str(err)
    finally:
        logging.getLogger("drake").removeFilter(keep)
    return records, error


def test_drakes_warnings_and_errors_cite_the_users_file_and_line():
    path = (CASES / "drake_messages.urdf").resolve()
    drake_warnings, error = _drake_messages(path)
    assert error is None and len(drake_warnings) == 1
    assert drake_warnings[0].startswith(f"{path}:{_line_of(path, '<inertial>', occurrence=2)}: warning:")
    with pytest.warns(UserRobotWarning) as record:
        make_user_plant(path)  # its STL visual is dropped: the text Drake parses is an edited one
    assert [str(w.message) for w in record] == drake_warnings
    path = (CASES / "drake_error.urdf").resolve()
    _, error = _drake_messages(path)
    line = _line_of(path, '<joint name="elbow">')
    assert error.startswith(f"{path}:{line}: error: Transmission")
    with pytest.raises(ValueError) as raised:
        make_user_plant(path)
    assert str(raised.value) == error


def test_edited_text_keeps_every_element_on_its_line(tmp_path):
    for path in sorted(DATA.rglob("*.urdf")) + sorted(DATA.rglob("*.sdf")):
        root, lines = read_source(path)
        copy = tmp_path / path.name
        copy.write_text(write_source(root, lines))
        root2, lines2 = read_source(copy)
        assert [lines[e] for e in root.iter()] == [lines2[e] for e in root2.iter()], path
        assert [(e.tag, e.attrib) for e in root.iter()] == [(e.tag, e.attrib) for e in root2.iter()]


def test_an_explicit_floating_joint_from_the_world_is_welded_at_its_origin():
    plant, robot = make_user_plant(CASES / "floating_joint.urdf")
    assert robot.welded_base == "base_link"
    assert plant.num_positions() == 1 and robot.added_actuators == ("shoulder_actuator",)
    context = plant.CreateDefaultContext()
    np.testing.assert_allclose(plant.GetFrameByName("base_link").CalcPoseInWorld(context).translation(),
                               [0.0, 0.0, 0.5])  # the joint's <origin xyz="0 0 0.5">
    line = _line_of(CASES / "floating_joint.urdf", '<joint name="world_joint"')
    with pytest.raises(ValueError, match=rf"floating_joint.urdf:{line}: joint 'world_joint' is a floating "
                                         r"joint .* between 'world' and 'base_link'.*weld_base=True"):
        make_user_plant(CASES / "floating_joint.urdf", weld_base=False)


def test_a_floating_joint_between_two_links_is_refused(tmp_path):
    text = (CASES / "floating_joint.urdf").read_text().replace('type="revolute"', 'type="floating"')
    path = tmp_path / "free_arm.urdf"
    path.write_text(text)
    with pytest.raises(ValueError, match=r"joint 'shoulder' is a floating joint .* between 'base_link' "
                                         r"and 'arm'; a free body cannot be actuated"):
        make_user_plant(path)


def test_bad_files_and_arguments_are_named():
    with pytest.raises(TypeError, match="path must be a file path .* got None"):
        make_user_plant(None)
    with pytest.raises(TypeError, match="path must be a file path .* got 3"):
        add_user_robot(MultibodyPlant(0.0), 3)
    with pytest.raises(ValueError, match="path must be an existing URDF or SDF file, got .*vendor_cases'"):
        make_user_plant(CASES)
    line = _line_of(CASES / "negative_mass.urdf", '<mass value="-1"/>')
    with pytest.raises(ValueError, match=rf"negative_mass.urdf:{line}: link 'arm' has mass -1.0; "
                                         r"a mass must be finite and >= 0 \(kg\)"):
        make_user_plant(CASES / "negative_mass.urdf")
    with pytest.raises(ValueError, match=r"robot 'fixture' in .*fixed_only.urdf has no movable joints"):
        make_user_plant(CASES / "fixed_only.urdf")
    with pytest.raises(ValueError, match=r"has no movable joints \(locked: \['shoulder'\]\)"):
        make_user_plant(CASES / "floating_joint.urdf", lock_joints={"shoulder": 0.0})
    for bad in (0.0, -5.0, math.nan):
        with pytest.raises(ValueError, match="default_effort_limit must be"):
            make_user_plant(CASES / "floating_joint.urdf", default_effort_limit=bad)
    with pytest.raises(TypeError, match="default_effort_limit must be"):
        make_user_plant(CASES / "floating_joint.urdf", default_effort_limit="big")


def test_files_that_are_not_urdf_or_sdf_are_named(tmp_path):
    broken = tmp_path / "broken.urdf"
    broken.write_text('<robot name="r">\n  <link name="a">\n</robot>\n')
    with pytest.raises(ValueError, match=rf"{broken} is not a valid XML file: mismatched tag: line 3"):
        make_user_plant(broken)
    wrong_root = tmp_path / "model.urdf"
    wrong_root.write_text('<sdf version="1.7"><model name="m"/></sdf>')
    with pytest.raises(ValueError, match=rf"path '{wrong_root}' is not a URDF file: its root element is "
                                         r"<sdf>, not <robot>"):
        make_user_plant(wrong_root)
    macro = tmp_path / "panda.urdf.xacro"
    macro.write_text('<robot xmlns:xacro="http://www.ros.org/wiki/xacro" name="panda"/>')
    with pytest.raises(ValueError, match=r"got the xacro macro file .*: expand it first \(xacro panda.urdf.xacro "
                                         r"> panda.urdf\)"):
        make_user_plant(macro)
    binary = tmp_path / "mesh.sdf"
    binary.write_bytes(b"\x00\x01solid binary stl")
    with pytest.raises(ValueError, match=rf"{binary} is not a valid XML file"):
        make_user_plant(binary)


def test_a_closed_chain_is_refused_on_a_continuous_plant_and_holds_on_a_discrete_one():
    path = CASES / "four_bar.urdf"
    with pytest.raises(ValueError, match=r"couples joints \(a closed chain \(drake:ball_constraint between links "
                                         r"'coupler', 'rocker'\)\), and a continuous plant .* Use a discrete plant"):
        make_user_plant(path)
    plant = MultibodyPlant(1e-3)
    add_user_robot(plant, path)
    plant.Finalize()
    assert plant.num_constraints() == 1 and plant.num_positions() == 3
    context = plant.CreateDefaultContext()
    tau = np.zeros(3)
    tau[plant.GetJointActuatorByName("crank_joint_actuator").input_start()] = 1.0
    plant.get_actuation_input_port().FixValue(context, tau)
    Simulator(plant, context).AdvanceTo(0.3)
    coupler_end = plant.GetFrameByName("coupler").CalcPoseInWorld(context).multiply([1.0, 0.0, 0.0])
    rocker_end = plant.GetFrameByName("rocker").CalcPoseInWorld(context).multiply([1.0, 0.0, 0.0])
    crank = plant.GetJointByName("crank_joint").get_angle(context)
    # A parallelogram: the rocker turns with the crank, the coupler translates (its centre on a
    # 1 m circle), so the inertia about the crank is 2 (I_c + m (l/2)^2) + m l^2 and, from rest,
    # theta = tau t^2 / (2 I) (the discrete steps add (n + 1) / n).
    inertia = 2 * (0.08 + 1.0 * 0.5 ** 2) + 1.0 * 1.0 ** 2
    assert crank == pytest.approx(1.0 * 0.3 ** 2 / (2 * inertia) * 301 / 300, rel=0.02)
    np.testing.assert_allclose(coupler_end, rocker_end, atol=1e-3)
    assert plant.GetJointByName("rocker_joint").get_angle(context) == pytest.approx(crank, abs=1e-3)
    assert plant.GetJointByName("coupler_joint").get_angle(context) == pytest.approx(-crank, abs=1e-3)


def test_wrong_plants_builders_parsers_flags_and_periods_are_named():
    arm = CASES / "floating_joint.urdf"
    with pytest.raises(TypeError, match="builder must be a DiagramBuilder, got None"):
        add_user_robot_to_builder(None, arm)
    with pytest.raises(TypeError, match="plant must be a MultibodyPlant, got None"):
        add_user_robot(None, arm)
    with pytest.raises(TypeError, match="parser must be a Parser of the given plant, got 1"):
        add_user_robot(MultibodyPlant(0.0), arm, parser=1)
    with pytest.raises(TypeError, match="parser is not accepted"):
        make_user_plant(arm, parser=Parser(MultibodyPlant(0.0)))
    with pytest.raises(TypeError, match="weld_base must be True or False, got 'yes'"):
        make_user_plant(arm, weld_base="yes")
    with pytest.raises(ValueError, match="make_user_plant.time_step must be at least 1e-06 s, got 1e-300"):
        make_user_plant(arm, time_step=1e-300)
    builder = DiagramBuilder()
    with pytest.raises(ValueError, match="package_xml must name existing package.xml files, got 'missing.xml'"):
        add_user_robot_to_builder(builder, arm, package_xml="missing.xml")
    with pytest.raises(ValueError, match="path must be an existing URDF or SDF file"):
        add_user_robot_to_builder(builder, CASES / "missing.urdf")
    assert builder.GetSystems() == []  # refused before the builder got a plant


def test_material_textures_resolve_in_the_package_folder_or_are_dropped(tmp_path):
    text = (CASES / "floating_joint.urdf").read_text()
    text = text.replace('<robot name="floating_arm">', '<robot name="floating_arm">\n  <material name="skin">'
                        '<texture filename="package://vendor_skins/textures/skin.png"/></material>')
    text = text.replace('<link name="base_link">', '<link name="base_link"><visual><geometry><box size="0.1 0.1 0.1"/>'
                        '</geometry><material name="skin"/></visual>')
    loose = tmp_path / "loose.urdf"
    loose.write_text(text)
    plant, robot = make_user_plant(loose, geometry="readable")
    assert robot.dropped_geometry == ("material 'skin' texture: package://vendor_skins/textures/skin.png "
                                      "(unknown package 'vendor_skins'); drawn white",)
    plant, robot = make_user_plant(loose)  # dynamics only: the materials go with the visuals
    assert robot.dropped_geometry == ("base_link/visual: dynamics-only load",)
    package = tmp_path / "skins_package"
    (package / "textures").mkdir(parents=True)
    (package / "urdf").mkdir()
    (package / "package.xml").write_text("<package format='2'><name>skins</name></package>")
    (package / "textures" / "skin.png").write_bytes(b"")
    (package / "urdf" / "arm.urdf").write_text(text)
    builder = DiagramBuilder()
    with warnings.catch_warnings():  # SceneGraph: illustration does not draw diffuse maps (once per process)
        warnings.filterwarnings("ignore", "Explicitly defined values for the .'phong', 'diffuse_map'.",
                                UserRobotWarning)
        plant, scene_graph, robot = add_user_robot_to_builder(builder, package / "urdf" / "arm.urdf")
    assert robot.dropped_geometry == ()
    inspector = scene_graph.model_inspector()
    (visual,) = inspector.GetGeometries(plant.GetBodyFrameIdOrThrow(plant.GetBodyByName("base_link").index()),
                                        Role.kIllustration)
    diffuse_map = inspector.GetIllustrationProperties(visual).GetProperty("phong", "diffuse_map")
    assert Path(diffuse_map) == (package / "textures" / "skin.png").resolve()


def test_sdformats_messages_cite_the_users_sdf_and_line(tmp_path):
    text = (DATA / "vendor_arm" / "sdf" / "two_link.sdf").read_text()
    path = tmp_path / "two_link_extra.sdf"
    path.write_text(text.replace('<link name="link1">', '<link name="link1"><vendor_extension/>'))
    line = _line_of(path, "<vendor_extension/>")
    with pytest.raises(ValueError, match=rf"^{path}:{line}: error: .*XML Element\[vendor_extension\], child of "
                                         r"element\[link\], not defined in SDF"):
        make_user_plant(path, geometry="readable")  # its model:// meshes are dropped: an edited text


def test_an_sdf_joint_locks_at_zero_only():
    sdf = DATA / "vendor_arm" / "sdf" / "two_link.sdf"
    plant, robot = make_user_plant(sdf, lock_joints={"elbow": 0.0})
    assert plant.num_positions() == 1 and robot.locked_joints == {"elbow": 0.0}
    context = plant.CreateDefaultContext()
    # Point masses m1 = 2 kg at 1 m and m2 = 1 kg at 2 m on one rigid link: I = m1 l1^2 + m2 (l1 + l2)^2.
    np.testing.assert_allclose(plant.CalcMassMatrix(context), [[2.0 * 1.0 + 1.0 * 2.0 ** 2]], atol=1e-5)
    with pytest.raises(ValueError, match=r"lock_joints\['elbow'\] must be 0 for an SDF file .*got 0.3"):
        make_user_plant(sdf, lock_joints={"elbow": 0.3})
