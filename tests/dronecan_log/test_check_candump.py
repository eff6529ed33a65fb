#!/usr/bin/env python3
"""Tests of tools/dronecan/check_candump.py (unittest, standard library only).

1. every golden vector of the DroneCAN facts file (sec. 1.6-sec. 1.7) as candump lines, decoded to
   the stated values;
2. a flipped bit in a multi-frame transfer gives a CRC error;
3. a broken toggle, a dropped middle frame, a repeated transfer ID, ... give the right counters;
4. the signature rule reproduces the standard signatures from their DSDL texts.

Run: python3 tests/dronecan_log/test_check_candump.py
"""

import importlib.util
import io
import math
import os
import re
import shutil
import struct
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
SCRIPT = os.path.join(REPO, 'tools', 'dronecan', 'check_candump.py')
DSDL_DIR = os.path.join(REPO, 'tools', 'dsdl')

_spec = importlib.util.spec_from_file_location('check_candump', SCRIPT)
cc = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(cc)

REGISTRY = cc.make_registry([DSDL_DIR])

# Signatures (facts sec. 1.2 and the spec trace of sec. 1.7).
SIG = {
    'uavcan.equipment.esc.RawCommand': 0x217F5C87D7EC951D,
    'uavcan.equipment.esc.RPMCommand': 0xCE0F9F621CF7E70B,
    'uavcan.equipment.esc.Status': 0xA9AF28AEA2FBB254,
    'uavcan.equipment.esc.StatusExtended': 0x02DC203C50960EDC,
    'uavcan.protocol.NodeStatus': 0x0F0868D0C1A7C6F1,
    'uavcan.equipment.actuator.ArrayCommand': 0xD8A7486238EC3AF3,
    'uavcan.protocol.dynamic_node_id.Allocation': 0x0B2A812620A11D40,
}
SEED = {
    'uavcan.equipment.esc.RawCommand': 0xE4B8,
    'uavcan.equipment.esc.RPMCommand': 0xF8B4,
    'uavcan.equipment.esc.Status': 0x1591,
    'uavcan.equipment.esc.StatusExtended': 0xE786,
    'uavcan.protocol.NodeStatus': 0xBE5F,
    'uavcan.equipment.actuator.ArrayCommand': 0x5E37,
}

# DSDL texts reconstructed from facts sec. 1.1 (with their constants and comments, which the
# rule must drop). Allocation is the standard dronecan/DSDL definition.
STANDARD_TEXTS = {
    'uavcan.equipment.esc.RawCommand': """
# Raw ESC command normalized into [-8192, 8191]
int14[<=20] cmd
""",
    'uavcan.equipment.esc.RPMCommand': "int18[<=20] rpm\n",
    'uavcan.equipment.esc.Status': """
uint32  error_count          # resets when the motor restarts
float16 voltage              # V
float16 current              # A (negative = regenerative braking)
float16 temperature          # Kelvin
int18   rpm                  # same sign convention as RPMCommand
uint7   power_rating_pct     # 0..127 %
uint5   esc_index            # index into RawCommand.cmd[]
""",
    'uavcan.equipment.esc.StatusExtended': """
uint7 input_pct
uint7 output_pct
int9 motor_temperature_degC
uint9 motor_angle
uint19 status_flags
uint5 esc_index
""",
    'uavcan.protocol.NodeStatus': """
uint16 MAX_BROADCASTING_PERIOD_MS = 1000
uint16 MIN_BROADCASTING_PERIOD_MS = 2
uint16 OFFLINE_TIMEOUT_MS = 3000
uint32 uptime_sec
uint2  health     # OK=0 WARNING=1 ERROR=2 CRITICAL=3
uint3  mode       # OPERATIONAL=0 INITIALIZATION=1 MAINTENANCE=2 SOFTWARE_UPDATE=3 OFFLINE=7
uint3  sub_mode   # keep 0
uint16 vendor_specific_status_code
""",
    'uavcan.protocol.dynamic_node_id.Allocation': """
uint16 MAX_REQUEST_PERIOD_MS = 1000
uint16 MIN_REQUEST_PERIOD_MS = 600
uint8 MAX_LENGTH_OF_UNIQUE_ID_IN_REQUEST = 6
uint7 ANY_NODE_ID = 0
uint7 node_id
bool first_part_of_unique_id
uint8[<=16] unique_id
""",
}


# ----------------------------------------------------------------------------- test's own encoder
# Written from facts sec. 1.6 separately from the decoder under test; checked against the golden
# vectors in TestOwnEncoder before it is used to build other test logs.

def crc16_bitwise(data, crc=0xFFFF):
    for b in bytearray(data):
        crc ^= b << 8
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1021) & 0xFFFF if crc & 0x8000 else (crc << 1) & 0xFFFF
    return crc


def pack(fields):
    """fields: [(bits, value)] -> payload bytes (LE chunks, each MSB-first; zero pad)."""
    bits = []
    for n, v in fields:
        v &= (1 << n) - 1
        k = 0
        while 8 * k < n:
            w = min(8, n - 8 * k)
            chunk = (v >> (8 * k)) & ((1 << w) - 1)
            bits.extend((chunk >> i) & 1 for i in range(w - 1, -1, -1))
            k += 1
    while len(bits) % 8:
        bits.append(0)
    return bytes(int(''.join(str(b) for b in bits[i:i + 8]), 2) for i in range(0, len(bits), 8))


def f16(x):
    return struct.unpack('<H', struct.pack('<e', x))[0]


def f32(x):
    return struct.unpack('<I', struct.pack('<f', x))[0]


def to_frames(payload, tid, signature=None):
    payload = bytes(payload)
    if len(payload) <= 7:
        return [payload + bytes([0xC0 | tid])]
    sig = bytes((signature >> (8 * i)) & 0xFF for i in range(8))
    crc = crc16_bitwise(sig + payload)
    data = bytes([crc & 0xFF, crc >> 8]) + payload
    out, toggle = [], 0
    for i in range(0, len(data), 7):
        tail = tid | (toggle << 5) | (0x80 if i == 0 else 0) | (0x40 if i + 7 >= len(data) else 0)
        out.append(data[i:i + 7] + bytes([tail]))
        toggle ^= 1
    return out


