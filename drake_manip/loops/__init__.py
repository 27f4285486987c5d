# Closed loops: building, simulating and logging them, and their reference trajectories.
"""Closed loops: building, simulating and logging them, and their reference trajectories.

LoopBuilder and SimulationResult, the 1-DOF and joint-space loop builders, joint and task
trajectories, and the wiring of controllers to a plant.
"""

from .._lazy import lazy_exports

# Each public name and the module it is imported from on first use (module __getattr__), so that
# building a 1-DOF loop does not import the joint-space and task-space loops.
_HOMES = {
    "build_computed_torque_loop": "joint_loops", "build_independent_pd_loop": "joint_loops",
    "CONTROLLERS": "one_dof", "ONE_DOF_MODELS": "one_dof", "build_one_dof_loop": "one_dof",
    "controlled_inertia": "one_dof", "ActuatorSaturationWarning": "simulation",
    "ControlLoop": "simulation", "LoopBuilder": "simulation", "NonFiniteInput": "simulation",
    "Signal": "simulation", "SimulationDiverged": "simulation", "SimulationResult": "simulation",
    "UnconnectedInput": "simulation", "simulation_limits": "simulation",
    "TaskTrajectorySource": "task_trajectories", "TaskTrajectorySource_": "task_trajectories",
    "circle": "task_trajectories", "straight_line": "task_trajectories",
    "DesiredTrajectorySource": "trajectories", "DesiredTrajectorySource_": "trajectories",
    "cubic_segment": "trajectories", "quintic_segment": "trajectories", "set_point": "trajectories",
    "via_points": "trajectories", "connect_actuation": "wiring", "connect_applied_forces": "wiring",
    "connect_task_space_servo": "wiring",
}


# Each name is imported from its module on first use.
__getattr__, __dir__ = lazy_exports(__name__, _HOMES)


__all__ = sorted(_HOMES)  # the public names are the table's
