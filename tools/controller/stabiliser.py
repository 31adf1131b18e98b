#!/usr/bin/env python3
"""The built-in stabiliser (sim/src/control/stabiliser.rs) as an external
controller: an example of the lock-step protocol (docs/controller-protocol.md)
that gives the same report as `[controller] kind = "stabiliser"` with the
same gains (tests/cli_controller.rs checks it).

    biped simulate scenarios/thesis-walk.toml \
        --controller "python3 tools/controller/stabiliser.py --tilt-ankle -3 --tilt-hip 3"

Standard library only. One JSON object per line each way: the simulation
sends `hello` once, then a `period` message every command period, and waits
for this program's reply; `end` when the run is over. Whatever this program
prints to stderr shows in the simulation's output; stdout is the protocol's.

The arithmetic follows the Rust law operation by operation (same IEEE double
operations in the same order, libm's atan2), so the goals are the same integers.
"""

import argparse
import json
import math
import sys

HIP_ROLL, HIP_PITCH, ANKLE_PITCH, ANKLE_ROLL = 0, 2, 4, 5
MIN_FOOT_FORCE_N = 1.0
COP_REF_MARGIN_M = 0.01


def rust_round(x):
    """Rust's f64::round (C's round): half away from zero, exactly."""
    f = math.floor(x)
    diff = x - f  # exact for every double
    if diff > 0.5 or (diff == 0.5 and x > 0.0):
        return f + 1.0
    return f


def clamp(v, lo, hi):
    return max(lo, min(hi, v))


def sign(v):
    return 1.0 if v > 0.0 else (-1.0 if v < 0.0 else 0.0)


