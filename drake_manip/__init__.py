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

Example::

    from drake_manip import build_one_dof_loop, get_figure, physical_gains

    kp, kv = physical_gains(mass=2.0, omega=4.0, zeta=0.5)    # (7.25, 7.26): 32 N/m, 8 N s/m
    loop = build_one_dof_loop(controller="pd", plant_params=dict(mass=2.0), kp=kp, kv=kv,
                              desired=1.0)
    result = loop.simulate(6.0, positions=[0.0])              # result["state"]["x"]
    run = get_figure("fig7_09").run()                         # Fig 7.9 against (7.22)
"""

from ._lazy import lazy_exports
from ._version import __version__
# Each public name and the subpackage it is imported from on first use (module __getattr__).
_HOMES = {
    "ComputedTorqueController": "control", "CooperatingArm": "control",
    "CooperativeController": "control", "EnergyMonitor": "control", "ForceServo": "control",
    "GraspedObject": "control", "HybridForceMotionController": "control", "HybridTask": "control",
    "InverseKinematicsTransformation": "control", "JacobianTransposeController": "control",
    "JointCoupling": "control", "JointSpaceDecoupling": "control", "LinearUnitMassServo": "control",
    "MassFrictionCompensation": "control", "OperationalSpaceController": "control",
    "OperationalSpaceDecoupling": "control", "OperationalTask": "control",
    "PDController": "control", "ResolvedMotionRateTransformation": "control",
    "TaskKinematics": "control", "TaskSpaceServo": "control", "UnitMassServo": "control",
    "independent_joint_gains": "control", "servo_gains": "control",
    "ANTI_WINDUP": "control", "FrictionTerm": "control", "GravityTerm": "control",
    "SpringTerm": "control", "ViscousTerm": "control", "as_beta": "control",
    "linear_beta": "control", "plant_beta": "control",
    "analyze_second_order": "design", "check_gain_limits": "design", "effective_inertia": "design",
    "geared_gains": "design", "max_admissible_omega": "design", "physical_gains": "design",
    "unit_mass_gains": "design",
    "all_figures": "figures", "get_figure": "figures",
    "ControlLoop": "loops", "DesiredTrajectorySource": "loops", "LoopBuilder": "loops",
    "Signal": "loops", "SimulationDiverged": "loops", "SimulationResult": "loops",
    "TaskTrajectorySource": "loops", "build_computed_torque_loop": "loops",
    "build_independent_pd_loop": "loops", "build_one_dof_loop": "loops", "circle": "loops",
    "connect_actuation": "loops", "connect_applied_forces": "loops", "cubic_segment": "loops",
    "quintic_segment": "loops", "set_point": "loops", "straight_line": "loops",
    "via_points": "loops",
    "diagram_dot": "output", "save_diagram": "output",
    "Constant": "robots", "ContactForceSensor": "robots", "DisturbanceSource": "robots",
    "FrictionModel": "robots", "GearReduction": "robots", "JointFriction": "robots",
    "Noise": "robots", "Sinusoid": "robots", "Step": "robots", "WristForceSensor": "robots",
    "add_model_to_builder": "robots", "add_user_robot": "robots", "make_control_model": "robots",
    "make_plant": "robots", "make_user_plant": "robots", "match_discrete_plant": "robots",
    "UserRobotWarning": "robots",
    "simulation_limits": "loops", "NonFiniteInput": "loops", "UnconnectedInput": "loops",
    "ActuatorSaturationWarning": "loops",
    "OperationalSpaceOptions": "control", "SingularityHandling": "control",
    "JointLimitHandling": "control",
}


# Each name is imported from its module on first use.
__getattr__, __dir__ = lazy_exports(__name__, _HOMES)


__all__ = sorted(_HOMES)  # the public names are the table's
