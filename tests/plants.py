# Small plants built in code for the unit tests: a mass on a slide, two revolute joints.
"""Plants the unit tests build without a model file, so that each test file does not build its own,
and the two-link arm's kinematics and dynamics (7.53) derived by hand, the independent answer the
tests compare with.

Each function takes an unfinalized MultibodyPlant (standalone or already added to a builder),
adds the bodies, joints and actuators, finalizes it and returns it.
"""

import math

import numpy as np
from pydrake.multibody.tree import PrismaticJoint, RevoluteJoint, SpatialInertia, UnitInertia

__all__ = ["STANDARD_GRAVITY", "add_prismatic_mass", "add_two_revolute", "two_link_hand_terms",
           "two_link_points", "two_link_tip", "two_link_tip_jacobian", "two_link_tip_jacobian_dot"]

STANDARD_GRAVITY = 9.81  # m/s^2, MultibodyPlant's default


def add_prismatic_mass(plant, mass=1.0):
    """A point ``mass`` on the prismatic joint "x" along world x with actuator "x_actuator"."""
    body = plant.AddRigidBody("mass", SpatialInertia(mass, np.zeros(3), UnitInertia(0, 0, 0)))
    joint = plant.AddJoint(PrismaticJoint("x", plant.world_frame(), body.body_frame(), [1, 0, 0]))
    plant.AddJointActuator("x_actuator", joint)
    plant.Finalize()
    return plant


def add_two_revolute(plant, actuated=("j1", "j2")):
    """Two joints "j1", "j2" about z (gravity does no work); actuators declared in ``actuated`` order."""
    inertia = SpatialInertia.SolidSphereWithMass(1.0, 0.1)
    b1 = plant.AddRigidBody("b1", inertia)
    b2 = plant.AddRigidBody("b2", inertia)
    joints = {
        "j1": plant.AddJoint(RevoluteJoint("j1", plant.world_frame(), b1.body_frame(), [0, 0, 1])),
        "j2": plant.AddJoint(RevoluteJoint("j2", b1.body_frame(), b2.body_frame(), [0, 0, 1])),
    }
    for name in actuated:
        plant.AddJointActuator(f"{name}_actuator", joints[name])
    plant.Finalize()
    return plant


def two_link_hand_terms(q, w, m1, m2, l1=1.0, l2=1.0, vertical=True):
    """(7.53) for point masses, derived by hand: M, [m112 q1'q2' + m122 q2'^2, -m112/2 q1'^2], g.

    q is measured from the horizontal, positive q1 raising the arm; ``vertical`` False is the
    horizontal plane, where gravity does no work (g = 0).
    """
    q1, q2 = q
    c2, s2 = math.cos(q2), math.sin(q2)
    M = np.array([[m1 * l1**2 + m2 * (l1**2 + l2**2 + 2 * l1 * l2 * c2), m2 * (l2**2 + l1 * l2 * c2)],
                  [m2 * (l2**2 + l1 * l2 * c2), m2 * l2**2]])
    h = m2 * l1 * l2 * s2
    v = np.array([-2 * h * w[0] * w[1] - h * w[1] ** 2, h * w[0] ** 2])
    if vertical:
        g = STANDARD_GRAVITY * np.array([(m1 + m2) * l1 * math.cos(q1) + m2 * l2 * math.cos(q1 + q2),
                                         m2 * l2 * math.cos(q1 + q2)])
    else:
        g = np.zeros(2)
    return M, v, g


def two_link_points(q, l1=1.0, l2=1.0):
    """The elbow's and the tip's (x, z) in the arm's plane, q measured from the horizontal."""
    q12 = q[0] + q[1]
    p1 = np.array([l1 * math.cos(q[0]), l1 * math.sin(q[0])])
    return p1, p1 + np.array([l2 * math.cos(q12), l2 * math.sin(q12)])


def two_link_tip(q, l1=1.0, l2=1.0):
    """The tip's (x, z): (l1 c1 + l2 c12, l1 s1 + l2 s12)."""
    return two_link_points(q, l1, l2)[1]


def two_link_tip_jacobian(q, l1=1.0, l2=1.0):
    """d(x, z)/dq of the tip."""
    s1, c1 = math.sin(q[0]), math.cos(q[0])
    s12, c12 = math.sin(q[0] + q[1]), math.cos(q[0] + q[1])
    return np.array([[-l1 * s1 - l2 * s12, -l2 * s12], [l1 * c1 + l2 * c12, l2 * c12]])


def two_link_tip_jacobian_dot(q, w, l1=1.0, l2=1.0):
    """dJ/dt of the tip's Jacobian at joint velocities w."""
    s1, c1 = math.sin(q[0]), math.cos(q[0])
    s12, c12 = math.sin(q[0] + q[1]), math.cos(q[0] + q[1])
    w12 = w[0] + w[1]
    return np.array([[-l1 * c1 * w[0] - l2 * c12 * w12, -l2 * c12 * w12],
                     [-l1 * s1 * w[0] - l2 * s12 * w12, -l2 * s12 * w12]])