def msg_id(prio, dtid, src):
    return (prio << 24) | (dtid << 8) | src


def line(ts, can_id, data, iface='can0'):
    if isinstance(data, str):
        data = bytes.fromhex(data)
    return '(%.6f) %s %08X#%s' % (ts, iface, can_id, bytes(data).hex().upper())


def lines_for(ts, can_id, frames, dt=0.0001, iface='can0'):
    return [line(ts + i * dt, can_id, f, iface) for i, f in enumerate(frames)]


def check(lines, **kw):
    require = [REGISTRY.lookup(n) for n in kw.pop('require', [])]
    opts = cc.Options(require=require, **kw)
    text = '\n'.join(lines) + '\n' if isinstance(lines, list) else lines
    return cc.LogChecker(REGISTRY, opts, 'test').feed_text(text)


def errors(chk):
    return dict((k, v) for k, v in chk.errors.items() if v)


def notes(chk):
    return dict((k, v) for k, v in chk.notes.items() if v)


# Golden frames (facts sec. 1.7).
RAW_ID = 0x00040601
RPM_ID = 0x00040701
NS_ID = 0x10015501
ESC_ID = 0x10040A14
ALLOC_ID = 0x1E000101
GOLD_RAW = [
    ('00 03 A0 31 8F 3F DF C0', [0, 1000, -1000, 8191], 0),
    ('FF 7F FD FF F7 FF DF C5', [8191] * 4, 5),
    ('01 00 08 00 30 01 00 C1', [1, 2, 3, 4], 1),
    ('00 80 00 00 00 00 00 C1', [-8192, 0, 0, 0], 1),
]
GOLD_RPM = ['E4 F7 E8 03 34 01 C2 82', '4F AC 00 00 62']
GOLD_NS = [
    ('01 00 00 00 00 00 00 C3', dict(uptime_sec=1, health=0, mode=0, sub_mode=0,
                                     vendor_specific_status_code=0)),
    ('78 56 34 12 48 CD AB C3', dict(uptime_sec=0x12345678, health=1, mode=1, sub_mode=0,
                                     vendor_specific_status_code=0xABCD)),
]
GOLD_ESC = ['59 1F 00 00 00 00 00 87', '4C 00 41 B0 5C B0 04 27', '05 08 47']
GOLD_ESC_PAYLOAD = '00 00 00 00 00 4C 00 41 B0 5C B0 04 05 08'
GOLD_ESC_VALUES = dict(error_count=0, voltage=16.0, current=2.5, temperature=300.0, rpm=1200,
                       power_rating_pct=10, esc_index=2)
GOLD_ALLOC = ['5C EF 00 44 C0 8B 63 81', '5E 05 F4 BC 83 3B 3A 21', '88 41']
GOLD_ALLOC_PAYLOAD = '00 44 C0 8B 63 5E 05 F4 BC 83 3B 3A 88'


def hexb(s):
    return bytes.fromhex(s)


class Capture(object):
    """Collects the values the checker decodes (wraps decode_struct)."""

    def __enter__(self):
        self.seen = []
        self._orig = cc.decode_struct

        def spy(s, payload):
            values, problems = self._orig(s, payload)
            self.seen.append(values)
            return values, problems
        cc.decode_struct = spy
        return self

    def __exit__(self, *exc):
        cc.decode_struct = self._orig


# ============================================================================= tests

class TestCrc(unittest.TestCase):
    def test_crc16_check_values(self):
        self.assertEqual(cc.crc16_ccitt_false(b'123456789'), 0x29B1)
        self.assertEqual(cc.crc16_ccitt_false(b'123'), 0x5BCE)

    def test_crc64_we_check_value(self):
        self.assertEqual(cc.crc64_we(b'123456789'), 0x62EC59E3F1A4F00A)

    def test_seeds(self):
        for name, seed in SEED.items():
            self.assertEqual(cc.crc_seed(SIG[name]), seed, name)

    def test_golden_transfer_crcs(self):
        self.assertEqual(cc.transfer_crc(SIG['uavcan.equipment.esc.RPMCommand'],
                                         hexb('E8 03 34 01 C2 4F AC 00 00')), 0xF7E4)
        self.assertEqual(cc.transfer_crc(SIG['uavcan.equipment.esc.Status'],
                                         hexb(GOLD_ESC_PAYLOAD)), 0x1F59)
        self.assertEqual(cc.transfer_crc(SIG['uavcan.protocol.dynamic_node_id.Allocation'],
                                         hexb(GOLD_ALLOC_PAYLOAD)), 0xEF5C)


