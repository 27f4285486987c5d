# The table-driven probe of the public API: every bad argument a clear error that names it, nothing aborts or hangs.
"""Bad inputs to the public constructors and functions of design/, robots/, loops/, control/, analysis/.

Each row of :data:`ROWS` is a callable, good keyword arguments, the argument to spoil and the
kinds of bad value that are invalid for it (``BAD`` and its groups, in ``probe_values.py``); each (row, kind) is a case that must
raise ``ValueError`` or ``TypeError`` with the argument's name in the message. A value in a list
is spoiled in its first entry (``[nan, 0.5]``); ``None``, ``"x"`` and ``[]`` replace it whole.

:func:`test_no_case_aborts_hangs_or_returns_non_finite_numbers` runs every row with every kind,
valid or not, under an alarm: none may end in ``SystemExit`` or any other ``BaseException``
that is not an ``Exception``, none may run past the alarm, and a case that returns must return
finite numbers. The bad inputs issue 12 listed are in ``test_input_checks.py``.
"""

from __future__ import annotations

import functools

import control
import numpy as np
import pytest
from pydrake.multibody.plant import AddMultibodyPlantSceneGraph, MultibodyPlant
from pydrake.systems.framework import DiagramBuilder
from pydrake.trajectories import PiecewisePolynomial
from probe_values import (BAD, NONNEGATIVE, OBJECT, PERIOD, POSITIVE, REAL, VECTOR, Row, call_spoiled,
                          numbers, rows)

from drake_manip.analysis import (closed_loop, design_check, loop_transfer, margins, measurements,
                                  operating_context)
from drake_manip.analysis.stability_limit import rule_against_exact, spectral_abscissa, stability_limit
from drake_manip.analysis.design_check import design_of, mode_of
from drake_manip.analysis.linearization import find_plant
from drake_manip.analysis.step_metrics import step_metrics
from drake_manip.control.coupling import JointCoupling, independent_joint_gains, joint_inertias
from drake_manip.control.decoupling import JointSpaceDecoupling
from drake_manip.control.energy import EnergyMonitor
from drake_manip.control.force_servo import ForceServo
from drake_manip.control.grasped_object import GraspedObject, distribute_wrench, grasp_matrix, object_dynamics
from drake_manip.control.cooperative import CooperatingArm, CooperativeController
from drake_manip.control.hybrid_force import HybridForceMotionController, selection_blocks
from drake_manip.control.hybrid_task import (HybridTask, contact_task_force, steady_normal_force,
                                             steady_tangential_error)
from drake_manip.control.jacobian_transpose import JacobianTransposeController
from drake_manip.control.pd import PDController
from drake_manip.control.servo import LinearUnitMassServo, UnitMassServo, servo_gains
from drake_manip.control.task_space import TaskKinematics, TaskSpaceServo
from drake_manip.control.task_transformation import (InverseKinematicsTransformation,
                                                     ResolvedMotionRateTransformation, damped_pseudoinverse)
from drake_manip.design import gains, limits, second_order, two_link
from drake_manip.loops import build_one_dof_loop
from drake_manip.loops.task_trajectories import TaskTrajectorySource, circle, straight_line
from drake_manip.loops.trajectories import (DesiredTrajectorySource, check_breaks, check_trajectory,
                                            cubic_segment, quintic_segment, set_point, via_points)
from drake_manip.robots import models, parameters, scenes, urdf
from drake_manip.robots.actuation import (GearReduction, actuator_gear_ratios, actuator_rotor_inertias,
                                          reflected_inertias)
from drake_manip.robots.force_sensing import ContactForceSensor, WristForceSensor
from drake_manip.robots.friction import FrictionModel, JointFriction


# ---------------------------------------------------------------------------------- the fixtures
@functools.cache
def _plant(name: str = "two_link_arm") -> MultibodyPlant:
    return models.make_plant(name)[0]


def _frame():
    return _plant().GetFrameByName("end_effector")


_BUILDERS = []  # keeps the builders that own the scene plants alive


def _scene_plant() -> MultibodyPlant:
    """An unfinalized plant registered with a SceneGraph."""
    _BUILDERS.append(DiagramBuilder())
    return AddMultibodyPlantSceneGraph(_BUILDERS[-1], time_step=1e-3)[0]


