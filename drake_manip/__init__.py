# drake_manip: the manipulator control chapter of CS223A as executable Drake block diagrams.
"""drake_manip: Khatib's "Manipulator Control" (CS223A, chapter 7) in Drake.

Every controller of the chapter is a Drake LeafSystem built from the
chapter's decomposition: a unit-mass *servo* (:mod:`drake_manip.servo`), a
*model-based portion* (:mod:`drake_manip.compensation`, and the joint- and
operational-space decouplings), plain PD (:mod:`drake_manip.pd`), friction
and disturbances, wired to a MultibodyPlant with a DiagramBuilder.
The chapter's figures are in :mod:`drake_manip.figures`.
"""

from .actuation import GearReduction
from .compensation import MassFrictionCompensation
from .computed_torque import ComputedTorqueController
from .cooperative import CooperatingArm, CooperativeController, GraspedObject
from .coupling import JointCoupling, independent_joint_gains
from .decoupling import JointSpaceDecoupling
from .disturbance import Constant, DisturbanceSource, Noise, Sinusoid, Step
from .energy import EnergyMonitor
from .force_sensing import ContactForceSensor, WristForceSensor
from .friction import FrictionModel, JointFriction
from .graphviz import diagram_dot, save_diagram
from .hybrid_force import ForceServo, HybridForceMotionController, HybridTask
from .jacobian_transpose import JacobianTransposeController
from .models import add_model_to_builder, make_control_model, make_plant
from .one_dof import build_one_dof_loop
from .operational_space import OperationalSpaceController, OperationalSpaceDecoupling
from .pd import PDController
from .servo import LinearUnitMassServo, UnitMassServo, servo_gains
from .simulation import ControlLoop, LoopBuilder, Signal, SimulationDiverged, SimulationResult
from .task_space import OperationalTask, TaskKinematics, TaskSpaceServo
from .task_trajectories import TaskTrajectorySource
from .task_transformation import InverseKinematicsTransformation, ResolvedMotionRateTransformation
from .trajectories import (DesiredTrajectorySource, cubic_segment, quintic_segment, set_point,
                           via_points)
from .user_robot import add_user_robot, make_user_plant
from .wiring import connect_actuation, connect_applied_forces

__version__ = "0.1.0"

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
