#!/usr/bin/env python3
"""Drake (pydrake 1.51) as an engine behind the Rust loop (biped_sim::engine).

Not a copy of the loop: the Rust side (sim/src/engine/drake.rs) owns the start,
protocol, command stream, servo law, pushes, fall stop and measurements, as for
rapier and MuJoCo. This process only builds the robot it is sent, realises each
joint's drive over a step, steps, and reports the state. One JSON object per
line on stdin, one reply per line on stdout:

  {"build": {...}}                       -> {"ok": true, "mass_kg": m, "state": S}
  {"step": {"drives": [[kp, kd, target, velocity, max_torque] x 12],
            "torso_force": [fx, fy, fz]}} -> {"ok": true, "state": S}
                                          or {"ok": false, "error": "..."}

S = {"q": [12], "qd": [12], "torso": [x y z qw qx qy qz], "com": [3],
     "feet": [[x y z qw qx qy qz] x 2], "contacts": [[[px py pz fx fy fz] ...] x 2]}
(world frame; the foot frame is the sole's; contact forces act on the foot).

The drive law over a step is the clamped PD of sim/src/actuation.rs (`Drive`),
evaluated on the state continuously: tau = clamp(kp (target - q) + kd
(velocity - qd), -max, max) (`drive_torque`, checked against the Rust law on
10^4 random inputs by tests/drake.rs). The sole contact is Drake's compliant
point contact at the four sole corners -- Hunt-Crossley f_n = k x (1 + d xdot),
the stated law's normal part exactly -- with Drake's regularised (Stribeck)
friction in place of the law's stick spring (stiction tolerance 1e-4 m/s).
"""

import json
import math
import sys
import time

import numpy as np
from pydrake.all import (
    AbstractValue,
    AddContactMaterial,
    AddMultibodyPlant,
    ApplySimulatorConfig,
    CoulombFriction,
    DiagramBuilder,
    ExternallyAppliedSpatialForce,
    FixedOffsetFrame,
    HalfSpace,
    LeafSystem,
    MultibodyPlantConfig,
    ProximityProperties,
    Quaternion,
    RevoluteJoint,
    RigidTransform,
    RotationalInertia,
    Simulator,
    SimulatorConfig,
    SpatialForce,
    SpatialInertia,
    Sphere,
)


def drive_torque(kp, kd, target, velocity, max_torque, q, qd):
    """The Drive law (sim/src/actuation.rs): clamped PD, 0 for max_torque <= 0."""
    if max_torque <= 0.0:
        return 0.0
    raw = kp * (target - q) + kd * (velocity - qd)
    return min(max(raw, -max_torque), max_torque)


def iso(p, quat_wxyz):
    return RigidTransform(Quaternion(np.array(quat_wxyz) / np.linalg.norm(quat_wxyz)), np.array(p))


def spatial_inertia(mass, com, inertia):
    """SpatialInertia about the body origin from a mass, a COM and the inertia about the COM."""
    i = np.array(inertia)
    rot = RotationalInertia(i[0][0], i[1][1], i[2][2], i[0][1], i[0][2], i[1][2])
    return SpatialInertia.MakeFromCentralInertia(mass, np.array(com), rot)


class Controller(LeafSystem):
    """The drives of the step, applied as generalized forces on the plant's joints."""

    def __init__(self, plant, joints):
        super().__init__()
        self.plant = plant
        self.nq = plant.num_positions()
        self.nv = plant.num_velocities()
        self.q_idx = [j.position_start() for j in joints]
        self.v_idx = [j.velocity_start() for j in joints]
        self.drives = [[0.0, 0.0, 0.0, 0.0, 0.0]] * 12
        self.state = self.DeclareVectorInputPort("state", self.nq + self.nv)
        self.DeclareVectorOutputPort("tau", self.nv, self.calc)

    def calc(self, context, output):
        x = self.state.Eval(context)
        tau = np.zeros(self.nv)
        for i, (kp, kd, target, vel, mx) in enumerate(self.drives):
            q = x[self.q_idx[i]]
            qd = x[self.nq + self.v_idx[i]]
            tau[self.v_idx[i]] = drive_torque(kp, kd, target, vel, mx, q, qd)
        output.SetFromVector(tau)


