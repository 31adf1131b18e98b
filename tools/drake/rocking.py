"""A rigid block rocking on its edges in Drake, for the ladder's rocking rung
(issue 21; `sim/tests/ladder_rocking.rs`, feature `drake`).

The block touches the floor at its four bottom corners by Drake's own
compliant point contact, which is the stated law's normal force exactly
(Hunt-Crossley, `f = k x (1 + d xdot)`; a small sphere at each corner, its
bottom the corner, as `engine.py` builds the soles; the floor stiffer by 1e6
so the pair's combined stiffness is the corners'), friction Drake's
regularised Coulomb. Reads one JSON object on stdin:

    {"half_m": [a, b, c], "mass_kg": m, "stiffness_n_per_m": k,
     "dissipation_s_per_m": d, "friction": mu, "start": {"xyz": [...],
     "quat_wxyz": [...]}, "seconds": T, "sample_s": h,
     "plant": "continuous" | "discrete", "dt_s": step, "accuracy": 1e-6}

and writes one JSON object: the block's tilt about y (rad) every `sample_s`.
"""

import json
import math
import sys

import numpy as np
from pydrake.geometry import AddContactMaterial, HalfSpace, ProximityProperties, Sphere
from pydrake.math import RigidTransform
from pydrake.multibody.plant import AddMultibodyPlant, CoulombFriction, MultibodyPlantConfig
from pydrake.multibody.tree import SpatialInertia, UnitInertia
from pydrake.common.eigen_geometry import Quaternion
from pydrake.systems.analysis import ApplySimulatorConfig, Simulator, SimulatorConfig
from pydrake.systems.framework import DiagramBuilder


def main():
    spec = json.loads(sys.stdin.read())
    continuous = spec["plant"] == "continuous"
    builder = DiagramBuilder()
    config = MultibodyPlantConfig(
        time_step=0.0 if continuous else spec["dt_s"], contact_model="point", stiction_tolerance=1e-4
    )
    if not continuous:
        config.discrete_contact_approximation = "similar"
        # SAP's near-rigid regime off (issue 21): the contact is the law's stiffness, not a
        # stiffness SAP picks from the step.
        config.sap_near_rigid_threshold = spec["sap_near_rigid_threshold"]
    plant, _ = AddMultibodyPlant(config, builder)
    a, b, c = spec["half_m"]
    m = spec["mass_kg"]
    unit = UnitInertia((b * b + c * c) / 3.0, (a * a + c * c) / 3.0, (a * a + b * b) / 3.0)
    block = plant.AddRigidBody("block", SpatialInertia(m, np.zeros(3), unit))
    mu = spec["friction"]
    props = ProximityProperties()
    AddContactMaterial(
        dissipation=spec["dissipation_s_per_m"],
        point_stiffness=spec["stiffness_n_per_m"],
        friction=CoulombFriction(mu, mu),
        properties=props,
    )
    r = 1e-3
    for i, (x, y) in enumerate([(a, b), (a, -b), (-a, b), (-a, -b)]):
        plant.RegisterCollisionGeometry(
            block, RigidTransform(np.array([x, y, -c + r])), Sphere(r), f"corner{i}", props
        )
    floor = ProximityProperties()
    AddContactMaterial(
        dissipation=spec["dissipation_s_per_m"],
        point_stiffness=spec["stiffness_n_per_m"] * 1e6,
        friction=CoulombFriction(mu, mu),
        properties=floor,
    )
    plant.RegisterCollisionGeometry(plant.world_body(), RigidTransform(), HalfSpace(), "floor", floor)
    plant.Finalize()
    diagram = builder.Build()
    simulator = Simulator(diagram)
    if continuous:
        ApplySimulatorConfig(
            SimulatorConfig(
                integration_scheme="runge_kutta3",
                accuracy=spec.get("accuracy", 1e-6),
                max_step_size=spec["dt_s"],
                use_error_control=True,
            ),
            simulator,
        )
    context = simulator.get_mutable_context()
    pc = plant.GetMyMutableContextFromRoot(context)
    s = spec["start"]
    w, qx, qy, qz = s["quat_wxyz"]
    plant.SetFreeBodyPose(pc, block, RigidTransform(Quaternion(w, qx, qy, qz), np.array(s["xyz"])))
    simulator.Initialize()
    h = spec["sample_s"]
    tilt = []
    for n in range(int(round(spec["seconds"] / h)) + 1):
        simulator.AdvanceTo(n * h)
        up = plant.EvalBodyPoseInWorld(pc, block).rotation().matrix()[:, 2]
        tilt.append(math.atan2(up[0], up[2]))
    json.dump({"tilt_rad": tilt}, sys.stdout)


if __name__ == "__main__":
    main()
