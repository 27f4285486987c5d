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


__all__ = ['ANTI_WINDUP', 'AXIS_NAMES', 'AugmentedObjectTerms', 'COUPLING_TERMS',
           'ComputedTorqueController', 'CooperatingArm', 'CooperativeController',
           'DEFAULT_SINGULARITY_THRESHOLD', 'DISTRIBUTIONS', 'ENERGY_LABELS', 'EnergyMonitor',
           'EnergyMonitor_', 'ForceServo', 'ForceServo_', 'FrictionTerm', 'GraspedObject',
           'GravityTerm', 'HybridForceMotionController', 'HybridTask',
           'InverseKinematicsTransformation', 'JacobianTransposeController',
           'JacobianTransposeController_', 'JointCoupling', 'JointCoupling_',
           'JointLimitHandling', 'JointSpaceDecoupling', 'JointSpaceDecoupling_',
           'LinearUnitMassServo', 'LinearUnitMassServo_', 'MassFrictionCompensation',
           'MassFrictionCompensation_', 'OperationalSpaceController',
           'OperationalSpaceController_', 'OperationalSpaceDecoupling',
           'OperationalSpaceDecoupling_', 'OperationalSpaceOptions', 'OperationalSpaceTerms',
           'OperationalTask', 'PDController', 'PDController_', 'POSE_SIZE', 'PositionToPose',
           'ResolvedMotionRateTransformation', 'ResolvedMotionRateTransformation_',
           'SingularityHandling', 'SpringTerm', 'TaskFrame', 'TaskKinematics',
           'TaskKinematics_', 'TaskSpaceServo', 'TaskSpaceServo_', 'UnitMassServo',
           'UnitMassServo_', 'ViscousTerm', 'actuator_effort_limits', 'as_beta',
           'augmented_object_terms', 'contact_task_force', 'damped_pseudoinverse',
           'distribute_wrench', 'effort_limits', 'grasp_matrix', 'grasping_positions',
           'independent_joint_gains', 'integral_authority_limit', 'joint_inertias',
           'linear_beta', 'mid_range_posture', 'object_dynamics', 'operational_space_terms',
           'orientation_error', 'plant_beta', 'pose_error', 'pose_from_vector', 'pose_vector',
           'quaternion_error', 'relative_rotation_vector', 'rotation_vector_from_quaternion',
           'servo_gains', 'steady_normal_force', 'steady_tangential_error', 'task_scaling']
