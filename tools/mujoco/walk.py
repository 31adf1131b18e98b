#!/usr/bin/env python3
"""The biped walk in MuJoCo: the runner of `biped crosscheck`.

Usage: python3 walk.py input.json

Reads the input `biped crosscheck` writes (the MJCF generated from the robot,
the servo law's parameters, the command stream, the plan's per-step targets,
the pushes, the protocol) and steps MuJoCo exactly as `biped_sim::step`
steps rapier, writing `trace.csv` in the format of `sim/src/trace.rs`
(engine "mujoco"), which the same monitors then judge. Nothing here is a
parameter of the robot, the servo or the ground: they all come from the input.

Per step n (state at walk time t = t_begin + n dt):
  1. servo commands for [t, t + dt): DX-117 commands that have arrived
     (send time + latency <= t + dt/2), the set point advanced towards the goal
     at the moving speed, the drive aimed from the sensed (quantised) link
     position; or the ideal PD servo's target for t + dt;
  2. pushes on the torso's centre of mass (xfrc_applied);
  3. mj_step;
  4. measurement after the step: body poses (mj_kinematics on the new state),
     each sole's contacts of the step just taken (mj_contactForce, contact
     frame -> world), joint angles and speeds, the servos' readout;
  5. stop at a torso tilt beyond the stop tilt or a non-sole geom loaded by
     the ground (a fall), or at a blow-up.

The servo spring is solved as rapier's implicit, clamped position motor is:
with the drive's stiffness kp and target (both re-aimed every step, as
`Dx117::drive_motor` gives them), tau = kp (target - q_next) with
q_next = q + h qd_next, i.e. the spring on the present angle plus a damping
kp h on the new speed, which MuJoCo's implicitfast integrator solves
implicitly (a general actuator: gain kp on ctrl = target, bias -kp q - kp h qd).
Where the spring's torque at the present angle reaches the limit, the
actuator gives the limit (constant) for the step. Back-EMF and viscous gear
friction are the joint's `damping` (implicit), Coulomb gear friction its
`frictionloss`, the rotor inertia its `armature` (all in the MJCF).
"""

import json
import math
import os
import sys
import time

import mujoco
import numpy as np

FORMAT = 1


def rust_round(x):
    """Rust's f64::round: half away from zero (Python's round() is half to even)."""
    return math.copysign(math.floor(abs(x) + 0.5), x)


def signum(x):
    """Rust's f64::signum: +1 for +0.0, -1 for -0.0."""
    return math.copysign(1.0, x)


def fmt(x):
    return repr(float(x))


def cell(x):
    """A trace cell: a float in its shortest round-trip form, a 0/1 flag or a name, or contact points."""
    if isinstance(x, str):
        return x
    if isinstance(x, list):
        return ";".join(f"{fmt(p[0])} {fmt(p[1])} {fmt(p[2])}" for p, _ in x)
    return fmt(x)


EXPERIMENT_KEYS = ("solref", "solimp", "cone", "noslip_iterations", "impratio", "integrator", "drive", "substeps")


def apply_experiment(m, experiment):
    """Applies the controlled experiment's settings to the model; returns MuJoCo steps per physics step."""
    for key, value in experiment.items():
        if key not in EXPERIMENT_KEYS:
            sys.exit(f"mujoco_set: unknown key {key!r}, expected one of {', '.join(EXPERIMENT_KEYS)}")
    if "solref" in experiment:
        m.geom_solref[:] = experiment["solref"]
        m.pair_solref[:] = experiment["solref"]
    if "solimp" in experiment:
        m.geom_solimp[:] = experiment["solimp"]
        m.pair_solimp[:] = experiment["solimp"]
    if "cone" in experiment:
        m.opt.cone = {"pyramidal": mujoco.mjtCone.mjCONE_PYRAMIDAL, "elliptic": mujoco.mjtCone.mjCONE_ELLIPTIC}[
            experiment["cone"]
        ]
    if "noslip_iterations" in experiment:
        m.opt.noslip_iterations = int(experiment["noslip_iterations"])
    if "impratio" in experiment:
        m.opt.impratio = float(experiment["impratio"])
    if "integrator" in experiment:
        m.opt.integrator = {
            "euler": mujoco.mjtIntegrator.mjINT_EULER,
            "implicit": mujoco.mjtIntegrator.mjINT_IMPLICIT,
            "implicitfast": mujoco.mjtIntegrator.mjINT_IMPLICITFAST,
        }[experiment["integrator"]]
    if experiment.get("drive", "implicit") not in ("implicit", "explicit"):
        sys.exit("mujoco_set: drive is implicit or explicit")
    k = int(experiment.get("substeps", 1))
    if k < 1:
        sys.exit("mujoco_set: substeps >= 1")
    m.opt.timestep = m.opt.timestep / k
    return k


