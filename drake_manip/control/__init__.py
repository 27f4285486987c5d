# The chapter's control laws, each a Drake system.
"""The chapter's control laws, each a Drake system.

The unit-mass servo (7.27, 7.35, 7.43), plain PD (7.20, 7.59), the model-based portions
(7.30-7.32, 7.64, 7.83), joint coupling (7.54-7.55), computed torque (7.66-7.67), task space and
orientation errors, Jacobian-transpose control (7.71), operational space control (7.75-7.85),
hybrid position/force control (Fig 7.28), cooperating arms (Fig 7.20), inverse kinematics and
resolved-rate task transformation (Fig 7.3, 7.4), and energy monitoring.
"""

from .compensation import (FrictionTerm, GravityTerm, MassFrictionCompensation, MassFrictionCompensation_, SpringTerm, ViscousTerm, as_beta, linear_beta, plant_beta)
from .computed_torque import (ComputedTorqueController, actuator_effort_limits, integral_authority_limit)
from .cooperative import (AugmentedObjectTerms, CooperatingArm, CooperativeController, DISTRIBUTIONS, GraspedObject, augmented_object_terms, distribute_wrench, grasp_matrix, grasping_positions, object_dynamics)
from .coupling import (COUPLING_TERMS, JointCoupling, JointCoupling_, independent_joint_gains, joint_inertias)
from .decoupling import (JointSpaceDecoupling, JointSpaceDecoupling_)
from .energy import (ENERGY_LABELS, EnergyMonitor, EnergyMonitor_)
from .hybrid_force import (ForceServo, ForceServo_, HybridForceMotionController, HybridTask, contact_task_force, steady_normal_force, steady_tangential_error)
from .jacobian_transpose import (JacobianTransposeController, JacobianTransposeController_)
from .operational_space import (DEFAULT_SINGULARITY_THRESHOLD, OperationalSpaceController, OperationalSpaceController_, OperationalSpaceDecoupling, OperationalSpaceDecoupling_, OperationalSpaceTerms, effort_limits, operational_space_terms, task_scaling)
from .orientation import (orientation_error, quaternion_error, relative_rotation_vector, rotation_vector_from_quaternion)
from .pd import (PDController, PDController_)
from .servo import (ANTI_WINDUP, LinearUnitMassServo, LinearUnitMassServo_, UnitMassServo, UnitMassServo_, servo_gains)
from .task_space import (AXIS_NAMES, OperationalTask, POSE_SIZE, TaskFrame, TaskKinematics, TaskKinematics_, TaskSpaceServo, TaskSpaceServo_, pose_error, pose_from_vector, pose_vector)
from .task_transformation import (InverseKinematicsTransformation, PositionToPose, ResolvedMotionRateTransformation, ResolvedMotionRateTransformation_, damped_pseudoinverse)

__all__ = ['ANTI_WINDUP', 'AXIS_NAMES', 'AugmentedObjectTerms', 'COUPLING_TERMS', 'ComputedTorqueController', 'CooperatingArm', 'CooperativeController', 'DEFAULT_SINGULARITY_THRESHOLD', 'DISTRIBUTIONS', 'ENERGY_LABELS', 'EnergyMonitor', 'EnergyMonitor_', 'ForceServo', 'ForceServo_', 'FrictionTerm', 'GraspedObject', 'GravityTerm', 'HybridForceMotionController', 'HybridTask', 'InverseKinematicsTransformation', 'JacobianTransposeController', 'JacobianTransposeController_', 'JointCoupling', 'JointCoupling_', 'JointSpaceDecoupling', 'JointSpaceDecoupling_', 'LinearUnitMassServo', 'LinearUnitMassServo_', 'MassFrictionCompensation', 'MassFrictionCompensation_', 'OperationalSpaceController', 'OperationalSpaceController_', 'OperationalSpaceDecoupling', 'OperationalSpaceDecoupling_', 'OperationalSpaceTerms', 'OperationalTask', 'PDController', 'PDController_', 'POSE_SIZE', 'PositionToPose', 'ResolvedMotionRateTransformation', 'ResolvedMotionRateTransformation_', 'SpringTerm', 'TaskFrame', 'TaskKinematics', 'TaskKinematics_', 'TaskSpaceServo', 'TaskSpaceServo_', 'UnitMassServo', 'UnitMassServo_', 'ViscousTerm', 'actuator_effort_limits', 'as_beta', 'augmented_object_terms', 'contact_task_force', 'damped_pseudoinverse', 'distribute_wrench', 'effort_limits', 'grasp_matrix', 'grasping_positions', 'independent_joint_gains', 'integral_authority_limit', 'joint_inertias', 'linear_beta', 'object_dynamics', 'operational_space_terms', 'orientation_error', 'plant_beta', 'pose_error', 'pose_from_vector', 'pose_vector', 'quaternion_error', 'relative_rotation_vector', 'rotation_vector_from_quaternion', 'servo_gains', 'steady_normal_force', 'steady_tangential_error', 'task_scaling']

from .joint_limits import (JointLimitHandling, mid_range_posture)
from .operational_space_law import (OperationalSpaceOptions)
from .singularity import (SingularityHandling)

__all__ += ['JointLimitHandling', 'OperationalSpaceOptions', 'SingularityHandling', 'mid_range_posture']
