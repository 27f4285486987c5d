# The chapter's control laws, each a Drake system.
"""The chapter's control laws, each a Drake system.

The unit-mass servo (7.27, 7.35, 7.43), plain PD (7.20, 7.59), the model-based portions
(7.30-7.32, 7.64, 7.83), joint coupling (7.54-7.55), computed torque (7.66-7.67), task space and
orientation errors, Jacobian-transpose control (7.71), operational space control (7.75-7.85),
hybrid position/force control (Fig 7.28), cooperating arms (Fig 7.20), inverse kinematics and
resolved-rate task transformation (Fig 7.3, 7.4), and energy monitoring.
"""

from .._lazy import lazy_exports

# Each public name and the module it is imported from on first use (module __getattr__), so that
# importing one law does not import every other law.
_HOMES = {
    "FrictionTerm": "compensation", "GravityTerm": "compensation",
    "MassFrictionCompensation": "compensation", "MassFrictionCompensation_": "compensation",
    "SpringTerm": "compensation", "ViscousTerm": "compensation", "as_beta": "compensation",
    "linear_beta": "compensation", "plant_beta": "compensation",
    "ComputedTorqueController": "computed_torque", "actuator_effort_limits": "computed_torque",
    "integral_authority_limit": "computed_torque", "AugmentedObjectTerms": "cooperative",
    "CooperatingArm": "cooperative", "CooperativeController": "cooperative",
    "DISTRIBUTIONS": "cooperative", "GraspedObject": "cooperative",
    "augmented_object_terms": "cooperative", "distribute_wrench": "cooperative",
    "grasp_matrix": "cooperative", "grasping_positions": "cooperative",
    "object_dynamics": "cooperative", "COUPLING_TERMS": "coupling", "JointCoupling": "coupling",
    "JointCoupling_": "coupling", "independent_joint_gains": "coupling",
    "joint_inertias": "coupling", "JointSpaceDecoupling": "decoupling",
    "JointSpaceDecoupling_": "decoupling", "ENERGY_LABELS": "energy", "EnergyMonitor": "energy",
    "EnergyMonitor_": "energy", "ForceServo": "hybrid_force", "ForceServo_": "hybrid_force",
    "HybridForceMotionController": "hybrid_force", "HybridTask": "hybrid_force",
    "contact_task_force": "hybrid_force", "steady_normal_force": "hybrid_force",
    "steady_tangential_error": "hybrid_force", "JacobianTransposeController": "jacobian_transpose",
    "JacobianTransposeController_": "jacobian_transpose",
    "DEFAULT_SINGULARITY_THRESHOLD": "operational_space",
    "OperationalSpaceController": "operational_space",
    "OperationalSpaceController_": "operational_space",
    "OperationalSpaceDecoupling": "operational_space",
    "OperationalSpaceDecoupling_": "operational_space",
    "OperationalSpaceTerms": "operational_space", "effort_limits": "operational_space",
    "operational_space_terms": "operational_space", "task_scaling": "operational_space",
    "orientation_error": "orientation", "quaternion_error": "orientation",
    "relative_rotation_vector": "orientation", "rotation_vector_from_quaternion": "orientation",
    "PDController": "pd", "PDController_": "pd", "ANTI_WINDUP": "servo",
    "LinearUnitMassServo": "servo", "LinearUnitMassServo_": "servo", "UnitMassServo": "servo",
    "UnitMassServo_": "servo", "servo_gains": "servo", "AXIS_NAMES": "task_space",
    "OperationalTask": "task_space", "POSE_SIZE": "task_space", "TaskFrame": "task_space",
    "TaskKinematics": "task_space", "TaskKinematics_": "task_space", "TaskSpaceServo": "task_space",
    "TaskSpaceServo_": "task_space", "pose_error": "task_space", "pose_from_vector": "task_space",
    "pose_vector": "task_space", "InverseKinematicsTransformation": "task_transformation",
    "PositionToPose": "task_transformation",
    "ResolvedMotionRateTransformation": "task_transformation",
    "ResolvedMotionRateTransformation_": "task_transformation",
    "damped_pseudoinverse": "task_transformation", "JointLimitHandling": "joint_limits",
    "mid_range_posture": "joint_limits", "OperationalSpaceOptions": "operational_space_law",
    "SingularityHandling": "singularity",
}


# Each name is imported from its module on first use.
__getattr__, __dir__ = lazy_exports(__name__, _HOMES)


__all__ = sorted(_HOMES)  # the public names are the table's