@functools.cache
def _wall_scene() -> scenes.WallScene:
    _BUILDERS.append(DiagramBuilder())
    return scenes.make_wall_scene(_BUILDERS[-1], wall_point=[1.2, 0.0, 0.0], wall_normal=[-1.0, 0.0, 0.0])


def _wall_task() -> HybridTask:
    return HybridTask.surface(normal=[1.0, 0.0, 0.0], tangents=[[0.0, 0.0, 1.0]])


_INERTIA = [[0.1, 0.0, 0.0], [0.0, 0.2, 0.0], [0.0, 0.0, 0.3]]


@functools.cache
def _loop():
    """The unit-mass servo of Fig 7.9 at omega = 10 rad/s, zeta = 0.7."""
    return build_one_dof_loop(controller="servo", omega=10.0, zeta=0.7)


@functools.cache
def _step():
    """Fig 7.9's servo from x = 0 to its goal x_d = 1 over 2 s: a logged step response."""
    return build_one_dof_loop(controller="servo", omega=10.0, zeta=0.7, desired=1.0).simulate(2.0)


def _arms() -> list[CooperatingArm]:
    """Two 7-DOF arms holding an object 0.2 m long between their flanges."""
    model = _plant("iiwa14")
    return [CooperatingArm("left", model, [0.0, 0.0, 0.1]), CooperatingArm("right", model, [0.0, 0.0, -0.1])]


def _tool_kwargs() -> dict:
    """A scene plant holding a model, and the frame of it a tool is welded at."""
    plant = _scene_plant()
    return {"plant": plant, "frame": models.add_model(plant, "prismatic_1dof").end_effector_frame(plant)}


def _no_loop(omega):
    """A ``build`` for the analyses that must refuse their arguments before building a loop."""
    raise AssertionError(f"a loop was built for omega = {omega!r} though an argument is bad")


def _quintic() -> PiecewisePolynomial:
    return quintic_segment(0.0, 1.0, [0.0, 0.0], [1.0, 0.5])


