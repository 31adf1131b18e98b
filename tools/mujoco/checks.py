#!/usr/bin/env python3
"""Controlled experiments for the cross-check, MuJoCo side (tests/mujoco_physics.rs,
tests/mujoco_model.rs run them; each prints one JSON line).

  checks.py box       a 1 kg box, 100 x 100 x 50 mm, dropped from 20 mm onto the ground
                      (friction 0.8): its centre's height after 1 s (m)
  checks.py pendulum  a 0.5 kg box, 20 x 20 x 200 mm, on a y hinge 100 mm above its
                      centre, released at 5 deg: zero crossings over 6 s -> period (s)
  checks.py model FILE  an MJCF at the zero pose, torso at the origin: total mass (kg),
                      whole-robot COM (m), every hinge's axis and anchor, the sole bodies' positions

MuJoCo settings as the walk's: timestep 1 ms, implicitfast, elliptic cones,
solref/solimp defaults.
"""

import json
import sys

import mujoco
import numpy as np

OPTION = '<option timestep="0.001" integrator="implicitfast" cone="elliptic"/>'


def box():
    xml = f"""<mujoco>{OPTION}<worldbody>
      <geom name="ground" type="plane" size="0 0 1" friction="0.8 0.8 0"/>
      <body name="box" pos="0 0 0.045"><freejoint/>
        <geom type="box" size="0.05 0.05 0.025" mass="1" friction="0.8 0.8 0" condim="3"/></body>
    </worldbody></mujoco>"""
    m = mujoco.MjModel.from_xml_string(xml)
    d = mujoco.MjData(m)
    mujoco.mj_step(m, d, 1000)
    return {"rest_height_m": float(d.qpos[2]), "speed_m_per_s": float(np.linalg.norm(d.qvel[:3]))}


def pendulum():
    xml = f"""<mujoco>{OPTION}<option gravity="0 0 -9.81"/><worldbody>
      <body name="base" pos="0 0 1"><body name="link" pos="0 0 -0.1">
        <joint name="hinge" type="hinge" axis="0 1 0" pos="0 0 0.1"/>
        <geom type="box" size="0.01 0.01 0.1" mass="0.5" contype="0" conaffinity="0"/></body></body>
    </worldbody></mujoco>"""
    m = mujoco.MjModel.from_xml_string(xml)
    d = mujoco.MjData(m)
    d.qpos[0] = np.radians(5.0)
    samples = [(0.0, d.qpos[0])]
    for _ in range(6000):
        mujoco.mj_step(m, d)
        samples.append((d.time, float(d.qpos[0])))
    crossings = [
        t0 + (t1 - t0) * q0 / (q0 - q1)
        for (t0, q0), (t1, q1) in zip(samples, samples[1:])
        if q0 != 0.0 and np.sign(q0) != np.sign(q1)
    ]
    period = 2.0 * (crossings[-1] - crossings[0]) / (len(crossings) - 1)
    return {"period_s": period, "crossings": len(crossings)}


def model(path):
    m = mujoco.MjModel.from_xml_path(path)
    d = mujoco.MjData(m)
    d.qpos[:] = 0.0
    d.qpos[3] = 1.0
    mujoco.mj_forward(m, d)
    hinges = {}
    for j in range(m.njnt):
        if m.jnt_type[j] == mujoco.mjtJoint.mjJNT_HINGE:
            hinges[mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_JOINT, j)] = {
                "axis": d.xaxis[j].tolist(),
                "anchor_m": d.xanchor[j].tolist(),
            }
    bodies = {mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_BODY, b): d.xpos[b].tolist() for b in range(1, m.nbody)}
    return {
        "mass_kg": float(m.body_mass.sum()),
        "com_m": d.subtree_com[1].tolist(),
        "hinges": hinges,
        "body_positions_m": bodies,
    }


if __name__ == "__main__":
    what = sys.argv[1] if len(sys.argv) > 1 else ""
    if what == "box":
        print(json.dumps(box()))
    elif what == "pendulum":
        print(json.dumps(pendulum()))
    elif what == "model" and len(sys.argv) == 3:
        print(json.dumps(model(sys.argv[2])))
    else:
        sys.exit("usage: checks.py box | pendulum | model FILE")