class Stabiliser:
    def __init__(self, gains):
        self.g = gains
        self.robot = None
        self.tilt = None
        self.last_t = None
        self.foot_rotation = [[0.0, 0.0], [0.0, 0.0]]
        self.last_correction = [0] * 12
        self.sag_rad = [0.0] * 12
        self.last_plan_goal = None

    def start(self, robot):
        self.robot = robot

    def command(self, msg):
        g, robot, s, plan = self.g, self.robot, msg["sensors"], msg["plan"]
        t = msg["t_s"]
        period_s = robot["period_s"] if self.last_t is None else t - self.last_t
        self.last_t = t

        # 1. Tilt estimate: complementary filter.
        fx, fy, fz = s["accel_m_per_s2"]
        wx, wy, _ = s["gyro_rad_per_s"]
        roll_acc = math.atan2(fy, fz)
        pitch_acc = math.atan2(-fx, math.sqrt(fy * fy + fz * fz))
        if self.tilt is None:
            tilt = [roll_acc, pitch_acc]
        else:
            tau = robot["tilt_filter_s"]
            a = tau / (tau + period_s)
            roll, pitch = self.tilt
            tilt = [a * (roll + wx * period_s) + (1.0 - a) * roll_acc,
                    a * (pitch + wy * period_s) + (1.0 - a) * pitch_acc]
        self.tilt = tilt

        # 2. Attitude feedback on the supporting legs.
        supporting = {"left": [True, False], "right": [False, True]}.get(plan["support"], [True, True])
        rate = [wx, wy]
        delta = [0.0] * 12
        axes = robot["joint_axes_in_ukks"]
        for leg in range(2):
            if not supporting[leg]:
                continue
            for axis, (ankle, hip) in enumerate([(ANKLE_ROLL, HIP_ROLL), (ANKLE_PITCH, HIP_PITCH)]):
                ia, ih = 6 * leg + ankle, 6 * leg + hip
                delta[ia] += (g["tilt_ankle"] * tilt[axis] + g["rate_ankle_s"] * rate[axis]) * sign(axes[ia][axis])
                delta[ih] += (g["tilt_hip"] * tilt[axis] + g["rate_hip_s"] * rate[axis]) * sign(axes[ih][axis])

        # 3. CoP damping on every loaded supporting foot.
        damping = g["cop_damping_nm_s_per_rad"] > 0.0 and robot["foot_sensor"] == "force-moment"
        for leg in range(2):
            foot = s["feet"][leg]
            r = self.foot_rotation[leg]
            rate_of = [-r[0] / g["cop_return_s"], -r[1] / g["cop_return_s"]]
            if damping and supporting[leg] and foot["force_n"] > MIN_FOOT_FORCE_N:
                sole = robot["sole_in_foot_m"][leg]

                def inside(v, lohi):
                    lo, hi = lohi
                    m = min(COP_REF_MARGIN_M, 0.25 * (hi - lo))
                    return clamp(v, lo + m, hi - m)

                x_ref = inside(plan["cog_in_foot_m"][leg][0], sole[0])
                y_ref = inside(plan["cog_in_foot_m"][leg][1], sole[1])
                m_ref = [y_ref * foot["force_n"], -x_ref * foot["force_n"]]
                m = [foot["moment_x_nm"], foot["moment_y_nm"]]
                for a in range(2):
                    rate_of[a] += (m[a] - m_ref[a]) / g["cop_damping_nm_s_per_rad"]
            for a in range(2):
                r[a] += period_s * rate_of[a]
            ir, ip = 6 * leg + ANKLE_ROLL, 6 * leg + ANKLE_PITCH
            delta[ir] += r[0] * sign(axes[ir][0])
            delta[ip] += r[1] * sign(axes[ip][1])

        # 4. Sag compensation: integral action on each servo's read-back.
        if self.last_plan_goal is not None:
            for i in range(12):
                err_units = float(self.last_plan_goal[i]) - float(s["servos"][i]["position"])
                err_rad = robot["motor_sign"][i] * err_units * robot["position_unit_rad"][i]
                self.sag_rad[i] = clamp(self.sag_rad[i] + period_s * g["sag_gain_per_s"] * err_rad,
                                        -g["max_correction_rad"], g["max_correction_rad"])
        self.last_plan_goal = list(plan["goal_position"])
        for i in range(12):
            delta[i] += self.sag_rad[i]

        # Bounded, in servo units; the moving speed is the plan's plus what
        # the correction's change since the last period needs.
        goal_position, moving_speed, correction = [0] * 12, [0] * 12, [0] * 12
        for i in range(12):
            d = clamp(delta[i], -g["max_correction_rad"], g["max_correction_rad"])
            goal = float(plan["goal_position"][i]) + robot["motor_sign"][i] * d / robot["position_unit_rad"][i]
            units_per_speed_unit = robot["speed_unit_rad_per_s"][i] / robot["position_unit_rad"][i]
            lo, hi = robot["goal_limits"][i]
            goal_position[i] = int(clamp(rust_round(goal), float(lo), float(hi)))
            correction[i] = goal_position[i] - plan["goal_position"][i]
            planned = plan["moving_speed"][i]
            changed = float(abs(correction[i] - self.last_correction[i]))
            if planned == 0:
                moving_speed[i] = 0
            else:
                extra = math.ceil(changed / period_s / units_per_speed_unit)
                moving_speed[i] = int(min(float(planned) + extra, 1023.0))
        self.last_correction = correction
        return {
            "period": msg["period"],
            "goal_position": goal_position,
            "moving_speed": moving_speed,
            "estimate": {"tilt_roll_rad": tilt[0], "tilt_pitch_rad": tilt[1]},
        }


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    # Defaults: the built-in stabiliser's (StabiliserGains::default).
    p.add_argument("--tilt-ankle", type=float, default=0.25)
    p.add_argument("--tilt-hip", type=float, default=0.0)
    p.add_argument("--rate-ankle-s", type=float, default=0.0)
    p.add_argument("--rate-hip-s", type=float, default=0.0)
    p.add_argument("--cop-damping-nm-s-per-rad", type=float, default=0.0)
    p.add_argument("--cop-return-s", type=float, default=0.2)
    p.add_argument("--max-correction-deg", type=float, default=10.0)
    p.add_argument("--sag-gain-per-s", type=float, default=0.0)
    a = p.parse_args()
    gains = {
        "tilt_ankle": a.tilt_ankle,
        "tilt_hip": a.tilt_hip,
        "rate_ankle_s": a.rate_ankle_s,
        "rate_hip_s": a.rate_hip_s,
        "cop_damping_nm_s_per_rad": a.cop_damping_nm_s_per_rad,
        "cop_return_s": a.cop_return_s,
        "max_correction_rad": math.radians(a.max_correction_deg),
        "sag_gain_per_s": a.sag_gain_per_s,
    }
    ctl = Stabiliser(gains)
    for line in sys.stdin:
        msg = json.loads(line)
        kind = msg.get("type")
        if kind == "hello":
            if msg["protocol"] != 2:
                sys.exit(f"stabiliser.py speaks protocol 2, the simulation {msg['protocol']}")
            ctl.start(msg["robot"])
        elif kind == "period":
            sys.stdout.write(json.dumps(ctl.command(msg)) + "\n")
            sys.stdout.flush()
        elif kind == "end":
            break


if __name__ == "__main__":
    main()