# -------------------------------------------------------------------------------------- the rows
ROWS: list[Row] = [
    # design/gains.py: 7.25-7.28, 7.46-7.52 (the good omega is large enough that 1e300 overflows)
    *rows(gains.unit_mass_gains, {"omega": 10.0, "zeta": 1.0},
          omega=POSITIVE + ("overflow",), zeta=NONNEGATIVE),
    *rows(gains.physical_gains, {"mass": 2.0, "omega": 1e5, "zeta": 1.0},
          mass=POSITIVE + ("overflow",), omega=POSITIVE + ("overflow",), zeta=NONNEGATIVE),
    *rows(gains.scale_gains, {"kp_prime": 1e10, "kv_prime": 1e10, "mass": 1e10},
          kp_prime=NONNEGATIVE + ("overflow",), kv_prime=NONNEGATIVE + ("overflow",),
          mass=POSITIVE + ("overflow",)),
    *rows(gains.effective_inertia, {"link_inertia": 1.0, "motor_inertia": 1.0, "gear_ratio": 1e5},
          link_inertia=NONNEGATIVE, motor_inertia=NONNEGATIVE + ("overflow",),
          gear_ratio=POSITIVE + ("overflow",)),
    *rows(gains.effective_damping, {"link_damping": 1.0, "motor_damping": 1.0, "gear_ratio": 1e5},
          link_damping=NONNEGATIVE, motor_damping=NONNEGATIVE + ("overflow",),
          gear_ratio=POSITIVE + ("overflow",)),
    *rows(gains.motor_side_inertia, {"link_inertia": 1.0, "motor_inertia": 1.0, "gear_ratio": 1e-5},
          link_inertia=NONNEGATIVE + ("overflow",), gear_ratio=POSITIVE + ("tiny",)),
    *rows(gains.geared_gains, {"link_inertia": 0.1, "motor_inertia": 1e-4, "gear_ratio": 50.0,
                                "omega": 1e5},
          gear_ratio=POSITIVE, omega=POSITIVE + ("overflow",)),
    # design/second_order.py: 7.4-7.14, 7.23-7.24, 7.40-7.45
    *rows(second_order.pd_closed_loop, {"mass": 1.0, "kp": 100.0, "kv": 20.0},
          mass=POSITIVE, kp=POSITIVE, kv=NONNEGATIVE),
    *rows(second_order.analyze_second_order, {"m": 2.0, "b": 4.8, "k": 8.0},
          m=POSITIVE, b=NONNEGATIVE, k=POSITIVE),
    *rows(second_order.analyze_second_order(2.0, 4.8, 8.0).response, {"t": [0.0, 0.5], "x0": 1.0, "v0": 0.0},
          t=VECTOR[:-1], x0=REAL, v0=REAL, x_eq=REAL),
    *rows(second_order.analyze_second_order(2.0, 4.8, 8.0).velocity, {"t": 0.5, "x0": 1.0, "v0": 0.0},
          t=REAL, x0=REAL, v0=REAL),
    *rows(second_order.analyze_second_order(2.0, 4.8, 8.0).amplitude_phase, {"x0": 1.0, "v0": 0.0},
          x0=REAL, v0=REAL, x_eq=REAL),
    *rows(second_order.disturbance_steady_state_error, {"f_dist": 1e10, "kp": 1e-10},
          f_dist=REAL + ("overflow",), kp=POSITIVE + ("tiny",)),
    *rows(second_order.pid_steady_state_error, {"f_dist": 1.0, "kp": 100.0, "ki": 0.0},
          f_dist=REAL, kp=POSITIVE, ki=NONNEGATIVE),
    *rows(second_order.pid_characteristic_roots, {"kp_prime": 100.0, "kv_prime": 20.0, "ki_prime": 50.0},
          kp_prime=NONNEGATIVE, kv_prime=NONNEGATIVE, ki_prime=NONNEGATIVE),
    *rows(second_order.pid_is_stable, {"kp_prime": 100.0, "kv_prime": 20.0, "ki_prime": 50.0},
          kp_prime=NONNEGATIVE, kv_prime=NONNEGATIVE, ki_prime=NONNEGATIVE),
    # design/limits.py: section 7.4.1
    *rows(limits.max_admissible_omega, {"sampling_period": 1e-3},
          sampling_period=("str", "complex", "nan", "inf", "negative", "zero")),
    *rows(limits.max_admissible_omega, {"delay": 1e-3}, delay=("str", "nan", "negative", "zero")),
    *rows(limits.check_gain_limits, {"omega": [8.0, 4.0], "resonant_frequency": 20.0},
          omega=POSITIVE + ("empty",), resonant_frequency=("str", "nan", "inf", "negative", "zero")),
    # design/two_link.py and robots/parameters.py: the models' parameters (7.53)
    *rows(two_link.TwoLinkParams, {},
          m1=POSITIVE + ("overflow", "tiny"), l1=POSITIVE + ("overflow", "tiny"),
          plane=("None", "str"), damping=NONNEGATIVE + ("empty",), effort_limit=POSITIVE,
          rotor_inertia=NONNEGATIVE + ("overflow",), gear_ratio=POSITIVE + ("overflow", "tiny")),
    *rows(two_link.two_link_terms, {"q": [0.3, 0.5]}, q=VECTOR, qdot=VECTOR, params=("str",),
          gravity=NONNEGATIVE),
    *rows(two_link.two_link_jacobian, {"q": [0.3, 0.5]}, q=VECTOR),
    *rows(two_link.two_link_position, {"q": [0.3, 0.5]}, q=VECTOR, params=("str",)),
    *rows(two_link.two_link_potential_energy, {"q": [0.3, 0.5]}, q=VECTOR, gravity=NONNEGATIVE),
    *rows(parameters.flexible_joint_resonance, {}, params=("str",)),
    *rows(parameters.PrismaticParams, {}, mass=POSITIVE + ("overflow", "tiny"),
          stiffness=NONNEGATIVE, spring_reference=REAL + ("overflow",),
          gear_ratio=POSITIVE + ("overflow",)),
    *rows(parameters.RPParams, {}, m2=POSITIVE + ("overflow", "tiny"), izz1=POSITIVE + ("tiny",),
          d2_max=REAL + ("overflow",)),
    *rows(parameters.FlexibleJointParams, {}, motor_inertia=POSITIVE + ("overflow", "tiny"),
          stiffness=POSITIVE),
    *rows(parameters.Iiwa14Params, {}, gear_ratio=POSITIVE + ("overflow",), effort_limit=POSITIVE),
    # robots/models.py
    *rows(models.make_plant, {"name": "two_link_arm"}, name=OBJECT, time_step=NONNEGATIVE + ("tiny",),
          l1=POSITIVE + ("overflow", "tiny"), m2=POSITIVE + ("overflow",)),
    *rows(models.add_model_to_builder, lambda: {"builder": DiagramBuilder(), "name": "two_link_arm"},
          builder=OBJECT, name=OBJECT, time_step=NONNEGATIVE + ("tiny",)),
    *rows(models.add_model, lambda: {"plant": MultibodyPlant(time_step=0.0), "name": "prismatic_1dof"},
          plant=OBJECT, name=OBJECT, parser=("str", "complex"), params=("str",)),
    *rows(models.frame_pose, lambda: {"plant": _plant(), "positions": [0.1, 0.2]},
          plant=OBJECT, positions=VECTOR, frame=("None", "str")),
    *rows(models.model_urdf, {"name": "rp_arm"}, name=OBJECT, m1=POSITIVE + ("overflow", "tiny")),
    *rows(models.default_params, {"name": "rp_arm"}, name=OBJECT),
    *rows(scenes.add_tool, lambda: _tool_kwargs(),
          plant=OBJECT, frame=OBJECT, radius=POSITIVE, color=VECTOR),
    *rows(urdf.scale_inertias_in_urdf, {"text": models.model_urdf("two_link_arm"), "scale": 2.0},
          text=OBJECT, scale=POSITIVE),
    *rows(urdf.apply_params, {"text": models.model_urdf("rp_arm"), "params": parameters.RPParams()},
          text=OBJECT, params=OBJECT),
    *rows(urdf.base_link_to_weld, {"text": models.model_urdf("rp_arm")}, text=OBJECT),
    *rows(models.model_path, {"name": "iiwa14"}, name=OBJECT),
    # robots/scenes.py, actuation.py, friction.py, force_sensing.py
    *rows(scenes.ContactParams, {}, stiffness=POSITIVE, dissipation=NONNEGATIVE,
          friction=NONNEGATIVE, approximation=("None", "str"), time_step=PERIOD),
    *rows(scenes.add_wall, lambda: {"plant": _scene_plant(), "point": [1.0, 0.0, 0.0],
                                     "normal": [-1.0, 0.0, 0.0]},
          plant=OBJECT, point=VECTOR, normal=VECTOR + ("zero",), size=POSITIVE + ("empty",),
          color=VECTOR + ("negative", "overflow")),
    *rows(scenes.make_wall_scene, lambda: {"builder": DiagramBuilder(), "wall_point": [1.2, 0.0, 0.0],
                                            "wall_normal": [-1.0, 0.0, 0.0]},
          builder=OBJECT, wall_point=VECTOR, tool_radius=POSITIVE, contact=("str",),
          model=OBJECT),
    *rows(scenes.make_arm_control_model, {"name": "two_link_arm"}, name=OBJECT,
          base_pose=("str", "nan", "inf", "empty"), instance_name=("None", "empty")),
    *rows(GearReduction, lambda: {"plant": models.make_plant("two_link_arm", gear_ratio=1e5)[0]},
          motor_damping=("overflow",)),
    *rows(GearReduction, lambda: {"plant": _plant()}, plant=OBJECT, motor_damping=NONNEGATIVE,
          gear_ratio=POSITIVE[1:]),
    *rows(actuator_gear_ratios, lambda: {"plant": _plant()}, plant=OBJECT),
    *rows(reflected_inertias, lambda: {"plant": _plant()}, plant=OBJECT),
    *rows(actuator_rotor_inertias, lambda: {"plant": _plant()}, plant=OBJECT),
    *rows(scenes.add_arm, lambda: {"plant": MultibodyPlant(0.0), "name": "two_link_arm", "instance_name": "a"},
          plant=OBJECT, name=OBJECT, instance_name=("None", "empty"), base_pose=VECTOR[1:]),
    *rows(scenes.make_cooperative_scene,
          lambda: {"builder": DiagramBuilder(), "base_poses": {"l": [0.0, 0.3, 0.0], "r": [0.0, -0.3, 0.0]},
                   "X_EO": {"l": [0.0, 0.0, 0.1], "r": [0.0, 0.0, -0.1]},
                   "obj": GraspedObject.box(2.0, (0.3, 0.1, 0.1))},
          builder=OBJECT, base_poses=OBJECT + ("empty",), obj=OBJECT, object_size=VECTOR[1:],
          time_step=PERIOD[1:], runs=False),
    *rows(FrictionModel, {}, viscous=NONNEGATIVE, coulomb=NONNEGATIVE, smoothing_velocity=POSITIVE),
    *rows(JointFriction, lambda: {"friction": FrictionModel(viscous=0.1), "num_positions": 2},
          friction=OBJECT, num_positions=POSITIVE + ("overflow",)),
    *rows(ContactForceSensor, lambda: {"plant": _plant(), "body": _plant().GetBodyByName("link2")},
          plant=OBJECT, body=OBJECT),
    *rows(WristForceSensor, lambda: {"plant": _wall_scene().plant, "joint": _wall_scene().wrist},
          plant=OBJECT, joint=OBJECT),
    # loops/trajectories.py and task_trajectories.py (7.35, 7.67, 7.85)
    *rows(set_point, {"x_d": [0.5, 1.0]}, x_d=VECTOR),
    *rows(check_breaks, {"name": "times", "times": [0.0, 0.5, 1.0]}, times=VECTOR),
    *rows(check_trajectory, lambda: {"name": "trajectory", "trajectory": _quintic()}, trajectory=OBJECT),
    *rows(quintic_segment, {"t0": 0.0, "t1": 1.0, "x0": 0.0, "x1": 1.0},
          t0=REAL, t1=REAL + ("negative", "zero", "tiny"), x0=VECTOR, x1=VECTOR, v0=VECTOR,
          a1=VECTOR),
    *rows(cubic_segment, {"t0": 0.0, "t1": 1.0, "x0": [0.0, 1.0], "x1": [1.0, 0.0]},
          t1=REAL + ("negative", "zero", "tiny"), x0=VECTOR, x1=VECTOR, v1=VECTOR),
    *rows(via_points, {"times": [0.0, 1.0, 2.0], "positions": [0.0, 1.0, 0.0]},
          times=VECTOR + ("overflow",), positions=VECTOR),
    *rows(DesiredTrajectorySource, lambda: {"trajectory": _quintic()}, trajectory=OBJECT),
    *rows(straight_line, {"t0": 0.0, "t1": 2.0, "p0": [0.0, 0.0, 0.0], "p1": [1.0, 0.0, 0.5]},
          t1=REAL + ("tiny",), p0=VECTOR, p1=VECTOR),
    *rows(circle, {"center": [0.5, 0.0, 0.5], "radius": 0.1, "period": 1.0, "duration": 0.5},
          center=VECTOR, radius=POSITIVE, period=PERIOD, duration=POSITIVE + ("overflow",),
          knots_per_period=POSITIVE + ("overflow",)),
    *rows(TaskTrajectorySource, {"position": [0.5, 0.0, 0.5]}, position=VECTOR,
          orientation=("str", "empty", "nan")),
    # control/servo.py, pd.py (7.20-7.35)
    *rows(UnitMassServo, {"num_dofs": 2, "omega": 10.0},
          num_dofs=POSITIVE + ("overflow",), omega=("str", "complex", "nan", "inf", "negative", "zero",
                                                     "overflow"),
          zeta=NONNEGATIVE, ki=NONNEGATIVE[1:], effort_limit=("str", "nan", "negative", "zero"),
          sampling_period=("str", "nan", "inf", "negative", "zero", "tiny")),
    *rows(UnitMassServo, {"num_dofs": 2, "omega": 10.0, "ki": 5.0},
          integral_limit=("str", "nan", "negative", "zero")),
    *rows(UnitMassServo, {"num_dofs": 2, "omega": 10.0, "ki": 5.0, "effort_limit": 100.0,
                           "anti_windup": "conditional"}, anti_windup=OBJECT),
    *rows(LinearUnitMassServo, {"num_dofs": 2, "omega": 10.0}, num_dofs=POSITIVE,
          omega=("str", "nan", "inf", "negative", "zero", "overflow"), zeta=NONNEGATIVE),
    *rows(servo_gains, {"num_dofs": 2, "omega": 10.0}, num_dofs=POSITIVE,
          omega=("str", "nan", "negative", "zero", "overflow"), kp=("str", "nan", "negative")),
    *rows(PDController, {"kp": [100.0, 100.0], "kv": [20.0, 20.0]},
          kp=NONNEGATIVE + ("empty",), kv=NONNEGATIVE + ("empty",), ki=("str", "nan", "negative"),
          sampling_period=("str", "nan", "negative", "zero", "tiny")),
    # control/coupling.py, decoupling.py, energy.py (7.53-7.57, 7.61-7.64)
    *rows(JointCoupling, lambda: {"plant": _plant()}, plant=OBJECT, positions=VECTOR[1:]),
    *rows(independent_joint_gains, lambda: {"plant": _plant(), "omega": 10.0}, plant=OBJECT,
          omega=("str", "nan", "inf", "negative", "zero", "overflow"), positions=VECTOR[1:]),
    *rows(joint_inertias, lambda: {"plant": _plant(), "positions": [0.1, 0.2]}, plant=OBJECT,
          positions=VECTOR[1:]),
    *rows(JointSpaceDecoupling, lambda: {"control_model": _plant()}, control_model=OBJECT,
          sampling_period=("str", "nan", "negative", "zero", "tiny")),
    *rows(EnergyMonitor, lambda: {"plant": _plant(), "kp": [100.0, 100.0]}, plant=OBJECT,
          kp=NONNEGATIVE + ("empty",)),
    # control/jacobian_transpose.py, task_space.py, task_transformation.py (7.68-7.85)
    *rows(JacobianTransposeController, lambda: {"control_model": _plant(), "kp": 100.0, "kv": 20.0},
          control_model=OBJECT, kp=NONNEGATIVE, kv=NONNEGATIVE, joint_damping=NONNEGATIVE,
          sampling_period=("str", "nan", "negative", "zero", "tiny")),
    *rows(TaskKinematics, lambda: {"control_model": _plant()}, control_model=OBJECT, task=("str", "complex")),
    *rows(TaskSpaceServo, {"omega": 10.0},
          omega=("str", "nan", "inf", "negative", "zero", "overflow"), zeta=NONNEGATIVE,
          sampling_period=("str", "nan", "negative", "zero", "tiny")),
    *rows(ResolvedMotionRateTransformation, lambda: {"plant": _plant(), "frame_E": _frame(),
                                                      "axes": (0, 2)},
          plant=OBJECT, frame_E=OBJECT, damping=NONNEGATIVE, singularity_threshold=NONNEGATIVE,
          sampling_period=("str", "nan", "negative", "zero", "tiny")),
    *rows(InverseKinematicsTransformation, lambda: {"plant": _plant(), "frame_E": _frame(),
                                                     "axes": (0, 2)},
          plant=OBJECT, frame_E=OBJECT, sampling_period=("str", "nan", "negative", "zero", "tiny"),
          position_tolerance=NONNEGATIVE),
    *rows(damped_pseudoinverse, {"J": [[1.0, 0.5], [0.0, 1.0]]}, J=VECTOR, damping=NONNEGATIVE,
          threshold=NONNEGATIVE),
    # control/force_servo.py, hybrid_task.py (7.86-7.90)
    *rows(ForceServo, lambda: {"hybrid_task": _wall_task(), "kf": 0.5}, hybrid_task=OBJECT,
          kf=NONNEGATIVE, ki=NONNEGATIVE, kvf=NONNEGATIVE, desired_force=REAL,
          sampling_period=("str", "nan", "negative", "zero", "tiny")),
    *rows(ForceServo, lambda: {"hybrid_task": _wall_task(), "kf": 0.5, "ki": 2.0},
          integral_limit=("str", "nan", "negative", "zero")),
    *rows(HybridForceMotionController, lambda: {"control_model": _plant(), "hybrid_task": _wall_task(),
                                                 "omega": 10.0, "kf": 0.5},
          control_model=OBJECT, hybrid_task=OBJECT, omega=("str", "nan", "negative", "zero", "overflow"),
          kf=NONNEGATIVE, desired_force=REAL, singularity_threshold=NONNEGATIVE),
    *rows(selection_blocks, lambda: {"hybrid_task": _wall_task()}, hybrid_task=OBJECT),
    *rows(contact_task_force, lambda: {"plant": _plant(), "context": _plant().CreateDefaultContext(),
                                       "task": _wall_task().task, "point_W": [2.0, 0.0, 0.0],
                                       "force_W": [-1.0, 0.0, 0.0]},
          point_W=VECTOR, force_W=VECTOR),
    *rows(HybridTask.surface, {"normal": [1.0, 0.0, 0.0], "tangents": [[0.0, 0.0, 1.0]]},
          normal=VECTOR, tangents=VECTOR),
    *rows(steady_normal_force, lambda: {"desired_force": 10.0, "kf": 0.5, "Lambda": np.diag([2.0, 3.0]),
                                         "hybrid_task": _wall_task(), "unit_contact_force": [0.1, -1.0]},
          desired_force=REAL, kf=NONNEGATIVE, Lambda=VECTOR, hybrid_task=OBJECT,
          unit_contact_force=VECTOR),
    *rows(steady_tangential_error, lambda: {"normal_force": 10.0, "Lambda": np.diag([2.0, 3.0]), "kp": 100.0,
                                             "hybrid_task": _wall_task(), "unit_contact_force": [0.1, -1.0]},
          normal_force=REAL, kp=POSITIVE, Lambda=VECTOR, unit_contact_force=VECTOR),
    # control/cooperative.py, grasped_object.py (7.91-7.95)
    *rows(CooperatingArm, lambda: {"name": "left", "control_model": _plant(), "X_EO": [0.1, 0.0, 0.0]},
          name=("None", "complex", "empty"), control_model=OBJECT, X_EO=VECTOR, frame=OBJECT),
    *rows(CooperativeController, lambda: {"arms": _arms(), "obj": GraspedObject.box(2.0, (0.3, 0.1, 0.1)),
                                           "omega": 10.0},
          arms=OBJECT + ("empty",), obj=OBJECT, omega=("str", "nan", "negative", "zero", "overflow"),
          distribution=OBJECT, posture_omega=("str", "nan", "negative", "zero"),
          singularity_threshold=POSITIVE, torque_limits=("str",)),
    *rows(GraspedObject, {"mass": 1.0, "inertia": _INERTIA}, mass=POSITIVE + ("overflow",),
          inertia=NONNEGATIVE + ("empty",), com=VECTOR),
    *rows(grasp_matrix, {"p_WO": [0.0, 0.0, 0.0], "grasp_points_W": [[0.1, 0.0, 0.0], [-0.1, 0.0, 0.0]]},
          p_WO=VECTOR, grasp_points_W=VECTOR),
    *rows(distribute_wrench, {"wrench_O": [0.0, 0.0, 0.0, 0.0, 0.0, 9.81], "p_WO": [0.0, 0.0, 0.0],
                               "grasp_points_W": [[0.1, 0.0, 0.0], [-0.1, 0.0, 0.0]]},
          wrench_O=VECTOR, p_WO=VECTOR, method=OBJECT),
    *rows(object_dynamics, {"obj": GraspedObject(mass=1.0, inertia=_INERTIA),
                             "R_WO": np.eye(3), "w_WO": [0.0, 0.0, 1.0]},
          obj=OBJECT, R_WO=VECTOR, w_WO=VECTOR, gravity=VECTOR),
    # analysis/measurements.py, design_check.py
    *rows(measurements.crossing_times, {"t": [0.0, 1.0, 2.0, 3.0], "y": [1.0, -1.0, 1.0, -1.0]},
          t=VECTOR, y=VECTOR, level=REAL, direction=("None", "str", "overflow")),
    *rows(measurements.extrema, {"t": [0.0, 1.0, 2.0, 3.0, 4.0], "y": [0.0, 1.0, 0.0, -1.0, 0.0],
                                 "dy": [1.0, 0.0, -1.0, 0.0, 1.0]},
          t=VECTOR, y=VECTOR, dy=VECTOR),
    *rows(measurements.damped_frequency, {"crossings": [0.0, 1.0, 2.0]}, crossings=VECTOR),
    *rows(measurements.damping_ratio_from_extrema, {"values": [1.0, -0.5, 0.25]}, values=VECTOR,
          rest=REAL),
    *rows(measurements.overshoot, {"y": [0.0, 1.2, 1.0], "start": 0.0, "target": 1.0},
          y=VECTOR, start=REAL, target=REAL),
    *rows(measurements.interpolate_cubic, {"t": [0.0, 1.0, 2.0, 3.0], "y": [0.0, 1.0, 0.0, -1.0],
                                            "tq": [0.5, 1.5]},
          t=VECTOR, y=VECTOR, tq=REAL),
    *rows(mode_of, {"pole": -1.0 + 2.0j}, pole=("None", "str", "nan", "inf"),
          dt=NONNEGATIVE),
    *rows(closed_loop, lambda: {"loop": _loop()}, loop=OBJECT, at=("str", "complex", "nan", "inf", "empty"),
          pade=("str", "complex", "nan", "negative", "zero")),
    *rows(operating_context, lambda: {"loop": _loop()}, loop=OBJECT, at=("str", "nan", "inf", "empty")),
    *rows(loop_transfer, lambda: {"loop": _loop()}, loop=OBJECT, break_at=("str", "empty"),
          channel=("str", "nan", "negative", "overflow")),
    *rows(margins, lambda: {"loop": _loop()}, loop=OBJECT, pade=("str", "negative", "zero")),
    *rows(design_of, lambda: {"loop": _loop()}, loop=OBJECT),
    *rows(find_plant, lambda: {"loop": _loop()}, loop=OBJECT),
    *rows(step_metrics, lambda: {"result": _step()}, result=OBJECT, signal=("None", "str"),
          goal=("str", "complex", "nan", "inf"), settling_threshold=POSITIVE + ("overflow",),
          rise_limits=VECTOR),
    *rows(design_check, lambda: {"loop": _loop()}, loop=OBJECT, design=("str",)),
    *rows(spectral_abscissa, {"sys": control.tf([1.0], [1.0, 2.0, 1.0])}, sys=OBJECT),
    # the arguments are checked before any loop is built: their good call builds none (_no_loop)
    *rows(stability_limit, {"build": _no_loop, "lo": 1.0, "hi": 10.0}, build=OBJECT, lo=POSITIVE,
          hi=POSITIVE, rtol=POSITIVE, runs=False),
    *rows(rule_against_exact, {"build": _no_loop, "rule_omega": 1e10}, build=OBJECT,
          rule_omega=POSITIVE, hi_ratio=POSITIVE + ("overflow",), lo_ratio=POSITIVE, runs=False),
]