class Push(LeafSystem):
    """The loop's push on the torso: a force at its centre of mass (world frame)."""

    def __init__(self, body, com):
        super().__init__()
        self.body = body
        self.com = np.array(com)
        self.force = np.zeros(3)
        self.DeclareAbstractOutputPort(
            "push", lambda: AbstractValue.Make([ExternallyAppliedSpatialForce()]), self.calc
        )

    def calc(self, context, output):
        f = ExternallyAppliedSpatialForce()
        f.body_index = self.body.index()
        f.p_BoBq_B = self.com
        f.F_Bq_W = SpatialForce(np.zeros(3), self.force)
        output.set_value([f])


class Robot:
    def __init__(self, spec):
        self.dt = spec["dt_s"]
        continuous = spec["plant"] == "continuous"
        builder = DiagramBuilder()
        config = MultibodyPlantConfig(
            time_step=0.0 if continuous else self.dt,
            contact_model="point",
            stiction_tolerance=spec.get("stiction_tolerance_m_per_s", 1e-4),
        )
        if not continuous:
            config.discrete_contact_approximation = "similar"  # Hunt-Crossley, as the law
        plant, _scene = AddMultibodyPlant(config, builder)
        self.plant = plant
        plant.mutable_gravity_field().set_gravity_vector(np.array(spec["gravity_m_per_s2"]))
        t = spec["torso"]
        self.torso = plant.AddRigidBody(t["name"], spatial_inertia(t["mass_kg"], t["com"], t["inertia"]))
        self.joints = []
        self.feet = []
        law = spec["law"]
        for leg in spec["legs"]:
            parent = self.torso
            for k, link in enumerate(leg["links"]):
                body = plant.AddRigidBody(link["name"], spatial_inertia(link["mass_kg"], link["com"], link["inertia"]))
                j = link["joint"]
                frame = plant.AddFrame(
                    FixedOffsetFrame(j["name"] + "_parent", parent.body_frame(), iso(j["xyz"], j["quat_wxyz"]))
                )
                joint = RevoluteJoint(j["name"], frame, body.body_frame(), np.array(j["axis"]), damping=0.0)
                if spec["joint_limits"] and not continuous:
                    joint.set_position_limits(np.array([j["lower"]]), np.array([j["upper"]]))
                self.joints.append(plant.AddJoint(joint))
                parent = body
            # The sole: a body welded to the foot (the foot frame of the trace),
            # with spheres whose bottoms are its corners.
            so = leg["sole"]
            sole = plant.AddRigidBody(so["name"], spatial_inertia(max(so["mass_kg"], 1e-9), so["com"], so["inertia"]))
            plant.WeldFrames(parent.body_frame(), sole.body_frame(), iso(so["xyz"], so["quat_wxyz"]))
            foot = sole
            r = 1e-3
            props = ProximityProperties()
            AddContactMaterial(
                dissipation=law["dissipation_s_per_m"],
                point_stiffness=law["stiffness_n_per_m"],
                friction=CoulombFriction(leg["friction"], leg["friction"] * law["kinetic_friction_ratio"]),
                properties=props,
            )
            for i, c in enumerate(so["corners"]):
                plant.RegisterCollisionGeometry(
                    foot, RigidTransform(np.array(c) + np.array([0.0, 0.0, r])), Sphere(r), f"{foot.name()}_c{i}", props
                )
            self.feet.append(foot)
        # The floor: as stiff as Drake allows beside the corners (the combination
        # k1 k2 / (k1 + k2) is then the corners' k, the dissipation theirs too).
        floor = ProximityProperties()
        AddContactMaterial(
            dissipation=law["dissipation_s_per_m"],
            point_stiffness=law["stiffness_n_per_m"] * 1e6,
            friction=CoulombFriction(spec["ground_friction"], spec["ground_friction"] * law["kinetic_friction_ratio"]),
            properties=floor,
        )
        plant.RegisterCollisionGeometry(plant.world_body(), RigidTransform(), HalfSpace(), "floor", floor)
        plant.Finalize()
        self.controller = builder.AddSystem(Controller(plant, self.joints))
        builder.Connect(plant.get_state_output_port(), self.controller.get_input_port(0))
        builder.Connect(self.controller.get_output_port(0), plant.get_applied_generalized_force_input_port())
        self.push = builder.AddSystem(Push(self.torso, t["com"]))
        builder.Connect(self.push.get_output_port(0), plant.get_applied_spatial_force_input_port())
        self.diagram = builder.Build()
        self.simulator = Simulator(self.diagram)
        if continuous:
            ApplySimulatorConfig(
                SimulatorConfig(
                    integration_scheme=spec.get("integrator", "runge_kutta3"),
                    accuracy=spec.get("accuracy", 1e-4),
                    max_step_size=self.dt,
                    use_error_control=True,
                ),
                self.simulator,
            )
        self.context = self.simulator.get_mutable_context()
        self.pc = plant.GetMyMutableContextFromRoot(self.context)
        self.fc = plant.GetMyContextFromRoot(self.context)
        s = spec["start"]
        plant.SetFreeBodyPose(self.pc, self.torso, iso(s["xyz"], s["quat_wxyz"]))
        for joint, q in zip(self.joints, s["q"]):
            joint.set_angle(self.pc, q)
        self.simulator.Initialize()
        self.n = 0
        self.mass = plant.CalcTotalMass(self.fc)

    def state(self):
        p = self.plant
        q = [j.get_angle(self.fc) for j in self.joints]
        qd = [j.get_angular_rate(self.fc) for j in self.joints]

        def pose(x):
            qt = x.rotation().ToQuaternion()
            return list(x.translation()) + [qt.w(), qt.x(), qt.y(), qt.z()]

        torso = p.EvalBodyPoseInWorld(self.fc, self.torso)
        feet = [p.EvalBodyPoseInWorld(self.fc, b) for b in self.feet]
        contacts = [[], []]
        results = p.get_contact_results_output_port().Eval(self.fc)
        foot_index = {b.index(): k for k, b in enumerate(self.feet)}
        for i in range(results.num_point_pair_contacts()):
            info = results.point_pair_contact_info(i)
            f = info.contact_force()  # on body B, world frame
            a, b = info.bodyA_index(), info.bodyB_index()
            if b in foot_index:
                k, sign = foot_index[b], 1.0
            elif a in foot_index:
                k, sign = foot_index[a], -1.0
            else:
                continue
            contacts[k].append(list(info.contact_point()) + list(sign * f))
        com = p.CalcCenterOfMassPositionInWorld(self.fc)
        return {
            "q": q,
            "qd": qd,
            "torso": pose(torso),
            "com": list(com),
            "feet": [pose(f) for f in feet],
            "contacts": contacts,
        }

    def step(self, drives, torso_force):
        self.controller.drives = drives
        self.push.force = np.array(torso_force)
        self.n += 1
        self.simulator.AdvanceTo(self.n * self.dt)


def main():
    robot = None
    out = sys.stdout
    for line in sys.stdin:
        if not line.strip():
            continue
        msg = json.loads(line)
        try:
            if "build" in msg:
                robot = Robot(msg["build"])
                reply = {"ok": True, "mass_kg": robot.mass, "state": robot.state()}
            elif "step" in msg:
                t0 = time.perf_counter()
                robot.step(msg["step"]["drives"], msg["step"]["torso_force"])
                state = robot.state()
                if not all(math.isfinite(v) for v in state["q"] + state["qd"] + state["torso"]):
                    reply = {"ok": False, "error": "non-finite state"}
                else:
                    reply = {"ok": True, "state": state, "wall_s": time.perf_counter() - t0}
            elif "check_law" in msg:
                # 10^4 random inputs of the drive law, for tests/drake.rs.
                reply = {"ok": True, "torques": [drive_torque(*x) for x in msg["check_law"]]}
            else:
                reply = {"ok": False, "error": f"unknown request {list(msg)}"}
        except Exception as e:  # reported to the Rust side, which names the engine
            reply = {"ok": False, "error": f"{type(e).__name__}: {e}"}
        out.write(json.dumps(reply) + "\n")
        out.flush()


if __name__ == "__main__":
    main()