class TestSignatureRule(unittest.TestCase):
    def test_standard_signatures_from_dsdl_texts(self):
        for name, text in STANDARD_TEXTS.items():
            sig = cc.dsdl_signature(name, cc.parse_dsdl(text))
            self.assertEqual(sig, SIG[name], '%s: 0x%016X' % (name, sig))

    def test_normalised_texts(self):
        self.assertEqual(
            cc.normalized_definition('uavcan.equipment.esc.RawCommand',
                                     cc.parse_dsdl(STANDARD_TEXTS['uavcan.equipment.esc.RawCommand'])),
            'uavcan.equipment.esc.RawCommand\nsaturated int14[<=20] cmd')
        self.assertEqual(
            cc.normalized_definition('uavcan.protocol.NodeStatus',
                                     cc.parse_dsdl(STANDARD_TEXTS['uavcan.protocol.NodeStatus'])),
            'uavcan.protocol.NodeStatus\nsaturated uint32 uptime_sec\nsaturated uint2 health\n'
            'saturated uint3 mode\nsaturated uint3 sub_mode\nsaturated uint16 vendor_specific_status_code')

    def test_crc64_of_normalised_strings(self):
        # The hash alone, on hand-written normalised texts.
        self.assertEqual(cc.crc64_we(b'uavcan.equipment.esc.RawCommand\nsaturated int14[<=20] cmd'),
                         0x217F5C87D7EC951D)
        self.assertEqual(cc.crc64_we(
            b'uavcan.protocol.NodeStatus\nsaturated uint32 uptime_sec\nsaturated uint2 health\n'
            b'saturated uint3 mode\nsaturated uint3 sub_mode\nsaturated uint16 vendor_specific_status_code'),
            0x0F0868D0C1A7C6F1)

    def test_other_normalisation_rules(self):
        text = """
uint8 K = 3   # constant
truncated uint7 a
void1
float32[3] v
bool[<5] flags
"""
        self.assertEqual(cc.normalized_definition('ns.T', cc.parse_dsdl(text)),
                         'ns.T\ntruncated uint7 a\nvoid1\nsaturated float32[3] v\n'
                         'saturated bool[<=4] flags')
        svc = cc.parse_dsdl('uint8 a\n---\n@union\nuint16 b\nuint32 c\n')
        self.assertEqual(cc.normalized_definition('ns.S', svc),
                         'ns.S\nsaturated uint8 a\n---\n@union\nsaturated uint16 b\nsaturated uint32 c')

    def test_builtin_constants_are_the_facts(self):
        for name, sig in SIG.items():
            t = REGISTRY.lookup(name)
            self.assertIsNotNone(t, name)
            self.assertEqual(t.signature, sig, name)
            if t.sections is not None:
                self.assertEqual(cc.dsdl_signature(name, t.sections), sig, name)

    def test_quv_types_loaded(self):
        for dtid, name, nbytes in ((20650, 'quv.TrajectorySetpoint', 44),
                                   (20651, 'quv.TrajectoryCommand', 13),
                                   (20652, 'quv.ArmCommand', 2),
                                   (20653, 'quv.NavigationState', 48),
                                   (20654, 'quv.CompactNavigationState', 26)):
            t = REGISTRY.message(dtid)
            self.assertIsNotNone(t, name)
            self.assertEqual(t.full_name, name)
            self.assertEqual((t.max_bits() + 7) // 8, nbytes, name)

    def test_quv_signatures_match_dsdl_readme(self):
        readme = os.path.join(DSDL_DIR, 'README.md')
        if not os.path.isfile(readme):
            self.skipTest('no tools/dsdl/README.md')
        with open(readme) as f:
            rows = re.findall(r'\|\s*(\d+)\s*\|\s*`([\w.]+)`.*?`(0x[0-9A-Fa-f]{16})`', f.read())
        if not rows:
            self.skipTest('no signature table in tools/dsdl/README.md')
        for dtid, name, sig in rows:
            t = REGISTRY.message(int(dtid))
            self.assertIsNotNone(t, name)
            self.assertEqual(t.full_name, name)
            self.assertEqual(t.signature, int(sig, 16), name)

    def test_dsdl_dir_is_a_namespace_dir_too(self):
        reg = cc.make_registry([os.path.join(DSDL_DIR, 'quv')])
        self.assertEqual(reg.message(20653).full_name, 'quv.NavigationState')

    def test_nested_types_are_rejected(self):
        with self.assertRaises(cc.DsdlError):
            cc.parse_dsdl('uavcan.equipment.actuator.Command[<=15] commands\n')


class TestOwnEncoder(unittest.TestCase):
    """The test's encoder reproduces the golden vectors, so the logs it builds are right."""

    def test_rawcommand(self):
        for hexdata, cmd, tid in GOLD_RAW:
            payload = pack([(14, c) for c in cmd])
            self.assertEqual(to_frames(payload, tid), [hexb(hexdata)])

    def test_nodestatus(self):
        for hexdata, v in GOLD_NS:
            payload = pack([(32, v['uptime_sec']), (2, v['health']), (3, v['mode']),
                            (3, v['sub_mode']), (16, v['vendor_specific_status_code'])])
            self.assertEqual(to_frames(payload, 3), [hexb(hexdata)])

    def test_esc_status_and_rpm(self):
        payload = pack([(32, 0), (16, f16(16.0)), (16, f16(2.5)), (16, f16(300.0)), (18, 1200),
                        (7, 10), (5, 2)])
        self.assertEqual(payload, hexb(GOLD_ESC_PAYLOAD))
        self.assertEqual(to_frames(payload, 7, SIG['uavcan.equipment.esc.Status']),
                         [hexb(h) for h in GOLD_ESC])
        payload = pack([(18, r) for r in (1000, 2000, -1500, 0)])
        self.assertEqual(to_frames(payload, 2, SIG['uavcan.equipment.esc.RPMCommand']),
                         [hexb(h) for h in GOLD_RPM])

    def test_allocation(self):
        self.assertEqual(to_frames(hexb(GOLD_ALLOC_PAYLOAD), 1,
                                   SIG['uavcan.protocol.dynamic_node_id.Allocation']),
                         [hexb(h) for h in GOLD_ALLOC])


class TestGoldenVectors(unittest.TestCase):
    def test_can_id_fields(self):
        for can_id, prio, dtid, src in ((0x00040601, 0, 1030, 1), (0x0704060A, 7, 1030, 10),
                                        (0x1F015501, 31, 341, 1), (0x10015501, 16, 341, 1),
                                        (0x10040A14, 16, 1034, 20), (0x1E000101, 30, 1, 1)):
            c = cc.CanId(can_id)
            self.assertEqual((c.priority, c.dtid, c.src, c.service, c.anonymous),
                             (prio, dtid, src, False, False), hex(can_id))
        self.assertEqual(msg_id(7, 1030, 10), 0x0704060A)
        s = cc.CanId((3 << 24) | (1 << 16) | (1 << 15) | (10 << 8) | (1 << 7) | 1)
        self.assertEqual((s.service, s.priority, s.dtid, s.request, s.dst, s.src),
                         (True, 3, 1, True, 10, 1))
        a = cc.CanId((2 << 24) | (0x1234 << 10) | (1 << 8))
        self.assertEqual((a.anonymous, a.discriminator, a.dtid, a.src), (True, 0x1234, 1, 0))

    def test_tail_byte(self):
        self.assertEqual(cc.parse_tail(0xC0), (True, True, 0, 0))
        self.assertEqual(cc.parse_tail(0x87), (True, False, 0, 7))
        self.assertEqual(cc.parse_tail(0x27), (False, False, 1, 7))
        self.assertEqual(cc.parse_tail(0x47), (False, True, 0, 7))

    def test_rawcommand_vectors(self):
        for i, (hexdata, cmd, tid) in enumerate(GOLD_RAW):
            with Capture() as cap:
                chk = check([line(1.0 + i, RAW_ID, hexdata)])
            self.assertEqual(errors(chk), {})
            self.assertEqual(cap.seen, [{'cmd': cmd}])
            self.assertEqual(chk.decoded('uavcan.equipment.esc.RawCommand').count, 1)
        # The same with ArduPilot's prio 7, node 10.
        with Capture() as cap:
            chk = check([line(1.0, 0x0704060A, GOLD_RAW[0][0])])
        self.assertEqual(errors(chk), {})
        self.assertEqual(cap.seen, [{'cmd': [0, 1000, -1000, 8191]}])
        self.assertIn('10', chk.decoded('uavcan.equipment.esc.RawCommand').per_src)

    def test_rawcommand_bit_derivation(self):
        # sec. 1.6: [0, 1000, -1000, 8191] -> 00 03 A0 31 8F 3F DF
        t = REGISTRY.lookup('uavcan.equipment.esc.RawCommand')
        values, problems = cc.decode_struct(t.struct_for(), hexb('00 03 A0 31 8F 3F DF'))
        self.assertEqual((list(values['cmd']), problems), ([0, 1000, -1000, 8191], []))
        # uint32 0x12345678 is plain little-endian.
        r = cc.BitReader(hexb('78 56 34 12'))
        self.assertEqual(cc.read_scalar(r, cc.ScalarType('uint', 32)), 0x12345678)

    def test_rpmcommand_two_frames(self):
        with Capture() as cap:
            chk = check(lines_for(1.0, RPM_ID, [hexb(h) for h in GOLD_RPM]))
        self.assertEqual(errors(chk), {})
        self.assertEqual(chk.decoded('uavcan.equipment.esc.RPMCommand').count, 1)
        self.assertEqual(cap.seen, [{'rpm': [1000, 2000, -1500, 0]}])

    def test_nodestatus_vectors(self):
        for i, (hexdata, v) in enumerate(GOLD_NS):
            with Capture() as cap:
                chk = check([line(1.0 + i, NS_ID, hexdata)])
            self.assertEqual(errors(chk), {})
            self.assertEqual(cap.seen, [v])
        chk = check([line(1.0, 0x1F015501, GOLD_NS[0][0])])
        s = chk.decoded('uavcan.protocol.NodeStatus')
        self.assertEqual((s.count, sorted(s.priorities)), (1, [31]))

    def test_esc_status_three_frames(self):
        with Capture() as cap:
            chk = check(lines_for(1.0, ESC_ID, [hexb(h) for h in GOLD_ESC]))
        self.assertEqual(errors(chk), {})
        self.assertEqual(len(cap.seen), 1)
        self.assertEqual(dict(cap.seen[0]), GOLD_ESC_VALUES)
        s = chk.decoded('uavcan.equipment.esc.Status')
        self.assertEqual((s.count, list(s.per_src), sorted(s.priorities)), (1, ['20'], [16]))
        self.assertIn('esc_index=2', s.example)

    def test_spec_trace_allocation(self):
        with Capture() as cap:
            chk = check(lines_for(2.684, ALLOC_ID, [hexb(h) for h in GOLD_ALLOC]))
        self.assertEqual(errors(chk), {})
        self.assertEqual(chk.decoded('uavcan.protocol.dynamic_node_id.Allocation').count, 1)
        self.assertEqual(cap.seen[0]['unique_id'], list(hexb(GOLD_ALLOC_PAYLOAD)[1:]))
        self.assertEqual((cap.seen[0]['node_id'], cap.seen[0]['first_part_of_unique_id']), (0, False))

    def test_all_vectors_in_one_log(self):
        log = []
        t = 1.0
        for i, (hexdata, _, _) in enumerate(GOLD_RAW):
            log.append(line(t, RAW_ID, hexdata))
            t += 2.5                                    # past the TID timeout: no TID notes
        for hexdata, _ in GOLD_NS:
            log.append(line(t, NS_ID, hexdata))
            t += 2.5
        log += lines_for(t, RPM_ID, [hexb(h) for h in GOLD_RPM])
        log += lines_for(t + 0.001, ESC_ID, [hexb(h) for h in GOLD_ESC])
        log += lines_for(t + 0.002, ALLOC_ID, [hexb(h) for h in GOLD_ALLOC])
        chk = check(log)
        self.assertEqual(errors(chk), {})
        self.assertEqual(chk.transfers, 9)
        self.assertEqual(notes(chk), {})


class TestTransportErrors(unittest.TestCase):
    ESC = [hexb(h) for h in GOLD_ESC]

    def esc_log(self, frames, t=1.0):
        return lines_for(t, ESC_ID, frames)

    def test_bit_flip_gives_crc_error(self):
        for frame in range(3):
            for byte in range(len(self.ESC[frame]) - 1):          # payload bytes, not the tail
                for bit in (0, 7):
                    frames = [bytearray(f) for f in self.ESC]
                    frames[frame][byte] ^= 1 << bit
                    chk = check(self.esc_log(frames))
                    self.assertEqual(errors(chk), {'crc': 1}, (frame, byte, bit))
                    self.assertIsNone(chk.decoded('uavcan.equipment.esc.Status'))

    def test_bit_flip_in_rpm_and_allocation(self):
        f = [bytearray(hexb(h)) for h in GOLD_RPM]
        f[1][2] ^= 0x10
        self.assertEqual(errors(check(lines_for(1.0, RPM_ID, f))), {'crc': 1})
        f = [bytearray(hexb(h)) for h in GOLD_ALLOC]
        f[2][0] ^= 0x01
        self.assertEqual(errors(check(lines_for(1.0, ALLOC_ID, f))), {'crc': 1})

    def test_broken_toggle(self):
        for i in (1, 2):
            frames = [bytearray(f) for f in self.ESC]
            frames[i][-1] ^= 0x20
            self.assertEqual(errors(check(self.esc_log(frames))), {'toggle': 1}, i)
        frames = [bytearray(f) for f in self.ESC]
        frames[0][-1] ^= 0x20                                   # first frame with toggle 1
        self.assertEqual(errors(check(self.esc_log(frames))), {'toggle': 1})
        # Single frame with toggle 1.
        self.assertEqual(errors(check([line(1.0, RAW_ID, '00 03 A0 31 8F 3F DF E0')])), {'toggle': 1})

    def test_dropped_middle_frame(self):
        chk = check(self.esc_log([self.ESC[0], self.ESC[2]]))
        self.assertEqual(errors(chk), {'toggle': 1})
        # In an 8-frame NavigationState transfer too, and the next transfer is fine.
        nav = to_frames(nav_payload(), 4, REGISTRY.message(20653).signature)
        nav2 = to_frames(nav_payload(), 5, REGISTRY.message(20653).signature)
        chk = check(lines_for(1.0, NAV_ID, nav[:3] + nav[4:]) + lines_for(1.1, NAV_ID, nav2))
        self.assertEqual(errors(chk), {'toggle': 1})
        self.assertEqual(chk.decoded('quv.NavigationState').count, 1)

    def test_dropped_first_frame_is_missed_start(self):
        good = to_frames(hexb(GOLD_ESC_PAYLOAD), 6, SIG['uavcan.equipment.esc.Status'])
        chk = check(self.esc_log(good, 0.5) + self.esc_log(self.ESC[1:]))
        self.assertEqual(errors(chk), {'missed_start': 1})

    def test_log_starting_inside_a_transfer_is_not_an_error(self):
        chk = check(self.esc_log(self.ESC[1:]) + self.esc_log(
            to_frames(hexb(GOLD_ESC_PAYLOAD), 8, SIG['uavcan.equipment.esc.Status']), 1.01))
        self.assertEqual(errors(chk), {})
        self.assertEqual(notes(chk), {'truncated_start': 1})
        self.assertEqual(chk.decoded('uavcan.equipment.esc.Status').count, 1)

    def test_repeated_transfer_id(self):
        hexdata = GOLD_RAW[0][0]
        chk = check([line(1.0, RAW_ID, hexdata), line(1.0025, RAW_ID, hexdata)])
        self.assertEqual(errors(chk), {'tid': 1})
        # Multi-frame transfer repeated with its TID.
        chk = check(self.esc_log(self.ESC) + self.esc_log(self.ESC, 1.1))
        self.assertEqual(errors(chk), {'tid': 1})
        # After the 2 s transfer-ID timeout a repeated TID is legal.
        chk = check([line(1.0, RAW_ID, hexdata), line(3.5, RAW_ID, hexdata)])
        self.assertEqual(errors(chk), {})
        # Other sources and other interfaces have their own TIDs.
        chk = check([line(1.0, RAW_ID, hexdata), line(1.001, RAW_ID + 1, hexdata),
                     line(1.002, RAW_ID, hexdata, iface='can1')])
        self.assertEqual(errors(chk), {})

    def test_consecutive_tids_and_gaps(self):
        log = [line(1.0 + 0.0025 * i, RAW_ID, to_frames(pack([(14, i)] * 4), i % 32)[0])
               for i in range(70)]
        chk = check(log)
        self.assertEqual((errors(chk), notes(chk)), ({}, {}))
        self.assertEqual(chk.decoded('uavcan.equipment.esc.RawCommand').count, 70)
        chk = check(log[:10] + log[12:])                      # two lost transfers: a note
        self.assertEqual((errors(chk), notes(chk)), ({}, {'tid_gap': 1}))

    def test_tid_change_inside_a_transfer(self):
        frames = [bytearray(f) for f in self.ESC]
        frames[1][-1] = (frames[1][-1] & 0xE0) | 3
        self.assertEqual(errors(check(self.esc_log(frames))), {'tid': 1})

    def test_incomplete_transfer_followed_by_another(self):
        nxt = to_frames(hexb(GOLD_ESC_PAYLOAD), 8, SIG['uavcan.equipment.esc.Status'])
        chk = check(self.esc_log(self.ESC[:2]) + self.esc_log(nxt, 1.1))
        self.assertEqual(errors(chk), {'incomplete': 1})
        self.assertEqual(chk.decoded('uavcan.equipment.esc.Status').count, 1)

    def test_incomplete_transfer_timed_out(self):
        raw = GOLD_RAW[0][0]
        chk = check(self.esc_log(self.ESC[:2]) + [line(1.5, RAW_ID, raw), line(4.0, NS_ID, GOLD_NS[0][0])])
        self.assertEqual(errors(chk), {'incomplete': 1})

    def test_truncated_at_end_is_not_an_error(self):
        chk = check([line(0.9, RAW_ID, GOLD_RAW[0][0])] + self.esc_log(self.ESC[:2]))
        self.assertEqual(errors(chk), {})
        self.assertEqual(notes(chk), {'truncated_end': 1})

    def test_every_head_c_cut_of_a_good_log_is_clean(self):
        sig_esc = SIG['uavcan.equipment.esc.Status']
        nav_sig = REGISTRY.message(20653).signature
        log = []
        for i in range(3):
            t = 1.0 + 0.01 * i
            log.append(line(t, RAW_ID, to_frames(pack([(14, 100 * i)] * 4), i)[0]))
            log += lines_for(t + 0.001, ESC_ID, to_frames(hexb(GOLD_ESC_PAYLOAD), i, sig_esc))
            log += lines_for(t + 0.002, NAV_ID, to_frames(nav_payload(), i, nav_sig))
        text = '\n'.join(log) + '\n'
        self.assertEqual(errors(check(text)), {})
        for cut in range(1, len(text)):
            chk = check(text[:cut])
            self.assertEqual(errors(chk), {}, 'cut at %d: %r' % (cut, text[max(0, cut - 60):cut]))

    def test_frame_shape_errors(self):
        self.assertEqual(errors(check(['(1.000000) can0 00040601#'])), {'bad_frame': 1})
        short = [self.ESC[0], self.ESC[1][:5] + self.ESC[1][-1:], self.ESC[2]]
        self.assertEqual(errors(check(self.esc_log(short))), {'bad_frame': 1})
        first_short = [hexb('59 1F 00 87')] + self.ESC[1:]
        self.assertEqual(errors(check(self.esc_log(first_short))), {'bad_frame': 1})


NAV_ID = msg_id(8, 20653, 30)
SP_ID = msg_id(8, 20650, 40)
TC_ID = msg_id(8, 20651, 40)
ARM_ID = msg_id(4, 20652, 40)
NAV_FIELDS = ['xi', 'eta', 'zeta', 'phi', 'theta', 'u', 'v', 'w', 'p', 'q']


def nav_payload(values=None, timestamp=123456789):
    values = values or [0.5 * i - 1.0 for i in range(10)]
    return pack([(64, timestamp)] + [(32, f32(v)) for v in values])


def setpoint_payload(values=None, timestamp=42):
    values = values or [0.25 * i for i in range(9)]
    return pack([(64, timestamp)] + [(32, f32(v)) for v in values])


class TestPayloadChecks(unittest.TestCase):
    def test_navigation_state(self):
        sig = REGISTRY.message(20653).signature
        with Capture() as cap:
            chk = check(lines_for(1.0, NAV_ID, to_frames(nav_payload(), 0, sig)))
        self.assertEqual(errors(chk), {})
        self.assertEqual(len(to_frames(nav_payload(), 0, sig)), 8)
        v = cap.seen[0]
        self.assertEqual(v['timestamp_usec'], 123456789)
        self.assertEqual([v[n] for n in NAV_FIELDS], [0.5 * i - 1.0 for i in range(10)])
        for bad in (float('nan'), float('inf'), -float('inf')):
            vals = [0.0] * 10
            vals[7] = bad
            chk = check(lines_for(1.0, NAV_ID, to_frames(nav_payload(vals), 0, sig)))
            self.assertEqual(errors(chk), {'nav_nonfinite': 1}, bad)
            self.assertIn('w', chk.details['nav_nonfinite'][0])

    def test_compact_navigation_state(self):
        # The C++ test's hand layout (tests/hal/test_dronecan_compact_nav.cpp), read back signed.
        sig = REGISTRY.message(20654).signature
        fields = [(24, 0x123456), (24, -2), (24, 0x7FFFFF), (24, -0x800000),
                  (16, -1), (16, 0x1234), (16, -32768), (16, 32767), (16, 1), (16, -300), (16, 0x0102)]
        payload = pack(fields)
        self.assertEqual(len(payload), 26)
        frames = to_frames(payload, 3, sig)
        self.assertEqual(len(frames), 4)
        with Capture() as cap:
            chk = check(lines_for(1.0, msg_id(8, 20654, 30), frames))
        self.assertEqual(errors(chk), {})
        v = cap.seen[0]
        names = ['timestamp_usec', 'xi_mm', 'eta_mm', 'zeta_mm', 'phi_100urad', 'theta_100urad',
                 'u_mm_s', 'v_mm_s', 'w_mm_s', 'p_mrad_s', 'q_mrad_s']
        self.assertEqual([v[n] for n in names], [f[1] for f in fields])

    def test_trajectory_setpoint(self):
        sig = REGISTRY.message(20650).signature
        with Capture() as cap:
            chk = check(lines_for(1.0, SP_ID, to_frames(setpoint_payload(), 0, sig)))
        self.assertEqual(errors(chk), {})
        v = cap.seen[0]
        self.assertEqual((v['timestamp_usec'], v['position'], v['velocity'], v['acceleration']),
                         (42, [0.0, 0.25, 0.5], [0.75, 1.0, 1.25], [1.5, 1.75, 2.0]))
        vals = [0.0] * 9
        vals[4] = float('inf')
        chk = check(lines_for(1.0, SP_ID, to_frames(setpoint_payload(vals), 0, sig)))
        self.assertEqual(errors(chk), {'setpoint_nonfinite': 1})
        self.assertIn('velocity[1]', chk.details['setpoint_nonfinite'][0])

    def test_trajectory_command_and_arm_command(self):
        sig = REGISTRY.message(20651).signature
        payload = pack([(8, 1), (32, f32(-2.0)), (32, f32(1.5)), (32, f32(float('nan')))])
        with Capture() as cap:
            chk = check(lines_for(1.0, TC_ID, to_frames(payload, 0, sig)))
        self.assertEqual(errors(chk), {})                      # NaN here is for the receiver to reject
        self.assertEqual((cap.seen[0]['kind'], cap.seen[0]['start_offset_s'],
                          cap.seen[0]['amplitude_scale']), (1, -2.0, 1.5))
        self.assertTrue(math.isnan(cap.seen[0]['frequency_scale']))
        arm = pack([(7, 5), (1, 0), (8, 2)])
        self.assertEqual(arm, hexb('0A 02'))
        with Capture() as cap:
            chk = check([line(1.0, ARM_ID, to_frames(arm, 0)[0])])
        self.assertEqual(errors(chk), {})
        self.assertEqual(cap.seen, [{'target_node_id': 5, 'mode': 2}])
        chk = check([line(1.0, ARM_ID, to_frames(pack([(7, 5), (1, 1), (8, 2)]), 0)[0])])
        self.assertEqual(errors(chk), {'padding': 1})          # void1 set

    def test_fixed_size_lengths(self):
        self.assertEqual(errors(check([line(1.0, NS_ID, '01 00 00 00 00 00 C3')])), {'length': 1})
        self.assertEqual(errors(check([line(1.0, ARM_ID, '0A 02 00 C0')])), {'length': 1})
        self.assertEqual(errors(check([line(1.0, ARM_ID, '0A C0')])), {'length': 1})
        # NodeStatus with 8 bytes (multi-frame).
        frames = to_frames(hexb('01 00 00 00 00 00 00 00'), 0, SIG['uavcan.protocol.NodeStatus'])
        self.assertEqual(errors(check(lines_for(1.0, NS_ID, frames))), {'length': 1})
        # ESC Status one byte short / long.
        sig = SIG['uavcan.equipment.esc.Status']
        for payload in (hexb(GOLD_ESC_PAYLOAD)[:-1], hexb(GOLD_ESC_PAYLOAD) + b'\0'):
            chk = check(lines_for(1.0, ESC_ID, to_frames(payload, 0, sig)))
            self.assertEqual(errors(chk), {'length': 1})
        sp = REGISTRY.message(20650).signature
        chk = check(lines_for(1.0, SP_ID, to_frames(setpoint_payload()[:-4], 0, sp)))
        self.assertEqual(errors(chk), {'length': 1})

    def test_rawcommand_lengths_and_padding(self):
        for n in range(1, 21):
            payload = pack([(14, -n)] * n)
            with Capture() as cap:
                chk = check(lines_for(1.0, RAW_ID, to_frames(payload, 0, SIG['uavcan.equipment.esc.RawCommand'])))
            self.assertEqual(errors(chk), {}, n)
            self.assertEqual(cap.seen, [{'cmd': [-n] * n}])
        self.assertEqual(errors(check([line(1.0, RAW_ID, '01 00 00 C0')])), {'length': 1})  # 3 bytes
        self.assertEqual(errors(check([line(1.0, RAW_ID, '01 03 C0')])), {'padding': 1})
        payload = pack([(14, 1)] * 21)                         # 21 elements > 20
        chk = check(lines_for(1.0, RAW_ID, to_frames(payload, 0, SIG['uavcan.equipment.esc.RawCommand'])))
        self.assertEqual(errors(chk), {'length': 1})

    def test_rawcommand_range_check(self):
        t = REGISTRY.lookup('uavcan.equipment.esc.RawCommand')
        out = cc.check_values(t, {'cmd': [0, 8191, -8192]}, cc.Options())
        self.assertEqual(out, [])
        out = cc.check_values(t, {'cmd': [0, 8192, -8193]}, cc.Options())
        self.assertEqual([c for c, _ in out], ['rawcmd_range'])

    def test_nodestatus_ranges(self):
        def ns(health, mode, sub=0):
            return to_frames(pack([(32, 7), (2, health), (3, mode), (3, sub), (16, 0)]), 0)[0]
        for mode in (0, 1, 2, 3, 7):
            self.assertEqual(errors(check([line(1.0, NS_ID, ns(3, mode))])), {}, mode)
        for mode in (4, 5, 6):
            self.assertEqual(errors(check([line(1.0, NS_ID, ns(0, mode))])), {'nodestatus_range': 1})
        chk = check([line(1.0, NS_ID, ns(0, 0, 2))])
        self.assertEqual((errors(chk), notes(chk)), ({}, {'sub_mode': 1}))

    def test_esc_index(self):
        sig = SIG['uavcan.equipment.esc.Status']

        def status(idx):
            return to_frames(pack([(32, 0), (16, f16(16.0)), (16, f16(2.5)), (16, f16(float('nan'))),
                                   (18, -5), (7, 10), (5, idx)]), 1, sig)
        for idx in range(4):
            self.assertEqual(errors(check(lines_for(1.0, ESC_ID, status(idx)))), {}, idx)
        for idx in (4, 31):
            self.assertEqual(errors(check(lines_for(1.0, ESC_ID, status(idx)))), {'esc_index': 1})
        self.assertEqual(errors(check(lines_for(1.0, ESC_ID, status(5)), esc_count=8)), {})


class TestFramesAndLines(unittest.TestCase):
    def test_other_frames_are_reported_not_errors(self):
        chk = check(['(1.000000) can0 123#DEADBEEF',
                     '(1.000100) can0 00040601#R',
                     '(1.000200) can0 00040601##1' + '00' * 12,
                     '(1.000300) can0 20000004#0004000000000000',
                     '',
                     line(1.0004, RAW_ID, GOLD_RAW[0][0])])
        self.assertEqual(errors(chk), {})
        self.assertEqual(notes(chk), {'std_frames': 1, 'rtr': 1, 'fd': 1, 'err_frames': 1})
        self.assertEqual(chk.transfers, 1)

    def test_unparsable_lines(self):
        bad = ['garbage', '(1.0) can0 0004060#00C0', '(1.0) can0 00040601#0', '1.0 can0 00040601#C0',
               '(1.0) can0 00040601#001122334455667788', '(1.0) can0 800#C0', '(1.0) can0 00040601#XY']
        chk = check(bad + [line(1.0, RAW_ID, GOLD_RAW[0][0])])
        self.assertEqual(errors(chk), {'unparsable': len(bad)})

    def test_partial_last_line(self):
        text = line(1.0, RAW_ID, GOLD_RAW[0][0]) + '\n' + line(1.1, RAW_ID, GOLD_RAW[1][0])[:-3]
        chk = check(text)
        self.assertEqual((errors(chk), notes(chk)), ({}, {'partial_line': 1}))

    def test_unknown_types(self):
        frames = [line(1.0, msg_id(16, 1111, 5), 'C0'), line(1.1, msg_id(16, 1111, 5), 'C1')]
        chk = check(frames)
        self.assertEqual(errors(chk), {'unknown_type': 2})
        chk = check(frames, allow_unknown=True)
        self.assertEqual(errors(chk), {})
        self.assertEqual(notes(chk), {'unknown_type_allowed': 2})
        # Transport checks still run on unknown types.
        chk = check([line(1.0, msg_id(16, 1111, 5), 'C0'), line(1.1, msg_id(16, 1111, 5), 'C0')],
                    allow_unknown=True)
        self.assertEqual(errors(chk), {'tid': 1})

    def test_anonymous_frames(self):
        anon = (30 << 24) | (0x2A5 << 10) | (1 << 8)        # Allocation (DTID 1), src 0
        chk = check([line(1.0, anon, '01 11 22 33 44 55 66 C0')])
        self.assertEqual(errors(chk), {})
        self.assertEqual(notes(chk), {'anonymous': 1})
        self.assertEqual(list(chk.decoded('uavcan.protocol.dynamic_node_id.Allocation').per_src), ['anon'])
        chk = check([line(1.0, anon, '01 11 22 33 44 55 66 80')])
        self.assertEqual(errors(chk), {'bad_frame': 1})

    def test_service_frames(self):
        req = (3 << 24) | (1 << 16) | (1 << 15) | (10 << 8) | (1 << 7) | 1
        resp = (3 << 24) | (1 << 16) | (0 << 15) | (1 << 8) | (1 << 7) | 10
        chk = check([line(1.0, req, 'C4'), line(1.01, resp, '01 C4')], allow_unknown=True)
        self.assertEqual(errors(chk), {})
        self.assertEqual(notes(chk)['services'], 2)
        names = sorted(s.ident for s in chk.types.values())
        self.assertEqual(names, ['srv 1 request', 'srv 1 response'])
        self.assertEqual(errors(check([line(1.0, req & ~0x7F, 'C4')], allow_unknown=True)),
                         {'bad_frame': 1})

    def test_service_type_from_dsdl_dir(self):
        tmp = tempfile.mkdtemp()
        try:
            os.makedirs(os.path.join(tmp, 'tst'))
            with open(os.path.join(tmp, 'tst', '200.Echo.uavcan'), 'w') as f:
                f.write('uint32[3] x\n---\nint16 y\n')
            reg = cc.make_registry([tmp])
            t = reg.service(200)
            self.assertEqual((t.full_name, t.service), ('tst.Echo', True))
            payload = pack([(32, 1), (32, 2), (32, 3)])
            frames = to_frames(payload, 9, t.signature)
            req = (3 << 24) | (200 << 16) | (1 << 15) | (10 << 8) | (1 << 7) | 1
            resp = (3 << 24) | (200 << 16) | (0 << 15) | (1 << 8) | (1 << 7) | 10
            log = lines_for(1.0, req, frames) + [line(1.01, resp, pack([(16, -2)]) + b'\xC9')]
            with Capture() as cap:
                chk = cc.LogChecker(reg, cc.Options(), 't').feed_text('\n'.join(log) + '\n')
            self.assertEqual(errors(chk), {})
            self.assertEqual(cap.seen, [{'x': [1, 2, 3]}, {'y': -2}])
            bad = [bytearray(f) for f in frames]
            bad[1][0] ^= 4
            chk = cc.LogChecker(reg, cc.Options(), 't').feed_text(
                '\n'.join(lines_for(1.0, req, bad)) + '\n')
            self.assertEqual(errors(chk), {'crc': 1})
        finally:
            shutil.rmtree(tmp)

    def test_require(self):
        log = [line(1.0, RAW_ID, GOLD_RAW[0][0])]
        self.assertEqual(errors(check(log, require=['uavcan.equipment.esc.RawCommand'])), {})
        chk = check(log, require=['uavcan.equipment.esc.RawCommand', 'uavcan.protocol.NodeStatus'])
        self.assertEqual(errors(chk), {'required_missing': 1})

    def test_report_text(self):
        log = lines_for(1.0, ESC_ID, [hexb(h) for h in GOLD_ESC]) + \
            [line(1.0 + 0.0025 * i, RAW_ID, to_frames(pack([(14, i)] * 4), i)[0]) for i in range(5)]
        chk = check(log)
        out = io.StringIO()
        chk.report(out)
        text = out.getvalue()
        self.assertIn('uavcan.equipment.esc.Status', text)
        self.assertIn('1034', text)
        self.assertIn('src 1: 5 @ 400 Hz', text)
        self.assertIn('voltage=16 current=2.5 temperature=300', text)
        self.assertIn('result: OK', text)
        out = io.StringIO()
        chk.report(out, quiet=True)
        self.assertEqual(out.getvalue(), '')


class TestCommandLine(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp()

    def tearDown(self):
        shutil.rmtree(self.tmp)

    def write(self, name, lines):
        path = os.path.join(self.tmp, name)
        with open(path, 'w') as f:
            f.write('\n'.join(lines) + '\n')
        return path

    def run_script(self, *args, **kw):
        p = subprocess.run([sys.executable, SCRIPT] + list(args), stdout=subprocess.PIPE,
                           stderr=subprocess.PIPE, universal_newlines=True, **kw)
        return p.returncode, p.stdout, p.stderr

    def test_exit_codes(self):
        good = self.write('good.log', [line(1.0, RAW_ID, GOLD_RAW[0][0]),
                                       line(1.1, NS_ID, GOLD_NS[0][0])])
        bad = self.write('bad.log', lines_for(1.0, ESC_ID, [hexb(GOLD_ESC[0]), hexb(GOLD_ESC[2])]))
        rc, out, _ = self.run_script(good)
        self.assertEqual(rc, 0, out)
        self.assertIn('result: OK', out)
        rc, out, _ = self.run_script(bad)
        self.assertEqual(rc, 1)
        self.assertIn('toggle error', out)
        rc, out, _ = self.run_script(good, bad)
        self.assertEqual(rc, 1)
        self.assertIn('2 files, 1 with errors', out)
        rc, out, _ = self.run_script('--quiet', good)
        self.assertEqual((rc, out), (0, ''))
        rc, out, _ = self.run_script('--quiet', bad)
        self.assertEqual(rc, 1)
        self.assertIn('toggle error 1', out)
        rc, out, _ = self.run_script('--require',
                                     'uavcan.equipment.esc.RawCommand,uavcan.protocol.NodeStatus', good)
        self.assertEqual(rc, 0, out)
        rc, out, _ = self.run_script('--require', 'uavcan.equipment.esc.Status', good)
        self.assertEqual(rc, 1)
        self.assertIn('required data type absent', out)
        rc, out, _ = self.run_script('--dsdl', os.path.join(DSDL_DIR, 'quv'), good)
        self.assertEqual(rc, 0, out)
        with open(good, 'rb') as f:
            rc, out, _ = self.run_script('-', stdin=f)
        self.assertEqual(rc, 0, out)

    def test_usage_errors(self):
        good = self.write('good.log', [line(1.0, RAW_ID, GOLD_RAW[0][0])])
        self.assertEqual(self.run_script()[0], 2)
        self.assertEqual(self.run_script(os.path.join(self.tmp, 'missing.log'))[0], 2)
        self.assertEqual(self.run_script('--bogus', good)[0], 2)
        self.assertEqual(self.run_script('--require', 'no.such.Type', good)[0], 2)
        self.assertEqual(self.run_script('--dsdl', os.path.join(self.tmp, 'nodir'), good)[0], 2)

    def test_list_types(self):
        rc, out, _ = self.run_script('--list-types')
        self.assertEqual(rc, 0)
        self.assertIn('quv.NavigationState', out)
        self.assertIn('0x9438F279C3234EF5', out)


if __name__ == '__main__':
    unittest.main(verbosity=1)