def main(path):
    folder = os.path.dirname(os.path.abspath(path))
    with open(path) as f:
        inp = json.load(f)
    if inp["format"] != FORMAT:
        sys.exit(f"{path}: input format {inp['format']}, this runner reads {FORMAT}")
    m = mujoco.MjModel.from_xml_path(os.path.join(folder, inp["mjcf_file"]))
    d = mujoco.MjData(m)
    names = inp["names"]
    dt = inp["dt_s"]
    if abs(m.opt.timestep - dt) > 1e-15:
        sys.exit(f"model timestep {m.opt.timestep} != dt {dt}")
    h = inp["drive_substep_s"]
    # Controlled experiments (`biped crosscheck --mujoco-set KEY=VALUE`); none by default.
    experiment = inp.get("mujoco_set", {})
    substeps = apply_experiment(m, experiment)
    implicit_drive = experiment.get("drive", "implicit") == "implicit"
    if not implicit_drive:
        h = 0.0
    meta = inp["meta"]
    t_begin = meta["t_begin_s"]
    t0 = inp["t0_s"]
    total = meta["settle_steps"] + meta["walk_steps"] + meta["hold_steps"]
    stop_tilt = inp["stop_tilt_rad"]
    max_speed, max_ang, max_dist = inp["limits"]
    unit = inp["position_unit_rad"]
    middle = inp["position_middle_units"]
    sign = inp["motor_sign"]

    def jid(name):
        return mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, name)

    def gid(name):
        return mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, name)

    def bid(name):
        return mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, name)

    motor_q = [m.jnt_qposadr[jid(j[0])] for j in names["joints"]]
    motor_v = [m.jnt_dofadr[jid(j[0])] for j in names["joints"]]
    play_q = [m.jnt_qposadr[jid(j[1])] if j[1] else -1 for j in names["joints"]]
    play_v = [m.jnt_dofadr[jid(j[1])] if j[1] else -1 for j in names["joints"]]
    act = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_ACTUATOR, j[2]) for j in names["joints"]]
    torso = bid(names["torso_body"])
    root_q = m.jnt_qposadr[m.body_jntadr[torso]]
    foot_geoms = [set(gid(g) for g in f[0]) for f in names["feet"]]
    foot_body = [bid(f[1]) for f in names["feet"]]
    fall_geoms = {gid(g): link for g, link in names["fall_geoms"]}
    ground = set(gid(g) for g in names["ground_geoms"])
    com_bodies = [bid(b) for b in names["com_bodies"]]
    com_mass = np.array([m.body_mass[b] for b in com_bodies])
    total_mass = float(com_mass.sum())
    for i, n in enumerate(act + motor_q + foot_body + com_bodies):
        if n < 0:
            sys.exit(f"a name of the input is not in the model (index {i})")

    # Start: torso pose and joint angles, at rest.
    d.qpos[root_q:root_q + 7] = inp["torso_qpos"]
    for i in range(12):
        d.qpos[motor_q[i]] = inp["q_start"][i]
    mujoco.mj_forward(m, d)

    servo = inp["servo"]
    ideal = servo["model"] == "ideal"
    targets_q = inp["targets_q"]
    targets_qd = inp["targets_qd"]
    forces = {n: f for n, f in inp["forces"]}
    if ideal:
        motors = servo["motors"]
    else:
        law = servo["joints"]
        latency = servo["latency_s"]
        commands = servo["commands"]
        goal = list(servo["goal0_units"])
        speed = [None] * 12
        setp = list(goal)
        next_cmd = 0

    # The state as Python floats, read once per step (numpy scalars are slow one by one).
    state = {}
    # Per joint: the largest |play| seen (rad), how far the backlash stops let it go.
    max_play = [0.0] * 12

    def read_state():
        qp = d.qpos.tolist()
        qv = d.qvel.tolist()
        state["qm"] = [qp[a] for a in motor_q]
        state["vm"] = [qv[a] for a in motor_v]
        state["ql"] = [qp[a] + (qp[b] if b >= 0 else 0.0) for a, b in zip(motor_q, play_q)]
        state["vl"] = [qv[a] + (qv[b] if b >= 0 else 0.0) for a, b in zip(motor_v, play_v)]
        for k, b in enumerate(play_q):
            if b >= 0 and abs(qp[b]) > max_play[k]:
                max_play[k] = abs(qp[b])

    def q_link(i):
        return state["ql"][i]

    def qd_link(i):
        return state["vl"][i]

    def units(i, q):
        return middle + sign[i] * q / unit

    def joint_rad(i, u):
        return sign[i] * (u - middle) * unit

    def sensed(i, u):
        step = law[i]["resolution_units"]
        if step <= 0.0:
            return u
        return rust_round((u - middle) / step) * step + middle

    def margin_slope(i, e):
        return law[i]["ccw"] if e >= 0.0 else law[i]["cw"]

    def drive(i, e):
        mg, s = margin_slope(i, e)
        a = abs(e)
        if a <= mg:
            return 0.0
        p, lim = law[i]["punch"], law[i]["limit"]
        return signum(e) * min(lim, p + (lim - p) * (a - mg) / s)

    gain = m.actuator_gainprm
    bias = m.actuator_biasprm

    def set_spring(i, kp, target, kv):
        a = act[i]
        gain[a, 0] = kp
        bias[a, 0] = 0.0
        bias[a, 1] = -kp
        bias[a, 2] = -kv
        d.ctrl[a] = target

    def set_constant(i, tau):
        a = act[i]
        gain[a, 0] = 0.0
        bias[a, 0] = tau
        bias[a, 1] = 0.0
        bias[a, 2] = 0.0
        d.ctrl[a] = 0.0

    def aim_dx117(i):
        """Dx117::drive_motor from the sensed link position, on the motor-side hinge."""
        ql = q_link(i)
        qm = state["qm"][i]
        present = units(i, ql)
        e = setp[i] - sensed(i, present)
        mg, s = margin_slope(i, e)
        lw = law[i]
        if abs(e) <= mg:
            set_constant(i, 0.0)
            return
        p, lim, tau_s = lw["punch"], lw["limit"], lw["stall_torque_nm"]
        max_t = lim * tau_s
        if max_t <= 0.0:
            set_constant(i, 0.0)
            return
        if lim - p > 1e-9:
            kpu = tau_s * (lim - p) / s
            off = e - signum(e) * (mg - p * s / (lim - p))
        else:
            kpu = 1e4 * unit
            off = signum(e) * 2.0 * max_t / kpu
        kp = kpu / unit
        # The drive's target as a link angle, moved onto the motor side's hinge.
        delta = joint_rad(i, present + off) - ql
        spring = kp * delta
        if abs(spring) >= max_t:
            set_constant(i, math.copysign(max_t, spring))
        else:
            set_spring(i, kp, qm + delta, kp * h)

    def aim_ideal(i, n):
        kp, kd, max_t = motors[i]
        qt, qdt = targets_q[n + 1][i], targets_qd[n + 1][i]
        q, qd = state["qm"][i], state["vm"][i]
        raw = kp * (qt - q) + kd * (qdt - qd)
        if abs(raw) >= max_t:
            set_constant(i, math.copysign(max_t, raw))
        else:
            # rapier's implicit motor (MotorModel::ForceBased, unit_multibody_joint.rs):
            # tau = kp (qt - q) + (kd + kp h) (qdt - v_next): the planned speed is fed
            # forward with the full implicit damping kd + kp h, not kd alone.
            set_spring(i, kp, qt + (kd + kp * h) * qdt / kp, kd + kp * h)

    # Statistics of the walk and hold (JointServoReport).
    peak = [0.0] * 12
    min_head = [math.inf] * 12
    n_sat = [0] * 12
    n_speed = [0] * 12
    counted = 0

    def readout(n):
        """What the servos give after the step: goal, set point, torque, saturated, speed limited, headroom."""
        out = []
        for i in range(12):
            if ideal:
                kp, kd, max_t = motors[i]
                qt, qdt = targets_q[n][i], targets_qd[n][i]
                raw = kp * (qt - q_link(i)) + kd * (qdt - qd_link(i))
                tau = min(max(raw, -max_t), max_t)
                out.append((qt, qt, tau, abs(raw) >= max_t, False, max_t - abs(tau)))
            else:
                lw = law[i]
                dr = drive(i, setp[i] - sensed(i, units(i, q_link(i))))
                omega_m = sign[i] * state["vm"][i]
                tau_m = lw["stall_torque_nm"] * dr - lw["back_emf_nm_s_per_rad"] * omega_m
                lim = lw["limit"]
                sat = lim > 0.0 and abs(dr) >= lim * (1.0 - 1e-9)
                spd = abs(omega_m) >= 0.9 * lim * lw["no_load_speed_rad_s"]
                direction = signum(dr) if dr != 0.0 else signum(tau_m)
                env = lw["stall_torque_nm"] * lim - lw["back_emf_nm_s_per_rad"] * direction * omega_m
                out.append((joint_rad(i, goal[i]), joint_rad(i, setp[i]), sign[i] * tau_m, sat, spd, env - abs(tau_m)))
        return out

    force = np.zeros(6)

    def pose(body):
        return d.xpos[body].tolist() + d.xquat[body].tolist()

    def cop(points):
        """Normal-force-weighted mean of the points, or empty cells below 1e-9 N (center_of_pressure)."""
        tot = 0.0
        for _, f in points:
            tot += f
        if tot <= 1e-9:
            return ["", "", ""]
        x = y = z = 0.0
        for p, f in points:
            x += p[0] * f
            y += p[1] * f
            z += p[2] * f
        return [x / tot, y / tot, z / tot]

    def measure(n, servo_out):
        mujoco.mj_kinematics(m, d)
        points = ([], [])  # per foot: (contact point, normal force)
        totals = [np.zeros(3), np.zeros(3)]  # per foot: total contact force (world)
        touching = ""
        ncon = d.ncon
        if ncon:
            con = d.contact
            g1s, g2s = con.geom1.tolist(), con.geom2.tolist()
            efc = con.efc_address.tolist()
            frames = con.frame
            poss = con.pos.tolist()
            for c in range(ncon):
                if efc[c] < 0:
                    continue
                g1, g2 = g1s[c], g2s[c]
                if g1 in ground:
                    other, s = g2, 1.0
                elif g2 in ground:
                    other, s = g1, -1.0
                else:
                    continue
                mujoco.mj_contactForce(m, d, c, force)
                fn = float(force[0])
                for k in (0, 1):
                    if other in foot_geoms[k]:
                        # The force on geom2 is +f along the contact frame; on geom1 its opposite.
                        points[k].append((poss[c], fn))
                        totals[k] += s * (frames[c].reshape(3, 3).T @ force[:3])
                if not touching and other in fall_geoms and fn > 0.0:
                    touching = fall_geoms[other]
        row = [t_begin + n * dt]
        row += pose(torso)
        com = (com_mass[:, None] * d.xipos[com_bodies]).sum(axis=0) / total_mass
        row += com.tolist()
        row += cop(points[0] + points[1])
        for k in (0, 1):
            pts, total_f = points[k], totals[k]
            row += pose(foot_body[k])
            fsum = 0.0
            for _, f in pts:
                fsum += f
            row.append(fsum)
            row.append(math.hypot(float(total_f[0]), float(total_f[1])))
            row += cop(pts)
            row.append(pts)
        ql, vl, tq = state["ql"], state["vl"], targets_q[n]
        for i in range(12):
            g, sp, tau, sat, _, _ = servo_out[i]
            row += [ql[i], vl[i], tq[i], g, sp, tau, "1" if sat else "0"]
        row.append(touching)
        return row

    def initial_readout():
        out = []
        for i in range(12):
            if ideal:
                out.append((targets_q[0][i], targets_q[0][i], 0.0, False, False, 0.0))
            else:
                out.append((joint_rad(i, goal[i]), joint_rad(i, setp[i]), 0.0, False, False, 0.0))
        return out

    read_state()
    rows = [measure(0, initial_readout())]
    failure = None
    xfrc = d.xfrc_applied
    step_s = 0.0
    clock = time.perf_counter()
    n = 0
    while n < total:
        t = t_begin + n * dt
        t_next = t_begin + (n + 1) * dt
        if ideal:
            for i in range(12):
                aim_ideal(i, n)
        else:
            while next_cmd < len(commands) and commands[next_cmd]["t_s"] + latency <= t + 0.5 * dt:
                c = commands[next_cmd]
                for i in range(12):
                    goal[i] = float(c["goal_units"][i])
                    speed[i] = c["moving_speed_rad_s"][i]
                next_cmd += 1
            for i in range(12):
                gap = goal[i] - setp[i]
                if speed[i] is None:
                    setp[i] = goal[i]
                else:
                    max_step = speed[i] * dt / unit
                    if abs(gap) <= max_step:
                        setp[i] = goal[i]
                    else:
                        setp[i] += signum(gap) * max_step
                aim_dx117(i)
        f = forces.get(n)
        xfrc[torso, 0:3] = f if f is not None else 0.0
        s0 = time.perf_counter()
        mujoco.mj_step(m, d, substeps)
        step_s += time.perf_counter() - s0
        n += 1
        read_state()
        if not (np.all(np.isfinite(d.qpos)) and np.all(np.isfinite(d.qvel))):
            failure = [t_next, f"MuJoCo state went non-finite at step {n}"]
            break
        if d.warning[mujoco.mjtWarning.mjWARN_BADQACC].number > 0:
            failure = [t_next, f"MuJoCo reported a bad acceleration (mjWARN_BADQACC) at step {n}"]
            break
        lin = float(np.linalg.norm(d.qvel[0:3]))
        ang = float(np.max(np.abs(d.qvel[3:])))
        dist = float(np.linalg.norm(d.qpos[root_q:root_q + 3]))
        if lin > max_speed or ang > max_ang or dist > max_dist:
            failure = [
                t_next,
                f"absurd state at step {n}: torso speed {lin:.3g} m/s, joint or body angular speed "
                f"{ang:.3g} rad/s, distance {dist:.3g} m (limits {max_speed}, {max_ang}, {max_dist})",
            ]
            break
        out = readout(n)
        if t_next > t0 + 0.5 * dt:
            counted += 1
            for i in range(12):
                _, _, tau, sat, spd, head = out[i]
                peak[i] = max(peak[i], abs(tau))
                min_head[i] = min(min_head[i], head)
                n_sat[i] += int(sat)
                n_speed[i] += int(spd)
        row = measure(n, out)
        rows.append(row)
        r = d.xmat[torso].reshape(3, 3)
        tilt = math.acos(max(-1.0, min(1.0, r[2, 2])))
        # A hair beyond the stop tilt: the judge computes the tilt from the
        # quaternion, which may differ in the last bits, and must see the fall.
        if tilt > stop_tilt + 1e-9 or row[-1] != "":
            break
    wall = time.perf_counter() - clock

    count = max(counted, 1)
    joints = meta["joint_names"]
    meta["servo_joints"] = [
        {
            "joint": joints[i],
            "peak_torque_nm": peak[i],
            "torque_limit_nm": motors[i][2] if ideal else law[i]["stall_torque_nm"] * law[i]["limit"],
            "min_envelope_headroom_nm": min_head[i] if math.isfinite(min_head[i]) else 0.0,
            "saturated_fraction": n_sat[i] / count,
            "speed_limited_fraction": n_speed[i] / count,
        }
        for i in range(12)
    ]
    meta["failure"] = failure
    meta["wall_time_s"] = wall
    cols = inp["columns"]
    with open(os.path.join(folder, inp["trace_file"]), "w", newline="") as f:
        f.write("# " + json.dumps(meta) + "\n")
        f.write(",".join(cols) + "\n")
        for row in rows:
            if len(row) != len(cols):
                sys.exit(f"internal error: a row of {len(row)} cells for {len(cols)} columns")
            f.write(",".join(cell(x) for x in row) + "\n")
    with open(os.path.join(folder, inp["timing_file"]), "w") as f:
        json.dump(
            {
                "mujoco_version": mujoco.__version__,
                "steps": n,
                "loop_wall_s": wall,
                "mj_step_wall_s": step_s,
                "max_play_rad": max_play,
            },
            f,
        )


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: walk.py input.json")
    main(sys.argv[1])
