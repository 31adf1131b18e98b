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

The drive law over a step is the clamped PD of sim/src/actuation.rs (`Drive`).
Continuous plant: evaluated on the state continuously, tau = clamp(kp (target -
q) + kd (velocity - qd), -max, max), built from Drake's PidController and
Saturation (C++, so no Python runs inside the integrator; the gains, constant
for the ideal servo, come with the build); `check_law` evaluates it at given
states for the test that it is the Rust law (sim/tests/drake.rs, 10^4 random
states). Discrete plant: Drake's PD-controlled joint actuators (effort limit
max), which SAP solves implicitly at the step's end, as rapier's motor and
MuJoCo's realisation of the same law are. The sole contact is Drake's compliant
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
    AddContactMaterial,
    ConstantVectorSource,
    MatrixGain,
    PidController,
    Saturation,
    AddMultibodyPlant,
    ApplySimulatorConfig,
    CoulombFriction,
    DiagramBuilder,
    ExternallyAppliedSpatialForce,
    FixedOffsetFrame,
    HalfSpace,
    MultibodyPlantConfig,
    PdControllerGains,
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


def iso(p, quat_wxyz):
    return RigidTransform(Quaternion(np.array(quat_wxyz) / np.linalg.norm(quat_wxyz)), np.array(p))


def spatial_inertia(mass, com, inertia):
    """SpatialInertia about the body origin from a mass, a COM and the inertia about the COM."""
    i = np.array(inertia)
    rot = RotationalInertia(i[0][0], i[1][1], i[2][2], i[0][1], i[0][2], i[1][2])
    return SpatialInertia.MakeFromCentralInertia(mass, np.array(com), rot)


