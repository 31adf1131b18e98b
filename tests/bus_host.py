"""A host program for `biped bus`, written against ROBOTIS's dynamixel_sdk
(protocol 1.0) as an owner's would be: pings the twelve servos, reads their
compliance slopes, then streams a `biped plan --export-servo` file with
SYNC_WRITE (goal position and moving speed, 4 bytes from address 30), one
write per command period, reading servo 1's present position back after
each. Usage: bus_host.py PORT SERVO_CSV [TORQUE_LIMIT] (with TORQUE_LIMIT,
it writes that torque limit, 0..1023, to every servo before streaming).
Prints a summary line; exits 0 when
it sent its stream or the bus went away after at least one period (the
simulation ended: a fall stops it), 1 on any other failure."""

import csv
import sys
from collections import OrderedDict

import dynamixel_sdk as sdk

port_path, stream_path = sys.argv[1], sys.argv[2]
periods = OrderedDict()
with open(stream_path, newline="") as f:
    for row in csv.DictReader(f):
        periods.setdefault(int(row["t_ms"]), []).append(
            (int(row["servo_id"]), int(row["goal_position"]), int(row["moving_speed"]))
        )

port = sdk.PortHandler(port_path)
ph = sdk.PacketHandler(1.0)
if not port.openPort():
    print("FAIL cannot open", port_path)
    sys.exit(1)
ids = [i for i, _, _ in next(iter(periods.values()))]
for dxl in ids:
    model, comm, err = ph.ping(port, dxl)
    if comm != sdk.COMM_SUCCESS or model != 117:
        print(f"FAIL ping {dxl}: model {model}, comm {comm}, error {err}")
        sys.exit(1)
slopes = []
for dxl in ids:
    slope, comm, err = ph.read1ByteTxRx(port, dxl, 28)
    if comm != sdk.COMM_SUCCESS:
        print(f"FAIL reading the slope of {dxl}: comm {comm}")
        sys.exit(1)
    slopes.append(slope)

if len(sys.argv) > 3:
    limit = int(sys.argv[3])
    for dxl in ids:
        comm, err = ph.write2ByteTxRx(port, dxl, 34, limit)
        if comm != sdk.COMM_SUCCESS or err != 0:
            print(f"FAIL torque limit {limit} to {dxl}: comm {comm}, error {err}")
            sys.exit(1)

sent, reads = 0, []
try:
    for t_ms, servos in periods.items():
        sync = sdk.GroupSyncWrite(port, ph, 30, 4)
        for dxl, goal, speed in servos:
            sync.addParam(dxl, [sdk.DXL_LOBYTE(goal), sdk.DXL_HIBYTE(goal), sdk.DXL_LOBYTE(speed), sdk.DXL_HIBYTE(speed)])
        if sync.txPacket() != sdk.COMM_SUCCESS:
            break
        sent += 1
        position, comm, _ = ph.read2ByteTxRx(port, ids[0], 36)
        if comm != sdk.COMM_SUCCESS:
            break
        reads.append(position)
except Exception as e:  # the bus went away: the simulation ended
    print("bus closed:", type(e).__name__)
print(f"host: {len(ids)} servos, slopes {sorted(set(slopes))}, sent {sent} of {len(periods)} periods, read {len(reads)} positions")
sys.exit(0 if sent >= 1 else 1)
