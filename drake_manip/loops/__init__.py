# Closed loops: building, simulating and logging them, and their reference trajectories.
"""Closed loops: building, simulating and logging them, and their reference trajectories.

LoopBuilder and SimulationResult, the 1-DOF and joint-space loop builders, joint and task
trajectories, and the wiring of controllers to a plant.
"""

from .joint_loops import (build_computed_torque_loop, build_independent_pd_loop)
from .one_dof import (CONTROLLERS, ONE_DOF_MODELS, build_one_dof_loop, controlled_inertia)
from .simulation import (ActuatorSaturationWarning, ControlLoop, LoopBuilder, NonFiniteInput, Signal, SimulationDiverged, SimulationResult, UnconnectedInput, simulation_limits)
from .task_trajectories import (TaskTrajectorySource, TaskTrajectorySource_, circle, straight_line)
from .trajectories import (DesiredTrajectorySource, DesiredTrajectorySource_, cubic_segment, quintic_segment, set_point, via_points)
from .wiring import (connect_actuation, connect_applied_forces, connect_task_space_servo)

__all__ = ['ActuatorSaturationWarning', 'CONTROLLERS', 'ControlLoop', 'DesiredTrajectorySource', 'DesiredTrajectorySource_', 'LoopBuilder', 'NonFiniteInput', 'ONE_DOF_MODELS', 'Signal', 'SimulationDiverged', 'SimulationResult', 'TaskTrajectorySource', 'TaskTrajectorySource_', 'UnconnectedInput', 'build_computed_torque_loop', 'build_independent_pd_loop', 'build_one_dof_loop', 'circle', 'connect_actuation', 'connect_applied_forces', 'connect_task_space_servo', 'controlled_inertia', 'cubic_segment', 'quintic_segment', 'set_point', 'simulation_limits', 'straight_line', 'via_points']
