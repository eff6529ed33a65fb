#!/usr/bin/env python3
"""Makes the seed corpora of tests/fuzz/corpus/<target>/ from a real run of the project's tools.

usage: tests/fuzz/make_corpus.py [BIN_DIR]    (default build/host/bin; needs quv-can-hub,
       quv-plant, quv-fc, quv-cmd and quv-sim built)

It flies 3 s of the helix host-in-the-loop over quv-can-hub (no kernel CAN needed): quv-plant
--lockstep, quv-fc --lockstep, then quv-cmd fly, info, a short setpoint stream and disarm, each
program writing its candump log; and runs quv-sim for a trajectory, a replay and its parameters.
The seeds are cut from those files, each corpus a few KB:
  candump            chunks of quv-fc's and quv-plant's logs, as written
  slcan              the same frames as SLCAN lines (t/T, with and without Z1 timestamps), an
                     adapter's open sequence and its answers
  dronecan_receive   the logged frames in the target's operation format (a raw frame, then the
                     time step to the next one)
  fc_node            what quv-fc received, in the target's operation format, with a lockstep
                     step after each navigation state, as quv-fc --lockstep runs
  dronecan_messages  the payloads of the logged transfers, one per type and a few of each
  dronecan_services  GetNodeInfo's request and response from the log; param.GetSet,
                     param.ExecuteOpcode and RestartNode payloads written here by hand (the
                     flight controller does not serve the first two)
  params_json        tools/params/*.json and `quv-sim params`
  csv                the head of quv-sim's trajectory.csv, of a replay's output, and setpoints
Only the standard library: any python3.
"""
import glob
import os
import shutil
import struct
import subprocess
import sys
import tempfile
import time

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
OUT = os.path.join(REPO, "tests", "fuzz", "corpus")

# Selector bytes of the round-trip targets (fuzz_dronecan_messages.cpp, fuzz_dronecan_services.cpp).
MESSAGE_SELECTOR = {1030: 0, 1034: 1, 341: 2, 16383: 3, 20652: 4, 20653: 5, 20651: 6, 20650: 7, 20654: 8}
NAV_TYPE = 20653


def run_tools(bins, work):
    sock = os.path.join(work, "bus.sock")
    procs = []

    def start(*args, **kw):
        p = subprocess.Popen(list(args), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, **kw)
        procs.append(p)
        return p

    can = "slcan:unix:" + sock
    try:
        start(f"{bins}/quv-can-hub", "--listen", sock)
        for _ in range(50):
            if os.path.exists(sock):
                break
            time.sleep(0.1)
        plant = start(f"{bins}/quv-plant", "--can", can, "--lockstep", "--start-on-arm", "--scenario", "helix",
                      "--duration", "3", "--out", os.path.join(work, "hil"), "--log", os.path.join(work, "plant.log"))
        start(f"{bins}/quv-fc", "--can", can, "--lockstep", "--status-every", "0", "--log",
              os.path.join(work, "fc.log"))
        time.sleep(0.5)
        cmd = [f"{bins}/quv-cmd", "--can", can, "--timeout", "30"]
        subprocess.run(cmd + ["fly", "--trajectory", "helix"], check=True, stdout=subprocess.DEVNULL)
        plant.wait(timeout=120)
        subprocess.run(cmd + ["info"], check=True, stdout=subprocess.DEVNULL)
        sp = os.path.join(work, "setpoints.csv")
        with open(sp, "w") as f:
            f.write("t,xi,eta,zeta,v_xi,v_eta,v_zeta\n")
            for k in range(5):
                f.write(f"{0.02 * k:.2f},0,8,{0.006 * k:.4f},0,0,0.3\n")
        subprocess.run(cmd + ["setpoints", "--csv", sp], check=True, stdout=subprocess.DEVNULL)
        subprocess.run(cmd + ["disarm"], check=False, stdout=subprocess.DEVNULL)
    finally:
        for p in reversed(procs):
            if p.poll() is None:
                p.terminate()
                try:
                    p.wait(timeout=5)
                except subprocess.TimeoutExpired:
                    p.kill()
    sim = os.path.join(work, "sim")
    subprocess.run([f"{bins}/quv-sim", "run", "--scenario", "depth", "--duration", "1", "--no-plots", "--out", sim],
                   check=True, stdout=subprocess.DEVNULL)
    inputs = os.path.join(work, "inputs.csv")
    with open(os.path.join(sim, "trajectory.csv")) as f, open(inputs, "w") as g:
        rows = [r.rstrip("\n").split(",") for r in f]
        col = {n: i for i, n in enumerate(rows[0])}
        for r in rows[:40]:
            g.write(",".join(r[col[n]] for n in ("t", "U1", "U2", "U3")) + "\n")
    subprocess.run([f"{bins}/quv-sim", "replay", "--inputs", inputs, "--x0", "0,8,0,0,0.3,0,0,0,0,0", "--dt", "0.01",
                    "--out", os.path.join(work, "replay")], check=True, stdout=subprocess.DEVNULL)
    with open(os.path.join(work, "params.json"), "w") as f:
        subprocess.run([f"{bins}/quv-sim", "params"], check=True, stdout=f)