def push_value(body, com, force):
    """The loop's push on the torso: a force at its centre of mass (world frame)."""
    f = ExternallyAppliedSpatialForce()
    f.body_index = body.index()
    f.p_BoBq_B = np.array(com)
    f.F_Bq_W = SpatialForce(np.zeros(3), np.array(force))
    return [f]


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
            # SAP's near-rigid regime: 0 (issue 21) keeps the law's stiffness at any step.
            config.sap_near_rigid_threshold = spec["sap_near_rigid_threshold"]
        plant, _scene = AddMultibodyPlant(config, builder)
        self.plant = plant
        plant.mutable_gravity_field().set_gravity_vector(np.array(spec["gravity_m_per_s2"]))
        t = spec["torso"]
        self.torso = plant.AddRigidBody(t["name"], spatial_inertia(t["mass_kg"], t["com"], t["inertia"]))
        # By role (thesis order, 6 per leg), whatever the chain's order.
        self.joints = [None] * (6 * len(spec["legs"]))
        self.feet = []
        law = spec["law"]
        for s_index, leg in enumerate(spec["legs"]):
            parent = self.torso
            # leg["links"] is in chain order (torso to foot), each with its role.
            for link in leg["links"]:
                body = plant.AddRigidBody(link["name"], spatial_inertia(link["mass_kg"], link["com"], link["inertia"]))
                j = link["joint"]
                frame = plant.AddFrame(
                    FixedOffsetFrame(j["name"] + "_parent", parent.body_frame(), iso(j["xyz"], j["quat_wxyz"]))
                )
                joint = RevoluteJoint(j["name"], frame, body.body_frame(), np.array(j["axis"]), damping=0.0)
                if spec["joint_limits"] and not continuous:
                    joint.set_position_limits(np.array([j["lower"]]), np.array([j["upper"]]))
                self.joints[6 * s_index + link["role"]] = plant.AddJoint(joint)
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
        # The drive law. Continuous plant: in Drake's own (C++) systems, so no
        # Python runs inside the integrator: PD on the joints' (q, qd) towards the
        # step's (target, velocity), saturated at +-max, mapped onto the joints'
        # velocities (the integrator's error control resolves it). Discrete plant:
        # Drake's PD-controlled joint actuators, which SAP solves implicitly at the
        # step's end (u = kp (target - q_next) + kd (velocity - v_next), clamped at
        # the effort limit; q_next = q + h v_next), the discretisation of rapier's
        # implicit motor and of MuJoCo's realisation of the same `Drive` (issue 21:
        # an explicit PD held over a discrete step was a different discretisation).
        gains = np.array(spec["gains"])  # 12 x [kp, kd, max]
        self.gains = gains
        self.clamp = None
        if not continuous:
            for joint, (kp, kd, mx) in zip(self.joints, gains):
                actuator = plant.AddJointActuator(joint.name() + "_pd", joint, effort_limit=mx)
                actuator.set_controller_gains(PdControllerGains(p=kp, d=kd))
        plant.Finalize()
        nq, nv = plant.num_positions(), plant.num_velocities()
        self.q_idx = [j.position_start() for j in self.joints]
        self.v_idx = [j.velocity_start() for j in self.joints]
        self.desired = builder.AddSystem(ConstantVectorSource(np.zeros(24)))
        if continuous:
            project = np.zeros((24, nq + nv))
            for i in range(12):
                project[i, self.q_idx[i]] = 1.0
                project[12 + i, nq + self.v_idx[i]] = 1.0
            pid = builder.AddSystem(PidController(project, gains[:, 0], np.zeros(12), gains[:, 1]))
            clamp = builder.AddSystem(Saturation(-gains[:, 2], gains[:, 2]))
            to_v = np.zeros((nv, 12))
            for i in range(12):
                to_v[self.v_idx[i], i] = 1.0
            spread = builder.AddSystem(MatrixGain(to_v))
            builder.Connect(plant.get_state_output_port(), pid.get_input_port_estimated_state())
            builder.Connect(self.desired.get_output_port(0), pid.get_input_port_desired_state())
            builder.Connect(pid.get_output_port_control(), clamp.get_input_port())
            builder.Connect(clamp.get_output_port(), spread.get_input_port())
            builder.Connect(spread.get_output_port(), plant.get_applied_generalized_force_input_port())
            self.clamp = clamp
        else:
            # Desired state in actuator order (= the joints' role order, as added):
            # 12 targets then 12 velocities; no feed-forward torque.
            instance = self.torso.model_instance()
            builder.Connect(self.desired.get_output_port(0), plant.get_desired_state_input_port(instance))
            zero = builder.AddSystem(ConstantVectorSource(np.zeros(12)))
            builder.Connect(zero.get_output_port(0), plant.get_actuation_input_port())
        self.torso_com = t["com"]
        # The push: a value fixed on the plant's (unconnected) spatial force port per step.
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
        self.dc = self.desired.GetMyMutableContextFromRoot(self.context)
        self.clampc = self.clamp.GetMyContextFromRoot(self.context) if self.clamp else None
        self.set_push([0.0, 0.0, 0.0])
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

    def set_push(self, force):
        port = self.plant.get_applied_spatial_force_input_port()
        port.FixValue(self.pc, push_value(self.torso, self.torso_com, force))

    def set_drives(self, drives):
        for i, (kp, kd, target, vel, mx) in enumerate(drives):
            g = self.gains[i]
            if abs(kp - g[0]) > 1e-9 * max(1.0, g[0]) or abs(kd - g[1]) > 1e-9 * max(1.0, g[1]) or abs(mx - g[2]) > 1e-9:
                raise ValueError(f"joint {i}: gains {kp, kd, mx} differ from the built {tuple(g)} (the ideal servo's are constant)")
        x = np.array([d[2] for d in drives] + [d[3] for d in drives])
        self.desired.get_mutable_source_value(self.dc).set_value(x)

    def applied(self, targets, velocities, q, qd):
        """The drive torques the diagram applies at joint state (q, qd) towards (targets, velocities)."""
        if self.clamp is None:
            raise ValueError("check_law: the discrete plant's PD is SAP's, solved inside the step; build the continuous plant")
        self.desired.get_mutable_source_value(self.dc).set_value(np.concatenate([targets, velocities]))
        for joint, a, w in zip(self.joints, q, qd):
            joint.set_angle(self.pc, a)
            joint.set_angular_rate(self.pc, w)
        return list(self.clamp.get_output_port().Eval(self.clampc))

    def step(self, drives, torso_force):
        self.set_drives(drives)
        self.set_push(torso_force)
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
                # The applied law at given states (tests/drake.rs: 10^4 random ones),
                # each [12 targets, 12 velocities, 12 q, 12 qd].
                reply = {"ok": True, "torques": [robot.applied(*np.array(x).reshape(4, 12)) for x in msg["check_law"]]}
            else:
                reply = {"ok": False, "error": f"unknown request {list(msg)}"}
        except Exception as e:  # reported to the Rust side, which names the engine
            reply = {"ok": False, "error": f"{type(e).__name__}: {e}"}
        out.write(json.dumps(reply) + "\n")
        out.flush()


if __name__ == "__main__":
    main()
