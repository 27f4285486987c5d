# Force sensing from a simulated plant: a wrist force/torque sensor (weld reaction) and summed contact forces.
"""Measured forces for force control (Fig 7.28).

A hybrid position/force controller closes its force loop on a measured force.
MultibodyPlant gives it two ways:

- :class:`WristForceSensor`: the reaction of the weld joint holding the tool
  at the wrist (``get_reaction_forces_output_port``), what a force/torque
  sensor between wrist and tool reads (a tool with mass adds its weight and
  inertial forces, as on a real sensor);
- :class:`ContactForceSensor`: the sum of the contact forces a body applies
  on every body it touches (``get_contact_results_output_port``), point
  contact and hydroelastic.

Both report a wrench [torque; force] (Drake's spatial-vector order) about the
sensed frame's origin in the world (``F_W``); the wrist sensor also reports it
in its own frame (``F_S``). Sign: the wrench the robot applies on its
environment, so pressing on a wall along +x reads a positive x force. On a
discrete plant these ports are sampled, so a controller reading them is not in
an algebraic loop with the contact solver.

Example::

    sensor = builder.AddSystem(WristForceSensor(plant, "wrist"))
    builder.Connect(plant.get_reaction_forces_output_port(), sensor.get_input_port_reaction_forces())
    builder.Connect(plant.get_body_poses_output_port(), sensor.get_input_port_body_poses())
"""

from __future__ import annotations

import numpy as np
from pydrake.autodiffutils import AutoDiffXd
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform_
from pydrake.multibody.math import SpatialForce_
from pydrake.multibody.plant import ContactResults_
from pydrake.systems.framework import LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem

from .. import _template_scope  # noqa: F401  (before the template systems below)

__all__ = ["ContactForceSensor", "ContactForceSensor_", "WristForceSensor", "WristForceSensor_"]


def _check_plant(plant):
    if not hasattr(plant, "get_reaction_forces_output_port") or not plant.is_finalized():
        raise ValueError("plant must be a finalized MultibodyPlant")


def _find_joint(plant, joint):
    if isinstance(joint, str):
        if not plant.HasJointNamed(joint):
            raise ValueError(f"joint {joint!r} is not a joint of the plant")
        joint = plant.GetJointByName(joint)
    if not hasattr(joint, "frame_on_child"):
        raise ValueError(f"joint must be a joint name or a Joint of the plant, got {joint!r}")
    if joint.num_velocities() != 0:
        raise ValueError(
            f"joint {joint.name()!r} must be a weld joint (a sensor carries the load rigidly), "
            f"it has {joint.num_velocities()} degrees of freedom")
    return joint


def _find_body(plant, body):
    if isinstance(body, str):
        if not plant.HasBodyNamed(body):
            raise ValueError(f"body {body!r} is not a body of the plant")
        body = plant.GetBodyByName(body)
    if not hasattr(body, "body_frame"):
        raise ValueError(f"body must be a body name or a RigidBody of the plant, got {body!r}")
    return body


def _wrench(spatial_force):
    return np.concatenate([spatial_force.rotational(), spatial_force.translational()])


@TemplateSystem.define("WristForceSensor_", T_list=[float, AutoDiffXd])
def WristForceSensor_(T):
    class Impl(LeafSystem_[T]):
        """A wrist force/torque sensor: the reaction of the weld joint holding the tool.

            F_S = F_CJc_Jc,   F_W = R_WJc F_S

        where F_CJc_Jc is the wrench the parent body (the wrist) applies on
        the child (the tool) at the joint's child frame Jc, expressed in Jc
        (MultibodyPlant's reaction forces).  For a massless tool this is the
        wrench the tool applies on its environment.

        .. pydrake_system::

            name: WristForceSensor
            input_ports:
            - reaction_forces
            - body_poses
            output_ports:
            - F_S
            - F_W

        Connect ``reaction_forces`` to the plant's
        ``get_reaction_forces_output_port()`` and ``body_poses`` to its
        ``get_body_poses_output_port()``.

        Args:
            plant: The simulated, finalized MultibodyPlant.
            joint: The weld joint between wrist and tool (name or Joint).

        Raises:
            ValueError: Not a finalized plant, no such joint, or the joint
                is not a weld.
        """

        def _construct(self, plant, joint, converter=None):
            LeafSystem_[T].__init__(self, converter)
            _check_plant(plant)
            joint = _find_joint(plant, joint)
            self._plant = plant
            self._joint = joint
            self._joint_index = int(joint.index())
            self._child_index = int(joint.child_body().index())
            self._X_CJc = joint.frame_on_child().GetFixedPoseInBodyFrame().cast[T]()
            self._reactions = self.DeclareAbstractInputPort(
                "reaction_forces",
                AbstractValue.Make([SpatialForce_[T]() for _ in range(plant.num_joints())]))
            self._poses = self.DeclareAbstractInputPort(
                "body_poses",
                AbstractValue.Make([RigidTransform_[T]() for _ in range(plant.num_bodies())]))
            self._sensor_port = self.DeclareVectorOutputPort(
                "F_S", 6, self._calc_sensor,
                prerequisites_of_calc={self.input_port_ticket(self._reactions.get_index())})
            self._world_port = self.DeclareVectorOutputPort(
                "F_W", 6, self._calc_world, prerequisites_of_calc={self.all_input_ports_ticket()})

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, other._plant, other._joint, converter=converter)

        def get_input_port_reaction_forces(self):
            return self._reactions

        def get_input_port_body_poses(self):
            return self._poses

        def get_output_port_F_S(self):
            return self._sensor_port

        def get_output_port_F_W(self):
            return self._world_port

        @property
        def joint(self):
            """The sensed weld joint."""
            return self._joint

        def _reading(self, context):
            return self._reactions.Eval(context)[self._joint_index]

        def _calc_sensor(self, context, output):
            output.SetFromVector(_wrench(self._reading(context)))

        def _calc_world(self, context, output):
            X_WC = self._poses.Eval(context)[self._child_index]
            R_WJ = (X_WC @ self._X_CJc).rotation()
            output.SetFromVector(_wrench(self._reading(context).Rotate(R_WJ)))

    return Impl