def parse_log(path):
    """(time_us, can_id, data, line) of each line of a candump log (extended data frames)."""
    frames = []
    with open(path) as f:
        for line in f:
            line = line.rstrip("\n")
            stamp, _iface, frame = line.split(" ")[:3]
            sec, usec = stamp.strip("()").split(".")
            cid, data = frame.split("#")
            frames.append((int(sec) * 1000000 + int(usec), int(cid, 16), bytes.fromhex(data), line))
    return frames


def data_type(cid):
    return None if cid & 0x80 else (cid >> 8) & 0xFFFF


def service_type(cid):
    return (cid >> 16) & 0xFF if cid & 0x80 else None


def transfers(frames):
    """Reassembled payloads: (can_id, payload) of each complete transfer, in order."""
    open_ = {}
    out = []
    for _, cid, data, _ in frames:
        if not data:
            continue
        tail = data[-1]
        sot, eot = tail & 0x80, tail & 0x40
        key = cid & 0x00FFFFFF
        if sot and eot:
            out.append((cid, data[:-1]))
            continue
        if sot:
            open_[key] = bytearray(data[:-1])
        elif key in open_:
            open_[key] += data[:-1]
        if eot and key in open_:
            out.append((cid, bytes(open_.pop(key)[2:])))  # the transfer CRC first
    return out


def raw_frame_op(op, cid, data):
    # fuzz_fc_node / fuzz_dronecan_receive raw_frame(): op, u32 ID, flags 0 (extended data), length, 8 bytes
    return bytes([op]) + struct.pack("<I", cid) + bytes([0, len(data)]) + data.ljust(8, b"\0")


def write(target, name, blob):
    d = os.path.join(OUT, target)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), "wb") as f:
        f.write(blob)


def first_index(frames, pred):
    return next(i for i, fr in enumerate(frames) if pred(fr))


