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
from .loops import (ControlLoop, DesiredTrajectorySource, LoopBuilder, Signal,
                    SimulationDiverged, SimulationResult, TaskTrajectorySource,
                    build_one_dof_loop, connect_actuation, connect_applied_forces, cubic_segment,
                    quintic_segment, set_point, via_points)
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
    "build_one_dof_loop",
    "connect_actuation",
    "connect_applied_forces",
    "cubic_segment",
    "diagram_dot",
    "independent_joint_gains",
    "make_control_model",
    "make_plant",
    "make_user_plant",
    "quintic_segment",
    "save_diagram",
    "servo_gains",
    "set_point",
    "via_points",
]
