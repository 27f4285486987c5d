# drake_manip: the manipulator control chapter of CS223A as executable Drake block diagrams.
"""drake_manip: Khatib's "Manipulator Control" (CS223A, chapter 7) in Drake.

Every controller of the chapter is a Drake LeafSystem built from the
chapter's decomposition: a unit-mass *servo* (:mod:`drake_manip.control.servo`), a
*model-based portion* (:mod:`drake_manip.control.compensation`, and the joint- and
operational-space decouplings), plain PD (:mod:`drake_manip.control.pd`), friction
and disturbances, wired to a MultibodyPlant with a DiagramBuilder.

The subpackages follow the chapter and are layered, each importing only
those before it: :mod:`~drake_manip.design` (gain design, numpy only),
:mod:`~drake_manip.robots` (models, actuation, friction, disturbances),
:mod:`~drake_manip.control` (the control laws), :mod:`~drake_manip.loops`
(closed loops and their simulation), :mod:`~drake_manip.analysis`,
:mod:`~drake_manip.output` (pictures, plots, replays) and
:mod:`~drake_manip.figures` (the chapter's figures).

Example::

    from drake_manip import build_one_dof_loop, get_figure, physical_gains

    kp, kv = physical_gains(mass=2.0, omega=4.0, zeta=0.5)    # (7.25, 7.26): 32 N/m, 8 N s/m
    loop = build_one_dof_loop(controller="pd", plant_params=dict(mass=2.0), kp=kp, kv=kv,
                              desired=1.0)
    result = loop.simulate(6.0, positions=[0.0])              # result["state"]["x"]
    run = get_figure("fig7_09").run()                         # Fig 7.9 against (7.22)
"""

from . import _template_scope  # noqa: F401  (first: before any template system is defined)
from ._version import __version__
from .control import (ComputedTorqueController, CooperatingArm, CooperativeController,
                      EnergyMonitor, ForceServo, GraspedObject, HybridForceMotionController,
                      HybridTask, InverseKinematicsTransformation, JacobianTransposeController,
                      JointCoupling, JointSpaceDecoupling, LinearUnitMassServo,
                      MassFrictionCompensation, OperationalSpaceController,
                      OperationalSpaceDecoupling, OperationalTask, PDController,
                      ResolvedMotionRateTransformation, TaskKinematics, TaskSpaceServo,
                      UnitMassServo, independent_joint_gains, servo_gains)
from .design import (analyze_second_order, check_gain_limits, effective_inertia, geared_gains,
                     max_admissible_omega, physical_gains, unit_mass_gains)
from .figures import all_figures, get_figure
from .loops import (ControlLoop, DesiredTrajectorySource, LoopBuilder, Signal,
                    SimulationDiverged, SimulationResult, TaskTrajectorySource,
                    build_computed_torque_loop, build_independent_pd_loop,
                    build_one_dof_loop, circle, connect_actuation, connect_applied_forces,
                    cubic_segment, quintic_segment, set_point, straight_line, via_points)
from .output import diagram_dot, save_diagram
from .robots import (Constant, ContactForceSensor, DisturbanceSource, FrictionModel,
                     GearReduction, JointFriction, Noise, Sinusoid, Step, WristForceSensor,
                     add_model_to_builder, add_user_robot, make_control_model, make_plant,
                     make_user_plant)


__all__ = [
    "ComputedTorqueController",
    "Constant",
    "ContactForceSensor",
    "ControlLoop",
    "CooperatingArm",
    "CooperativeController",
    "DesiredTrajectorySource",
    "DisturbanceSource",
    "EnergyMonitor",
    "ForceServo",
    "FrictionModel",
    "GearReduction",
    "GraspedObject",
    "HybridForceMotionController",
    "HybridTask",
    "InverseKinematicsTransformation",
    "JacobianTransposeController",
    "JointCoupling",
    "JointFriction",
    "JointSpaceDecoupling",
    "LinearUnitMassServo",
    "LoopBuilder",
    "MassFrictionCompensation",
    "Noise",
    "OperationalSpaceController",
    "OperationalSpaceDecoupling",
    "OperationalTask",
    "PDController",
    "ResolvedMotionRateTransformation",
    "Signal",
    "SimulationDiverged",
    "SimulationResult",
    "Sinusoid",
    "Step",
    "TaskKinematics",
    "TaskSpaceServo",
    "TaskTrajectorySource",
    "UnitMassServo",
    "WristForceSensor",
    "add_model_to_builder",
    "add_user_robot",
    "all_figures",
    "analyze_second_order",
    "build_computed_torque_loop",
    "build_independent_pd_loop",
    "build_one_dof_loop",
    "check_gain_limits",
    "circle",
    "connect_actuation",
    "connect_applied_forces",
    "cubic_segment",
    "diagram_dot",
    "effective_inertia",
    "geared_gains",
    "get_figure",
    "independent_joint_gains",
    "make_control_model",
    "make_plant",
    "make_user_plant",
    "max_admissible_omega",
    "physical_gains",
    "quintic_segment",
    "save_diagram",
    "servo_gains",
    "set_point",
    "straight_line",
    "unit_mass_gains",
    "via_points",
]