ROW_PARAMS = [pytest.param(row, id=row.id) for row in ROWS]


@pytest.mark.parametrize("row", [p for p in ROW_PARAMS if p.values[0].runs])
def test_every_good_row_works(row):
    """The good arguments of every row are accepted (so each case tests only its spoiled argument)."""
    row.call(**row.kwargs())


@pytest.mark.parametrize("row", ROW_PARAMS)
def test_a_bad_argument_is_a_clear_error_naming_it(row):
    """Each bad kind of the row raises ValueError or TypeError, and the message names the argument."""
    wrong = []
    for kind in row.kinds:
        try:
            call_spoiled(row, kind)
        except (ValueError, TypeError) as error:
            if row.arg not in str(error):
                wrong.append(f"{kind}: the message does not name {row.arg!r}: {error}")
        else:
            wrong.append(f"{kind}: {BAD[kind]!r} was accepted")
    assert not wrong, "\n".join(wrong)


@pytest.mark.parametrize("row", ROW_PARAMS)
def test_no_case_aborts_hangs_or_returns_non_finite_numbers(row):
    """Every kind of :data:`BAD`, valid for the argument or not: an ``Exception`` or finite numbers.

    A ``SystemExit`` (a Drake assertion) or the alarm is a ``BaseException`` and fails the test.
    """
    wrong = []
    for kind in BAD:
        try:
            result = call_spoiled(row, kind)
        except Exception:  # noqa: BLE001  (only SystemExit and the alarm may not end a case)
            continue
        bad = [x for x in numbers(result) if not np.isfinite(x)]
        if bad:
            wrong.append(f"{kind}: {BAD[kind]!r} returned non-finite numbers {bad[:3]}")
    assert not wrong, "\n".join(wrong)