def make_seeds(work):
    fc = parse_log(os.path.join(work, "fc.log"))
    plant = parse_log(os.path.join(work, "plant.log"))
    arm_at = first_index(fc, lambda fr: data_type(fr[1]) == 20651)  # the trajectory command before the arm
    info_at = first_index(fc, lambda fr: service_type(fr[1]) == 1)

    chunks = {"fc_boot": fc[:40], "fc_arming": fc[max(arm_at - 10, 0):arm_at + 30], "plant": plant[:40],
              "fc_info": fc[info_at:info_at + 30]}
    for name, chunk in chunks.items():
        write("candump", name + ".log", ("\n".join(fr[3] for fr in chunk) + "\n").encode())

    # SLCAN: the adapter's side (frames it reports), the host's open sequence, an adapter's answers.
    for name, chunk in (("fc_arming", chunks["fc_arming"]), ("plant", chunks["plant"])):
        lines = [f"T{cid:08X}{len(data)}{data.hex().upper()}" for _, cid, data, _ in chunk]
        write("slcan", name + ".txt", ("\r".join(lines) + "\r").encode())
        stamped = [f"{line}{(t // 1000) % 60000:04X}" for line, (t, _, _, _) in zip(lines, chunk)]
        write("slcan", name + "_z1.txt", ("\r".join(stamped) + "\r").encode())
    write("slcan", "open_sequence.txt", b"C\rS8\rZ1\rO\rV\rN\rF\r")
    write("slcan", "adapter_answers.txt", b"\r\rz\rZ\rV1013\rNA1B2\rF00\r\a")

    # The receive path: frames with their time steps.
    for name, chunk in (("fc_boot", chunks["fc_boot"]), ("fc_arming", fc[arm_at:arm_at + 150]),
                        ("fc_info", chunks["fc_info"])):
        blob = b""
        for i, (t, cid, data, _) in enumerate(chunk):
            blob += raw_frame_op(0, cid, data)
            if i + 1 < len(chunk):
                step = chunk[i + 1][0] - t
                blob += bytes([4]) + struct.pack("<I", ((step << 4) | 1) & 0xFFFFFFFF)
        write("dronecan_receive", name + ".bin", blob)

    # The FC node: what it received (not what it sent), a lockstep step after each navigation state.
    received = [fr for fr in fc if (fr[1] & 0x7F) != 10]

    def fc_ops(chunk):
        blob = b""
        for _, cid, data, _ in chunk:
            blob += raw_frame_op(0, cid, data)
            if data_type(cid) == NAV_TYPE and data[-1] & 0x40:
                blob += bytes([10])  # fw::step_on_navigation
        return blob

    r_arm = first_index(received, lambda fr: data_type(fr[1]) == 20651)
    write("fc_node", "boot.bin", fc_ops(received[:120]))
    write("fc_node", "arming.bin", fc_ops(received[max(r_arm - 40, 0):r_arm + 160]))
    r_sp = [i for i, fr in enumerate(received) if data_type(fr[1]) == 20650]
    if r_sp:
        write("fc_node", "setpoints.bin", fc_ops(received[max(r_sp[0] - 20, 0):r_sp[-1] + 20]))

    # Round trips: a few payloads of each type.
    seen = {}
    for cid, payload in transfers(fc + plant):
        dt, st = data_type(cid), service_type(cid)
        if dt in MESSAGE_SELECTOR and seen.get(("m", dt), 0) < 3:
            seen[("m", dt)] = seen.get(("m", dt), 0) + 1
            write("dronecan_messages", f"type{dt}_{seen[('m', dt)]}.bin", bytes([MESSAGE_SELECTOR[dt]]) + payload)
        if st == 1 and seen.get(("s", cid & 0x8000), 0) < 1:
            seen[("s", cid & 0x8000)] = 1
            request = bool(cid & 0x8000)
            write("dronecan_services", "get_node_info_" + ("request" if request else "response") + ".bin",
                  bytes([0 if request else 1]) + payload)
    # By hand, near their DSDL layouts (services/*.hpp): RestartNode's magic number 0xACCE551B1E as
    # uint40 and an ok response; ExecuteOpcode's save request and an ok response; GetSet bytes with
    # a name "gain". Whether each decodes does not matter: the fuzzer starts from them.
    write("dronecan_services", "restart_request.bin", bytes([2]) + (0xACCE551B1E).to_bytes(5, "little"))
    write("dronecan_services", "restart_response.bin", bytes([3, 0x80]))
    write("dronecan_services", "execute_opcode_request.bin", bytes([4]) + bytes(7))
    write("dronecan_services", "execute_opcode_response.bin", bytes([5]) + bytes(6) + b"\x80")
    write("dronecan_services", "get_set_request.bin", bytes([6, 0x03, 0x00]) + b"gain")
    write("dronecan_services", "get_set_response.bin",
          bytes([7, 0x20]) + (42).to_bytes(8, "little") + bytes([0, 0, 0]) + b"gain")

    for p in glob.glob(os.path.join(REPO, "tools", "params", "*.json")):
        shutil.copy(p, os.path.join(OUT, "params_json", os.path.basename(p)))
    shutil.copy(os.path.join(work, "params.json"), os.path.join(OUT, "params_json", "quv_sim_params.json"))
    write("params_json", "plant_only.json", b'{"plant": {"m": 60.0, "W": 590.0}}\n')

    def head(path, n):
        with open(path, "rb") as f:
            return b"".join(f.readlines()[:n])

    write("csv", "trajectory.csv", head(os.path.join(work, "sim", "trajectory.csv"), 12))
    write("csv", "replay_inputs.csv", head(os.path.join(work, "inputs.csv"), 12))
    write("csv", "replay_output.csv", head(os.path.join(work, "replay", "trajectory.csv"), 12))
    write("csv", "setpoints_ascent.csv", head(os.path.join(REPO, "tests", "hil", "setpoints_ascent.csv"), 12))
    write("csv", "setpoints_stream.csv", head(os.path.join(work, "setpoints.csv"), 12))


def main():
    bins = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else os.path.join(REPO, "build", "host", "bin"))
    for t in ("candump", "slcan", "dronecan_receive", "fc_node", "dronecan_messages", "dronecan_services",
              "params_json", "csv"):
        shutil.rmtree(os.path.join(OUT, t), ignore_errors=True)
        os.makedirs(os.path.join(OUT, t))
    with tempfile.TemporaryDirectory(prefix="quv-corpus-") as work:
        run_tools(bins, work)
        make_seeds(work)
    for t in sorted(os.listdir(OUT)):
        files = os.listdir(os.path.join(OUT, t))
        size = sum(os.path.getsize(os.path.join(OUT, t, f)) for f in files)
        print(f"{t}: {len(files)} seeds, {size} bytes")


if __name__ == "__main__":
    main()
