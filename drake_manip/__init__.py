# drake_manip: the manipulator control chapter of CS223A as executable Drake block diagrams.
"""drake_manip: Khatib's "Manipulator Control" (CS223A, chapter 7) in Drake.

Every controller of the chapter is a Drake LeafSystem built from the
chapter's decomposition: a unit-mass *servo* (:mod:`drake_manip.servo`), a
*model-based portion* (:mod:`drake_manip.compensation`, and the joint- and
operational-space decouplings), plain PD (:mod:`drake_manip.pd`), friction
and disturbances, wired to a MultibodyPlant with a DiagramBuilder.
The chapter's figures are in :mod:`drake_manip.figures`.
"""

from .compensation import MassFrictionCompensation
from .disturbance import Constant, DisturbanceSource, Noise, Sinusoid, Step
from .friction import FrictionModel, JointFriction
from .graphviz import diagram_dot, save_diagram
from .pd import PDController
from .servo import UnitMassServo, servo_gains
from .simulation import ControlLoop, LoopBuilder, Signal, SimulationDiverged, SimulationResult
from .trajectories import (DesiredTrajectorySource, cubic_segment, quintic_segment, set_point,
                           via_points)
from .wiring import connect_actuation, connect_applied_forces

__version__ = "0.1.0"

__all__ = [
    "Constant",
    "ControlLoop",
    "DesiredTrajectorySource",
    "DisturbanceSource",
    "FrictionModel",
    "JointFriction",
    "LoopBuilder",
    "MassFrictionCompensation",
    "Noise",
    "PDController",
    "Signal",
    "SimulationDiverged",
    "SimulationResult",
    "Sinusoid",
    "Step",
    "UnitMassServo",
    "connect_actuation",
    "connect_applied_forces",
    "cubic_segment",
    "diagram_dot",
    "quintic_segment",
    "save_diagram",
    "servo_gains",
    "set_point",
    "via_points",
]
