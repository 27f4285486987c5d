# Robots and their plants: the models the chapter controls, and what acts on them.
"""Robots and their plants: the models the chapter controls, and what acts on them.

The model catalogue (1-DOF mass, two-link arm, RP arm, flexible joint, 7-DOF arm) as parameters,
URDF writing and loading; user robots from URDF/SDF, contact scenes, actuation and gear
reduction, friction, disturbances, force sensing, and control models (the plant whose estimates a
controller uses).
"""

from .actuation import (GearReduction, GearReduction_, actuator_gear_ratios, actuator_rotor_inertias, reflected_inertias)
from .control_model import (IMPLICIT_DAMPING_APPROXIMATIONS, actuation_pseudoinverse, add_implicit_damping, check_control_model, implicit_damping_step, match_discrete_plant)
from .disturbance import (Constant, DisturbanceSource, DisturbanceSource_, Noise, Sinusoid, Step)
from .force_sensing import (ContactForceSensor, ContactForceSensor_, WristForceSensor, WristForceSensor_)
from .friction import (FrictionModel, JointFriction, JointFriction_)
from .models import (LoadedModel, add_model, add_model_to_builder, default_params, frame_pose, make_control_model, make_plant, model_names, model_path, model_urdf)
from .parameters import (DEFAULT_EFFORT_LIMIT, FlexibleJointParams, IIWA14_JOINTS, Iiwa14Params, ModelParams, PLANES, PrismaticParams, RPParams, TwoLinkParams, flexible_joint_resonance)
from .urdf import (END_EFFECTOR_FRAME, MODELS_DIR, PACKAGE_NAME, scale_inertias_in_urdf)
from .scenes import (ContactParams, CooperativeScene, WallScene, add_arm, add_tool, add_wall, make_arm_control_model, make_cooperative_scene, make_wall_scene)
from .user_robot import (COLLISION_MESH_EXTENSIONS, GEOMETRY_MODES, UserRobot, VISUAL_MESH_EXTENSIONS, add_user_robot, add_user_robot_to_builder, make_user_plant)

__all__ = ['COLLISION_MESH_EXTENSIONS', 'Constant', 'ContactForceSensor', 'ContactForceSensor_', 'ContactParams', 'CooperativeScene', 'DEFAULT_EFFORT_LIMIT', 'DisturbanceSource', 'DisturbanceSource_', 'END_EFFECTOR_FRAME', 'FlexibleJointParams', 'FrictionModel', 'GEOMETRY_MODES', 'GearReduction', 'GearReduction_', 'IIWA14_JOINTS', 'IMPLICIT_DAMPING_APPROXIMATIONS', 'Iiwa14Params', 'JointFriction', 'JointFriction_', 'LoadedModel', 'MODELS_DIR', 'ModelParams', 'Noise', 'PACKAGE_NAME', 'PLANES', 'PrismaticParams', 'RPParams', 'Sinusoid', 'Step', 'TwoLinkParams', 'UserRobot', 'VISUAL_MESH_EXTENSIONS', 'WallScene', 'WristForceSensor', 'WristForceSensor_', 'actuation_pseudoinverse', 'actuator_gear_ratios', 'actuator_rotor_inertias', 'add_arm', 'add_implicit_damping', 'add_model', 'add_model_to_builder', 'add_tool', 'add_user_robot', 'add_user_robot_to_builder', 'add_wall', 'check_control_model', 'default_params', 'flexible_joint_resonance', 'frame_pose', 'implicit_damping_step', 'make_arm_control_model', 'make_control_model', 'make_cooperative_scene', 'make_plant', 'make_user_plant', 'make_wall_scene', 'match_discrete_plant', 'model_names', 'model_path', 'model_urdf', 'reflected_inertias', 'scale_inertias_in_urdf']

from .frame_names import (find_frame, frame_names, frame_not_found_message)
from .urdf_sources import (PackageResolver, UserRobotWarning)

__all__ += ['PackageResolver', 'UserRobotWarning', 'find_frame', 'frame_names', 'frame_not_found_message']