WristForceSensor = WristForceSensor_[None]


@TemplateSystem.define("ContactForceSensor_", T_list=[float, AutoDiffXd])
def ContactForceSensor_(T):
    class Impl(LeafSystem_[T]):
        """The net contact wrench a body applies on everything it touches.

            F_W = sum_c [ (p_WC - p_WBo) x f_c ; f_c ]

        over the point contacts c of the body (force f_c at the contact point
        C, on the other body) and the hydroelastic contact surfaces it is part
        of (their resultant wrench at the surface's centroid), about the body
        origin Bo, expressed in the world.

        .. pydrake_system::

            name: ContactForceSensor
            input_ports:
            - contact_results
            - body_poses
            output_ports:
            - F_W

        Args:
            plant: The simulated, finalized MultibodyPlant.
            body: The sensed body (name or RigidBody).

        Raises:
            ValueError: Not a finalized plant, or no such body.
        """

        def _construct(self, plant, body, converter=None):
            LeafSystem_[T].__init__(self, converter)
            _check_plant(plant)
            body = _find_body(plant, body)
            self._plant = plant
            self._body = body
            self._body_index = body.index()
            self._geometries = set(plant.GetCollisionGeometriesForBody(body))
            self._results = self.DeclareAbstractInputPort(
                "contact_results", AbstractValue.Make(ContactResults_[T]()))
            self._poses = self.DeclareAbstractInputPort(
                "body_poses",
                AbstractValue.Make([RigidTransform_[T]() for _ in range(plant.num_bodies())]))
            self._output = self.DeclareVectorOutputPort(
                "F_W", 6, self._calc, prerequisites_of_calc={self.all_input_ports_ticket()})

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, other._plant, other._body, converter=converter)

        def get_input_port_contact_results(self):
            return self._results

        def get_input_port_body_poses(self):
            return self._poses

        def get_output_port_F_W(self):
            return self._output

        @property
        def body(self):
            """The sensed body."""
            return self._body

        def _calc(self, context, output):
            results = self._results.Eval(context)
            p_WBo = self._poses.Eval(context)[int(self._body_index)].translation()
            torque = np.zeros(3, dtype=p_WBo.dtype)
            force = np.zeros(3, dtype=p_WBo.dtype)
            for i in range(results.num_point_pair_contacts()):
                info = results.point_pair_contact_info(i)
                # contact_force() acts on body B; the body applies its opposite on A.
                if info.bodyA_index() == self._body_index:
                    f = info.contact_force()
                elif info.bodyB_index() == self._body_index:
                    f = -info.contact_force()
                else:
                    continue
                torque = torque + np.cross(info.contact_point() - p_WBo, f)
                force = force + f
            for i in range(results.num_hydroelastic_contacts()):
                info = results.hydroelastic_contact_info(i)
                surface = info.contact_surface()
                # F_Ac_W acts on the body of geometry M at the centroid C.
                if surface.id_M() in self._geometries:
                    sign = -1.0
                elif surface.id_N() in self._geometries:
                    sign = 1.0
                else:
                    continue
                F = info.F_Ac_W()
                f = sign * F.translational()
                torque = (torque + sign * F.rotational()
                          + np.cross(surface.centroid() - p_WBo, f))
                force = force + f
            output.SetFromVector(np.concatenate([torque, force]))

    return Impl


ContactForceSensor = ContactForceSensor_[None]
