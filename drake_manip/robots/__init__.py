# Robots and their plants: the models the chapter controls, and what acts on them.
"""Robots and their plants: the models the chapter controls, and what acts on them.

The model catalogue (1-DOF mass, two-link arm, RP arm, flexible joint, 7-DOF arm) as parameters,
URDF writing and loading; user robots from URDF/SDF, contact scenes, actuation and gear
reduction, friction, disturbances, force sensing, and control models (the plant whose estimates a
controller uses).
"""

from .._lazy import lazy_exports

# Each public name and the module it is imported from on first use (module __getattr__), so that
# building a 1-DOF plant does not import user robots, contact scenes or force sensing.
_HOMES = {
    "GearReduction": "actuation", "GearReduction_": "actuation",
    "actuator_gear_ratios": "actuation", "actuator_rotor_inertias": "actuation",
    "reflected_inertias": "actuation",
    "IMPLICIT_DAMPING_APPROXIMATIONS": "control_model", "actuation_pseudoinverse": "control_model",
    "add_implicit_damping": "control_model", "check_control_model": "control_model",
    "implicit_damping_step": "control_model", "match_discrete_plant": "control_model",
    "Constant": "disturbance", "DisturbanceSource": "disturbance",
    "DisturbanceSource_": "disturbance", "Noise": "disturbance", "Sinusoid": "disturbance",
    "Step": "disturbance",
    "ContactForceSensor": "force_sensing", "ContactForceSensor_": "force_sensing",
    "WristForceSensor": "force_sensing", "WristForceSensor_": "force_sensing",
    "find_frame": "frame_names", "frame_names": "frame_names",
    "frame_not_found_message": "frame_names",
    "FrictionModel": "friction", "JointFriction": "friction", "JointFriction_": "friction",
    "LoadedModel": "models", "add_model": "models", "add_model_to_builder": "models",
    "default_params": "models", "frame_pose": "models", "make_control_model": "models",
    "make_plant": "models", "model_names": "models", "model_path": "models",
    "model_urdf": "models",
    "DEFAULT_EFFORT_LIMIT": "parameters", "FlexibleJointParams": "parameters",
    "IIWA14_JOINTS": "parameters", "Iiwa14Params": "parameters", "ModelParams": "parameters",
    "PLANES": "parameters", "PrismaticParams": "parameters", "RPParams": "parameters",
    "TwoLinkParams": "parameters", "flexible_joint_resonance": "parameters",
    "ContactParams": "scenes", "CooperativeScene": "scenes", "WallScene": "scenes",
    "add_arm": "scenes", "add_tool": "scenes", "add_wall": "scenes",
    "make_arm_control_model": "scenes", "make_cooperative_scene": "scenes",
    "make_wall_scene": "scenes",
    "END_EFFECTOR_FRAME": "urdf", "MODELS_DIR": "urdf", "PACKAGE_NAME": "urdf",
    "scale_inertias_in_urdf": "urdf",
    "PackageResolver": "urdf_sources", "UserRobotWarning": "urdf_sources",
    "COLLISION_MESH_EXTENSIONS": "user_robot", "GEOMETRY_MODES": "user_robot",
    "UserRobot": "user_robot", "VISUAL_MESH_EXTENSIONS": "user_robot",
    "add_user_robot": "user_robot", "add_user_robot_to_builder": "user_robot",
    "make_user_plant": "user_robot",
}


# Each name is imported from its module on first use.
__getattr__, __dir__ = lazy_exports(__name__, _HOMES)


__all__ = sorted(_HOMES)  # the public names are the table's
