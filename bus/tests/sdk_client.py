"""A host program nobody here wrote, driving the virtual bus: ROBOTIS's
dynamixel_sdk (protocol 1.0) on the port given as argv[1]. Pings the twelve
IDs, writes the compliance slopes, sends a goal out of range, streams goal
positions with SYNC_WRITE and reads them back. Prints one line per check;
exits 1 at the first that fails."""

import sys

import dynamixel_sdk as sdk

port = sdk.PortHandler(sys.argv[1])
ph = sdk.PacketHandler(1.0)


def check(what, ok):
    print(("ok   " if ok else "FAIL ") + what, flush=True)
    if not ok:
        sys.exit(1)


check("open the port", port.openPort())
port.setBaudRate(57600)  # a pty ignores it; a real DX-117 bus runs at 57142 (baud register 34)

for dxl in range(1, 13):
    model, comm, err = ph.ping(port, dxl)
    check(f"ping {dxl}: model {model}, comm {comm}, error {err}", comm == sdk.COMM_SUCCESS and model == 117 and err == 0)

_, comm, _ = ph.ping(port, 13)
check(f"ping 13 (nobody): comm {comm}", comm == sdk.COMM_RX_TIMEOUT)

for dxl in range(1, 13):
    for address in (28, 29):  # CW / CCW compliance slope
        comm, err = ph.write1ByteTxRx(port, dxl, address, 4)
        check(f"slope 4 to {dxl} at {address}", comm == sdk.COMM_SUCCESS and err == 0)
    slope, comm, err = ph.read1ByteTxRx(port, dxl, 28)
    check(f"slope of {dxl} reads back {slope}", comm == sdk.COMM_SUCCESS and slope == 4)

comm, err = ph.write2ByteTxRx(port, 1, 30, 1024)
check(f"goal 1024 (out of range): error {err} has the range bit", comm == sdk.COMM_SUCCESS and err & sdk.ERRBIT_RANGE)
goal, comm, err = ph.read2ByteTxRx(port, 1, 30)
check(f"and changed nothing (goal {goal})", goal == 512)

for frame in range(3):
    sync = sdk.GroupSyncWrite(port, ph, 30, 2)
    for dxl in range(1, 13):
        goal = 400 + 10 * dxl + frame
        check(f"sync param {dxl}", sync.addParam(dxl, [sdk.DXL_LOBYTE(goal), sdk.DXL_HIBYTE(goal)]))
    check(f"sync write {frame}", sync.txPacket() == sdk.COMM_SUCCESS)
for dxl in range(1, 13):
    goal, comm, err = ph.read2ByteTxRx(port, dxl, 30)
    check(f"goal of {dxl} reads back {goal}", comm == sdk.COMM_SUCCESS and goal == 400 + 10 * dxl + 2)

port.closePort()
print("done", flush=True)
