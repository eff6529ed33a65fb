#!/usr/bin/env python3
# -*- coding: utf-8 -*-
"""Check that candump logs of a DroneCAN (UAVCAN v0) bus are well-formed.

An independent decoder: written from the protocol rules (the project's facts file
shared/facts/dronecan.md, the DroneCAN specification and the DSDL normalisation rule of
pydronecan), not from the project's C++ codec, so that the two can check each other.
Python 3 standard library only.

    check_candump.py [--dsdl DIR] [--require TYPE[,TYPE...]] [--quiet] LOG [LOG...]

LOG lines look like `(1700000000.123456) can0 00040601#0003A0318F3FDFC0` (candump -L);
'-' reads standard input. Exit status: 0 no errors, 1 errors found, 2 usage problem.
See README.md next to this file for what is checked.
"""

import argparse
import collections
import math
import os
import re
import struct
import sys

TRANSFER_TIMEOUT_S = 2.0          # DroneCAN transfer-ID timeout (libcanard TRANSFER_TIMEOUT_USEC)
CLASSIC_FRAME_BYTES = 8


# ============================================================================ CRCs

def _make_crc16_table():
    table = []
    for byte in range(256):
        crc = byte << 8
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1021) if crc & 0x8000 else (crc << 1)
            crc &= 0xFFFF
        table.append(crc)
    return table


_CRC16_TABLE = _make_crc16_table()


def crc16_ccitt_false(data, crc=0xFFFF):
    """CRC-16-CCITT-FALSE: poly 0x1021, init 0xFFFF, no reflection, xorout 0."""
    for b in bytearray(data):
        crc = ((crc << 8) & 0xFFFF) ^ _CRC16_TABLE[((crc >> 8) ^ b) & 0xFF]
    return crc


_MASK64 = (1 << 64) - 1


def crc64_we(data):
    """CRC-64-WE: poly 0x42F0E1EBA9EA3693, init and xorout all ones, no reflection."""
    crc = _MASK64
    for b in bytearray(data):
        crc ^= b << 56
        for _ in range(8):
            if crc & (1 << 63):
                crc = ((crc << 1) & _MASK64) ^ 0x42F0E1EBA9EA3693
            else:
                crc = (crc << 1) & _MASK64
    return crc ^ _MASK64


def signature_le_bytes(signature):
    return bytearray((signature >> (8 * i)) & 0xFF for i in range(8))


def crc_seed(signature):
    return crc16_ccitt_false(signature_le_bytes(signature))


def transfer_crc(signature, payload):
    """Transfer CRC: CRC-16-CCITT-FALSE over the signature (8 LE bytes), then the payload."""
    return crc16_ccitt_false(payload, crc_seed(signature))


# ============================================================================ DSDL

class DsdlError(Exception):
    pass


class ScalarType(object):
    """bool, uintN, intN, floatN or voidN."""

    def __init__(self, kind, bits, cast='saturated'):
        self.kind = kind            # 'bool' 'uint' 'int' 'float' 'void'
        self.bits = bits
        self.cast = cast

    def normalized(self):
        if self.kind == 'void':
            return 'void%d' % self.bits
        name = 'bool' if self.kind == 'bool' else '%s%d' % (self.kind, self.bits)
        return '%s %s' % (self.cast, name)

    def max_bits(self):
        return self.bits

    def min_bits(self):
        return self.bits


class ArrayType(object):
    def __init__(self, elem, dynamic, max_size):
        self.elem = elem
        self.dynamic = dynamic
        self.max_size = max_size

    def normalized(self):
        return '%s[%s%d]' % (self.elem.normalized(), '<=' if self.dynamic else '', self.max_size)

    def length_prefix_bits(self):
        return self.max_size.bit_length()

    def max_bits(self):
        return self.elem.bits * self.max_size + (self.length_prefix_bits() if self.dynamic else 0)

    def min_bits(self):
        return 0 if self.dynamic else self.elem.bits * self.max_size


class Field(object):
    def __init__(self, name, ftype):
        self.name = name            # None for void fields
        self.type = ftype

    def normalized(self):
        if self.name is None:
            return self.type.normalized()
        return '%s %s' % (self.type.normalized(), self.name)


class Struct(object):
    def __init__(self):
        self.fields = []
        self.union = False

    def max_bits(self):
        if not self.fields:
            return 0
        lens = [f.type.max_bits() for f in self.fields]
        if self.union:
            return max(lens) + max(len(self.fields) - 1, 1).bit_length()
        return sum(lens)

    def is_fixed_size(self):
        return not self.union and all(
            not (isinstance(f.type, ArrayType) and f.type.dynamic) for f in self.fields)


_SCALAR_RE = re.compile(r'^(uint|int|float|void)([0-9]+)$')
_ARRAY_RE = re.compile(r'^(.+?)\[(<=|<)?([0-9]+)\]$')
_NAME_RE = re.compile(r'^[A-Za-z_][A-Za-z0-9_]*$')
_COMPOUND_RE = re.compile(r'^[A-Za-z_][A-Za-z0-9_.]*$')
_CONSTANT_RE = re.compile(r'(?<!<)=')                   # "uint8 X = 1", not "[<=20]"


def _parse_scalar(tok, cast):
    if tok == 'bool':
        return ScalarType('bool', 1, cast)
    m = _SCALAR_RE.match(tok)
    if not m:
        if _COMPOUND_RE.match(tok):
            raise DsdlError('nested type %r is not supported by this checker' % tok)
        raise DsdlError('bad type %r' % tok)
    kind, bits = m.group(1), int(m.group(2))
    if kind == 'float' and bits not in (16, 32, 64):
        raise DsdlError('bad float width in %r' % tok)
    if kind == 'uint' and not 1 <= bits <= 64:
        raise DsdlError('bad uint width in %r' % tok)
    if kind == 'int' and not 2 <= bits <= 64:
        raise DsdlError('bad int width in %r' % tok)
    if kind == 'void' and not 1 <= bits <= 64:
        raise DsdlError('bad void width in %r' % tok)
    return ScalarType(kind, bits, cast)


def _parse_type(tok, cast):
    m = _ARRAY_RE.match(tok)
    if m:
        elem = _parse_scalar(m.group(1), cast)
        if elem.kind == 'void':
            raise DsdlError('array of void')
        size = int(m.group(3))
        if m.group(2) == '<':
            size -= 1
        if size < 1:
            raise DsdlError('bad array size in %r' % tok)
        return ArrayType(elem, m.group(2) is not None, size)
    return _parse_scalar(tok, cast)


def parse_dsdl(text):
    """Parse a DSDL definition into a list of Structs: [message] or [request, response]."""
    sections = [Struct()]
    for lineno, raw in enumerate(text.splitlines(), 1):
        line = raw.split('#', 1)[0].strip()
        if not line:
            continue
        try:
            if line == '---':
                if len(sections) > 1:
                    raise DsdlError('more than one ---')
                sections.append(Struct())
                continue
            if line == '@union':
                if sections[-1].fields:
                    raise DsdlError('@union must come before the fields')
                sections[-1].union = True
                continue
            if line.startswith('@'):
                raise DsdlError('unsupported directive %r' % line)
            if _CONSTANT_RE.search(line):
                continue                       # a constant: not part of the wire format
            toks = line.split()
            cast = 'saturated'
            if toks[0] in ('saturated', 'truncated'):
                cast = toks.pop(0)
            if len(toks) == 1:
                t = _parse_type(toks[0], cast)
                if not (isinstance(t, ScalarType) and t.kind == 'void'):
                    raise DsdlError('field without a name')
                sections[-1].fields.append(Field(None, t))
            elif len(toks) == 2:
                t = _parse_type(toks[0], cast)
                if isinstance(t, ScalarType) and t.kind == 'void':
                    raise DsdlError('void fields have no name')
                if not _NAME_RE.match(toks[1]):
                    raise DsdlError('bad field name %r' % toks[1])
                sections[-1].fields.append(Field(toks[1], t))
            else:
                raise DsdlError('cannot parse %r' % line)
        except DsdlError as e:
            raise DsdlError('line %d: %s' % (lineno, e))
    return sections


def normalized_definition(full_name, sections):
    """The text the signature is computed over: full name, then one line per field
    ("saturated <type> <name>", "voidN", arrays as "float32[3]" / "int14[<=20]"),
    "---" between request and response, "@union" where present; constants and
    comments dropped; no blank lines, no trailing newline (pydronecan's rule)."""
    out = full_name + '\n'
    for i, s in enumerate(sections):
        if i == 1:
            out += '\n---\n'
        if s.union:
            out += '\n@union\n'
        out += '\n'.join(f.normalized() for f in s.fields) + '\n'
    return out.strip().replace('\n\n\n', '\n').replace('\n\n', '\n')


def dsdl_signature(full_name, sections):
    # Types without nested compound fields: the data type signature is the CRC-64-WE of the
    # normalised definition (nested types would extend it; they are not supported here).
    return crc64_we(normalized_definition(full_name, sections).encode('ascii'))


class DataType(object):
    def __init__(self, full_name, dtid, service, signature, sections=None, max_bits=None,
                 origin='built-in'):
        self.full_name = full_name
        self.dtid = dtid
        self.service = service
        self.signature = signature
        self.sections = sections          # None: signature and size only (no field decoding)
        self.origin = origin
        self._max_bits = max_bits

    def struct_for(self, request=True):
        if self.sections is None:
            return None
        if self.service:
            return self.sections[0] if request else self.sections[1]
        return self.sections[0]

    def max_bits(self, request=True):
        s = self.struct_for(request)
        if s is not None:
            return s.max_bits()
        return self._max_bits

    @property
    def short_name(self):
        return self.full_name.rsplit('.', 1)[-1]


# Standard types: signatures are the constants of the facts file (sec. 1.2, sec. 1.7); the DSDL
# texts (from sec. 1.1) are used for decoding and, in the tests, to check the signature rule.
STANDARD_DSDL = collections.OrderedDict([
    ('uavcan.equipment.esc.RawCommand', (1030, 0x217F5C87D7EC951D, None, """
# Raw ESC command normalized into [-8192, 8191]
int14[<=20] cmd
""")),
    ('uavcan.equipment.esc.RPMCommand', (1031, 0xCE0F9F621CF7E70B, None, """
int18[<=20] rpm
""")),
    ('uavcan.equipment.esc.Status', (1034, 0xA9AF28AEA2FBB254, None, """
uint32  error_count          # resets when the motor restarts
float16 voltage              # V
float16 current              # A (negative = regenerative braking)
float16 temperature          # Kelvin
int18   rpm
uint7   power_rating_pct     # 0..127 %
uint5   esc_index
""")),
    ('uavcan.equipment.esc.StatusExtended', (1036, 0x02DC203C50960EDC, None, """
uint7 input_pct
uint7 output_pct
int9 motor_temperature_degC
uint9 motor_angle
uint19 status_flags
uint5 esc_index
""")),
    ('uavcan.protocol.NodeStatus', (341, 0x0F0868D0C1A7C6F1, None, """
uint16 MAX_BROADCASTING_PERIOD_MS = 1000
uint16 MIN_BROADCASTING_PERIOD_MS = 2
uint16 OFFLINE_TIMEOUT_MS = 3000
uint32 uptime_sec
uint2  health     # OK=0 WARNING=1 ERROR=2 CRITICAL=3
uint3  mode       # OPERATIONAL=0 INITIALIZATION=1 MAINTENANCE=2 SOFTWARE_UPDATE=3 OFFLINE=7
uint3  sub_mode   # keep 0
uint16 vendor_specific_status_code
""")),
    ('uavcan.protocol.dynamic_node_id.Allocation', (1, 0x0B2A812620A11D40, None, """
uint16 MAX_REQUEST_PERIOD_MS = 1000
uint7 node_id
bool first_part_of_unique_id
uint8[<=16] unique_id
""")),
    # Nested type (actuator.Command[<=15]): signature and size only.
    ('uavcan.equipment.actuator.ArrayCommand', (1010, 0xD8A7486238EC3AF3, 484, None)),
])


def standard_types():
    types = []
    for name, (dtid, sig, max_bits, text) in STANDARD_DSDL.items():
        sections = parse_dsdl(text) if text is not None else None
        types.append(DataType(name, dtid, False, sig, sections, max_bits))
    return types


_DSDL_FILE_RE = re.compile(r'^(?:([0-9]+)\.)?([A-Za-z_][A-Za-z0-9_]*)(?:\.[0-9]+\.[0-9]+)?\.uavcan$')


def load_dsdl_dir(root):
    """All *.uavcan files under root. The namespace is the directory path relative to
    root; files directly in root take root's own name as namespace (so both
    tools/dsdl and tools/dsdl/quv work). Returns (types, warnings)."""
    types, warnings = [], []
    root = os.path.abspath(root)
    for dirpath, dirnames, filenames in os.walk(root):
        dirnames.sort()
        for fn in sorted(filenames):
            if not fn.endswith('.uavcan'):
                continue
            path = os.path.join(dirpath, fn)
            m = _DSDL_FILE_RE.match(fn)
            if not m:
                warnings.append('%s: file name is not [ID.]Name.uavcan, skipped' % path)
                continue
            rel = os.path.relpath(dirpath, root)
            ns = os.path.basename(root) if rel == '.' else rel.replace(os.sep, '.')
            full_name = ns + '.' + m.group(2)
            if m.group(1) is None:
                warnings.append('%s: no default data type ID, skipped' % path)
                continue
            try:
                with open(path, 'rb') as f:
                    text = f.read().decode('utf-8')
                sections = parse_dsdl(text)
            except (DsdlError, UnicodeDecodeError, OSError, IOError) as e:
                warnings.append('%s: %s, skipped' % (path, e))
                continue
            service = len(sections) == 2
            types.append(DataType(full_name, int(m.group(1)), service,
                                  dsdl_signature(full_name, sections), sections, origin=path))
    return types, warnings


class Registry(object):
    def __init__(self, types=(), warnings=()):
        self.by_key = {}
        self.by_name = {}
        self.warnings = list(warnings)
        for t in types:
            self.add(t)

    def add(self, t):
        key = ('srv' if t.service else 'msg', t.dtid)
        old = self.by_key.get(key)
        if old is not None:
            if old.full_name != t.full_name or old.signature != t.signature:
                self.warnings.append('%s (%s) has the same ID %d as %s; kept %s' % (
                    t.full_name, t.origin, t.dtid, old.full_name, old.full_name))
            return
        self.by_key[key] = t
        self.by_name[t.full_name] = t

    def message(self, dtid):
        return self.by_key.get(('msg', dtid))

    def service(self, stid):
        return self.by_key.get(('srv', stid))

    def lookup(self, spec):
        """A type by full name, by unique short name, or by message data type ID."""
        if spec in self.by_name:
            return self.by_name[spec]
        if spec.isdigit():
            return self.message(int(spec))
        cands = [t for t in self.by_name.values() if t.short_name == spec]
        return cands[0] if len(cands) == 1 else None

    def all(self):
        return sorted(self.by_key.values(), key=lambda t: (t.service, t.dtid))


def default_dsdl_dir():
    here = os.path.dirname(os.path.abspath(__file__))
    return os.path.join(os.path.dirname(os.path.dirname(here)), 'tools', 'dsdl')


def make_registry(dsdl_dirs=None):
    """Built-in standard types plus the types of the DSDL directories (default: the
    repository's tools/dsdl). Raises OSError if a directory given does not exist."""
    types = standard_types()
    warnings = []
    if dsdl_dirs is None:
        d = default_dsdl_dir()
        dsdl_dirs = [d] if os.path.isdir(d) else []
        if not dsdl_dirs:
            warnings.append('default DSDL directory %s not found; standard types only' % d)
    for d in dsdl_dirs:
        if not os.path.isdir(d):
            raise OSError('DSDL directory %s not found' % d)
        more, w = load_dsdl_dir(d)
        types.extend(more)
        warnings.extend(w)
    return Registry(types, warnings)


# ============================================================================ payload decoding

class PayloadError(Exception):
    def __init__(self, counter, msg):
        Exception.__init__(self, msg)
        self.counter = counter
        self.msg = msg


class BitReader(object):
    """Stream bit i is in byte i // 8 at bit position 7 - i % 8."""

    def __init__(self, payload):
        payload = bytes(bytearray(payload))
        self.nbits = 8 * len(payload)
        self.value = int.from_bytes(payload, 'big') if payload else 0
        self.pos = 0

    def remaining(self):
        return self.nbits - self.pos

    def read(self, width):
        if self.pos + width > self.nbits:
            raise PayloadError('length', 'payload too short (%d bytes)' % (self.nbits // 8))
        shift = self.nbits - self.pos - width
        self.pos += width
        return (self.value >> shift) & ((1 << width) - 1)


def half_to_float(h):
    sign = -1.0 if h & 0x8000 else 1.0
    exp = (h >> 10) & 0x1F
    man = h & 0x3FF
    if exp == 0:
        return sign * man * 2.0 ** -24
    if exp == 31:
        return sign * float('inf') if man == 0 else float('nan')
    return sign * (1.0 + man / 1024.0) * 2.0 ** (exp - 15)


def read_scalar(reader, t):
    """An N-bit value: little-endian 8-bit chunks, each written MSB-first, the last
    chunk holding the N mod 8 most significant bits."""
    value, k, left = 0, 0, t.bits
    while left > 0:
        w = 8 if left >= 8 else left
        value |= reader.read(w) << (8 * k)
        k += 1
        left -= w
    if t.kind == 'bool':
        return bool(value)
    if t.kind == 'int':
        if value & (1 << (t.bits - 1)):
            value -= 1 << t.bits
        return value
    if t.kind == 'float':
        if t.bits == 16:
            return half_to_float(value)
        if t.bits == 32:
            return struct.unpack('<f', struct.pack('<I', value))[0]
        return struct.unpack('<d', struct.pack('<Q', value))[0]
    return value                      # uint, void


def _decode_value(reader, t, tao):
    if isinstance(t, ScalarType):
        return read_scalar(reader, t)
    if not t.dynamic:
        return [read_scalar(reader, t.elem) for _ in range(t.max_size)]
    if tao and t.elem.bits >= 8:
        count = reader.remaining() // t.elem.bits          # tail array optimisation
    else:
        count = reader.read(t.length_prefix_bits())
    if count > t.max_size:
        raise PayloadError('length', 'array of %d elements, at most %d allowed' % (count, t.max_size))
    return [read_scalar(reader, t.elem) for _ in range(count)]


def decode_struct(s, payload):
    """Decode a top-level struct. Returns (OrderedDict of values, [(counter, msg)...]);
    raises PayloadError on a payload that cannot be this type."""
    reader = BitReader(payload)
    values = collections.OrderedDict()
    problems = []
    if s.union:
        tag = reader.read(max(len(s.fields) - 1, 1).bit_length())
        if tag >= len(s.fields):
            raise PayloadError('length', 'union tag %d out of range' % tag)
        f = s.fields[tag]
        values['(union tag)'] = tag
        values[f.name] = _decode_value(reader, f.type, False)
    else:
        for i, f in enumerate(s.fields):
            v = _decode_value(reader, f.type, i == len(s.fields) - 1)
            if f.name is None:
                if v:
                    problems.append(('padding', 'void%d field is not zero' % f.type.bits))
                continue
            values[f.name] = v
    left = reader.remaining()
    if left >= 8:
        raise PayloadError('length', 'payload too long: %d bytes, %d unused' % (
            reader.nbits // 8, left // 8))
    if left and reader.read(left):
        problems.append(('padding', 'padding bits are not zero'))
    return values, problems


def _floats(values):
    for name, v in values.items():
        if isinstance(v, list):
            for i, x in enumerate(v):
                if isinstance(x, float):
                    yield '%s[%d]' % (name, i), x
        elif isinstance(v, float):
            yield name, v


def check_values(dtype, values, opts):
    """Type-specific value checks. Returns [(counter, msg)...]."""
    out = []
    name = dtype.full_name
    if name == 'uavcan.equipment.esc.RawCommand':
        bad = [c for c in values['cmd'] if not -8192 <= c <= 8191]
        if bad:
            out.append(('rawcmd_range', 'RawCommand values out of [-8192, 8191]: %s' % bad))
    elif name == 'uavcan.protocol.NodeStatus':
        if not 0 <= values['health'] <= 3:
            out.append(('nodestatus_range', 'NodeStatus health %d' % values['health']))
        if values['mode'] not in (0, 1, 2, 3, 7):
            out.append(('nodestatus_range', 'NodeStatus mode %d is not one of 0,1,2,3,7' % values['mode']))
        if values['sub_mode'] != 0:
            out.append(('sub_mode', 'NodeStatus sub_mode %d (should be 0)' % values['sub_mode']))
    elif name == 'uavcan.equipment.esc.Status':
        if not 0 <= values['esc_index'] < opts.esc_count:
            out.append(('esc_index', 'ESC Status esc_index %d not in 0..%d' % (
                values['esc_index'], opts.esc_count - 1)))
    elif name in ('quv.NavigationState', 'quv.TrajectorySetpoint'):
        bad = [n for n, x in _floats(values) if not math.isfinite(x)]
        if bad:
            counter = 'nav_nonfinite' if name == 'quv.NavigationState' else 'setpoint_nonfinite'
            out.append((counter, '%s: non-finite %s' % (dtype.short_name, ', '.join(bad))))
    return out


def format_value(v):
    if isinstance(v, list):
        return '[' + ', '.join(format_value(x) for x in v) + ']'
    if isinstance(v, bool):
        return 'true' if v else 'false'
    if isinstance(v, float):
        return '%.7g' % v
    return str(v)


def format_values(values):
    return ' '.join('%s=%s' % (k, format_value(v)) for k, v in values.items())


# ============================================================================ log parsing

_LINE_RE = re.compile(r'^\(([0-9]+(?:\.[0-9]*)?)\)\s+(\S+)\s+([0-9A-Fa-f]+)(#\S*)$')
_HEX_RE = re.compile(r'^((?:[0-9A-Fa-f]{2})*)$')
_CLASSIC_RE = re.compile(r'^#((?:[0-9A-Fa-f]{2}){0,8})(?:_[0-9A-Fa-f])?$')
_FD_RE = re.compile(r'^##[0-9A-Fa-f]((?:[0-9A-Fa-f]{2}){0,64})$')
_RTR_RE = re.compile(r'^#R[0-9A-Fa-f]?(?:_[0-9A-Fa-f])?$')

CAN_ERR_FLAG = 0x20000000


class Frame(object):
    __slots__ = ('lineno', 'ts', 'iface', 'can_id', 'extended', 'kind', 'data')

    def __init__(self, lineno, ts, iface, can_id, extended, kind, data):
        self.lineno, self.ts, self.iface = lineno, ts, iface
        self.can_id, self.extended, self.kind, self.data = can_id, extended, kind, data


def parse_line(lineno, line):
    """A Frame (kind 'data', 'rtr', 'fd' or 'error'), or None if unparsable."""
    m = _LINE_RE.match(line.strip())
    if not m:
        return None
    ts, iface, idhex, rest = float(m.group(1)), m.group(2), m.group(3), m.group(4)
    if len(idhex) == 3:
        extended = False
        can_id = int(idhex, 16)
        if can_id > 0x7FF:
            return None
    elif len(idhex) == 8:
        extended = True
        can_id = int(idhex, 16)
        if can_id & CAN_ERR_FLAG:
            return Frame(lineno, ts, iface, can_id, True, 'error', b'')
        if can_id > 0x1FFFFFFF:
            return None
    else:
        return None
    m = _CLASSIC_RE.match(rest)
    if m:
        return Frame(lineno, ts, iface, can_id, extended, 'data', bytearray.fromhex(m.group(1)))
    m = _FD_RE.match(rest)
    if m:
        return Frame(lineno, ts, iface, can_id, extended, 'fd', bytearray.fromhex(m.group(1)))
    if _RTR_RE.match(rest):
        return Frame(lineno, ts, iface, can_id, extended, 'rtr', b'')
    return None


class CanId(object):
    """The fields of a DroneCAN 29-bit CAN ID."""

    def __init__(self, can_id):
        self.priority = (can_id >> 24) & 0x1F
        self.service = bool((can_id >> 7) & 1)
        self.src = can_id & 0x7F
        self.anonymous = False
        if self.service:
            self.dtid = (can_id >> 16) & 0xFF
            self.request = bool((can_id >> 15) & 1)
            self.dst = (can_id >> 8) & 0x7F
        else:
            self.request = None
            self.dst = None
            if self.src == 0:
                self.anonymous = True
                self.discriminator = (can_id >> 10) & 0x3FFF
                self.dtid = (can_id >> 8) & 0x3
            else:
                self.dtid = (can_id >> 8) & 0xFFFF


def parse_tail(byte):
    return bool(byte & 0x80), bool(byte & 0x40), (byte >> 5) & 1, byte & 0x1F


# ============================================================================ checker

ERROR_COUNTERS = collections.OrderedDict([
    ('unparsable', 'unparsable lines'),
    ('unknown_type', 'frames of unknown data types'),
    ('bad_frame', 'malformed frames (empty, short middle frame, anonymous multi-frame, node ID 0)'),
    ('crc', 'CRC mismatch'),
    ('toggle', 'toggle error'),
    ('tid', 'transfer-ID error'),
    ('missed_start', 'missed start'),
    ('incomplete', 'incomplete transfers'),
    ('length', 'payload length wrong'),
    ('padding', 'padding/void bits not zero'),
    ('rawcmd_range', 'RawCommand value out of [-8192, 8191]'),
    ('nodestatus_range', 'NodeStatus health/mode out of range'),
    ('esc_index', 'ESC Status esc_index out of range'),
    ('nav_nonfinite', 'NaN/Inf in NavigationState'),
    ('setpoint_nonfinite', 'NaN/Inf in TrajectorySetpoint'),
    ('required_missing', 'required data type absent'),
])

NOTE_COUNTERS = collections.OrderedDict([
    ('std_frames', 'standard (11-bit) frames, not DroneCAN'),
    ('rtr', 'RTR frames'),
    ('fd', 'CAN FD frames (not decoded)'),
    ('err_frames', 'CAN error frames'),
    ('unknown_type_allowed', 'frames of unknown data types (allowed)'),
    ('anonymous', 'anonymous transfers'),
    ('services', 'service transfers'),
    ('truncated_end', 'truncated at end (last open transfer cut by the end of the log)'),
    ('truncated_start', 'cut at start (log begins inside a transfer)'),
    ('partial_line', 'partial last line (no newline; ignored)'),
    ('tid_gap', 'transfer-ID gaps (transfers skipped)'),
    ('multi_small', 'multi-frame transfers of <= 7 bytes'),
    ('sub_mode', 'NodeStatus sub_mode not 0'),
    ('ts_backwards', 'timestamps going backwards'),
])


class Options(object):
    def __init__(self, allow_unknown=False, esc_count=4, details=3, require=()):
        self.allow_unknown = allow_unknown
        self.esc_count = esc_count
        self.details = details
        self.require = list(require)          # DataType objects


class RxState(object):
    def __init__(self):
        self.frames = 0
        self.open = False
        self.tid = None
        self.toggle = 0
        self.buf = None
        self.start_line = None
        self.start_ts = None
        self.last_ts = None
        self.prev_tid = None
        self.prev_ts = None
        self.dead_tids = ()         # swallow the rest of a transfer already reported broken


class TypeStats(object):
    def __init__(self, name, ident, dtype):
        self.name = name
        self.ident = ident
        self.dtype = dtype
        self.per_src = collections.OrderedDict()     # src label -> [count, first_ts, last_ts]
        self.priorities = set()
        self.example = None
        self.count = 0

    def add(self, src_label, ts, prio):
        self.count += 1
        self.priorities.add(prio)
        e = self.per_src.get(src_label)
        if e is None:
            self.per_src[src_label] = [1, ts, ts]
        else:
            e[0] += 1
            if ts is not None:
                e[1] = ts if e[1] is None else e[1]
                e[2] = ts


class LogChecker(object):
    """Checks one log. Feed lines with feed(), then call finish()."""

    def __init__(self, registry, opts=None, name='<log>'):
        self.registry = registry
        self.opts = opts or Options()
        self.name = name
        self.errors = collections.OrderedDict((k, 0) for k in ERROR_COUNTERS)
        self.notes = collections.OrderedDict((k, 0) for k in NOTE_COUNTERS)
        self.details = collections.defaultdict(list)
        self.states = {}
        self.types = {}
        self.lines = 0
        self.frames = 0
        self.dronecan_frames = 0
        self.transfers = 0
        self.first_ts = None
        self.last_ts = None
        self.finished = False

    # -- counters
    def _count(self, table, key, lineno, msg):
        table[key] += 1
        if msg is not None and len(self.details[key]) < self.opts.details:
            self.details[key].append('line %s: %s' % (lineno, msg) if lineno else msg)

    def error(self, key, lineno=None, msg=None):
        self._count(self.errors, key, lineno, msg)

    def note(self, key, lineno=None, msg=None):
        self._count(self.notes, key, lineno, msg)

    def error_total(self):
        return sum(self.errors.values())

    # -- input
    def feed_text(self, text):
        """Convenience for tests: a whole log as one string."""
        lines = text.split('\n')
        for i, line in enumerate(lines[:-1], 1):
            self.feed(i, line)
        if lines[-1]:
            self.feed(len(lines), lines[-1], partial=True)
        return self.finish()

    def feed(self, lineno, line, partial=False):
        self.lines += 1
        if not line.strip():
            return
        frame = parse_line(lineno, line)
        if partial:
            # A last line without a newline is what `head -c` leaves: not checked.
            self.note('partial_line', lineno, 'ignored: %r' % line[:60])
            return
        if frame is None:
            self.error('unparsable', lineno, repr(line[:80]))
            return
        self.frames += 1
        if self.last_ts is not None and frame.ts < self.last_ts:
            self.note('ts_backwards', lineno, '%.6f after %.6f' % (frame.ts, self.last_ts))
        if self.first_ts is None:
            self.first_ts = frame.ts
        self.last_ts = frame.ts if self.last_ts is None else max(self.last_ts, frame.ts)
        if frame.kind == 'error':
            self.note('err_frames', lineno, 'error frame %08X' % frame.can_id)
            return
        if not frame.extended:
            self.note('std_frames', lineno, 'ID %03X' % frame.can_id)
            return
        if frame.kind == 'rtr':
            self.note('rtr', lineno, 'ID %08X' % frame.can_id)
            return
        if frame.kind == 'fd':
            self.note('fd', lineno, 'ID %08X, %d bytes' % (frame.can_id, len(frame.data)))
            return
        self.dronecan_frames += 1
        self._frame(frame)

    # -- transport layer
    def _type_of(self, cid):
        if cid.service:
            return self.registry.service(cid.dtid)
        return self.registry.message(cid.dtid)

    def _frame(self, fr):
        cid = CanId(fr.can_id)
        ln = fr.lineno
        if not fr.data:
            self.error('bad_frame', ln, 'empty frame (no tail byte), ID %08X' % fr.can_id)
            return
        sot, eot, toggle, tid = parse_tail(fr.data[-1])
        body = fr.data[:-1]
        dtype = self._type_of(cid)
        if dtype is None:
            what = '%s %d' % ('service' if cid.service else 'message', cid.dtid)
            if cid.anonymous:
                what = 'anonymous message (ID bits %d)' % cid.dtid
            if self.opts.allow_unknown:
                self.note('unknown_type_allowed', ln, what)
            else:
                self.error('unknown_type', ln, 'unknown data type: ' + what)

        if cid.anonymous:
            if not (sot and eot):
                self.error('bad_frame', ln, 'anonymous transfer must be single-frame')
                return
            if toggle:
                self.error('toggle', ln, 'single-frame transfer with toggle 1')
                return
            self.note('anonymous')
            self._deliver(cid, dtype, body, fr, ln)
            return
        if cid.service and (cid.src == 0 or cid.dst == 0):
            self.error('bad_frame', ln, 'service frame with node ID 0 (src %d, dst %d)' % (cid.src, cid.dst))
            return

        key = (fr.iface, cid.service, cid.dtid, cid.request, cid.src, cid.dst)
        st = self.states.get(key)
        if st is None:
            st = self.states[key] = RxState()
        first_of_key = st.frames == 0
        st.frames += 1
        ts = fr.ts

        if st.open and st.last_ts is not None and ts - st.last_ts > TRANSFER_TIMEOUT_S:
            self.error('incomplete', st.start_line, 'transfer (TID %d) never finished (timed out)' % st.tid)
            st.open = False

        if sot:
            if st.open:
                self.error('incomplete', st.start_line,
                           'transfer (TID %d) never finished: new start at line %d' % (st.tid, ln))
                st.open = False
            st.dead_tids = ()
            if st.prev_tid is not None:
                within = st.prev_ts is None or ts - st.prev_ts <= TRANSFER_TIMEOUT_S
                d = (tid - st.prev_tid) % 32
                if within and d == 0:
                    self.error('tid', ln, 'transfer ID %d repeated' % tid)
                elif within and d != 1:
                    self.note('tid_gap', ln, 'transfer ID %d after %d' % (tid, st.prev_tid))
            st.prev_tid, st.prev_ts = tid, ts
            if toggle:
                self.error('toggle', ln, 'first frame with toggle 1')
                st.dead_tids = (tid,)
                return
            if eot:
                self._deliver(cid, dtype, body, fr, ln)
                return
            if len(fr.data) != CLASSIC_FRAME_BYTES:
                self.error('bad_frame', ln, 'first frame of a multi-frame transfer has %d bytes, not 8'
                           % len(fr.data))
                st.dead_tids = (tid,)
                return
            st.open = True
            st.tid = tid
            st.toggle = 1
            st.buf = bytearray(body)
            st.start_line, st.start_ts, st.last_ts = ln, ts, ts
            return

        # continuation frame
        if not st.open:
            if tid in st.dead_tids:
                return
            st.dead_tids = (tid,)
            if first_of_key:
                self.note('truncated_start', ln, 'log begins inside a transfer (TID %d)' % tid)
            else:
                self.error('missed_start', ln, 'frame (TID %d) without a start frame' % tid)
            return
        if tid != st.tid:
            self.error('tid', ln, 'transfer ID %d inside a transfer with ID %d (started line %d)'
                       % (tid, st.tid, st.start_line))
            st.open = False
            st.dead_tids = (st.tid, tid)
            return
        if toggle != st.toggle:
            self.error('toggle', ln, 'toggle %d, expected %d (transfer started line %d)'
                       % (toggle, st.toggle, st.start_line))
            st.open = False
            st.dead_tids = (tid,)
            return
        if not eot and len(fr.data) != CLASSIC_FRAME_BYTES:
            self.error('bad_frame', ln, 'middle frame has %d bytes, not 8' % len(fr.data))
            st.open = False
            st.dead_tids = (tid,)
            return
        st.buf += body
        st.toggle ^= 1
        st.last_ts = ts
        if not eot:
            return
        st.open = False
        buf = st.buf
        st.buf = None
        received = buf[0] | (buf[1] << 8)
        payload = buf[2:]
        if len(payload) <= 7:
            self.note('multi_small', ln, '%d-byte payload sent as a multi-frame transfer' % len(payload))
        if dtype is not None:
            expected = transfer_crc(dtype.signature, payload)
            if expected != received:
                self.error('crc', st.start_line, '%s: transfer CRC 0x%04X, expected 0x%04X' % (
                    dtype.full_name, received, expected))
                return
        self._deliver(cid, dtype, payload, fr, st.start_line, start_ts=st.start_ts)

    # -- presentation layer
    def _deliver(self, cid, dtype, payload, fr, ln, start_ts=None):
        self.transfers += 1
        ts = fr.ts if start_ts is None else start_ts
        if cid.service:
            self.note('services')
            kind = 'request' if cid.request else 'response'
            tkey = ('srv', cid.dtid, kind)
            ident = 'srv %d %s' % (cid.dtid, kind)
            src_label = '%d->%d' % (cid.src, cid.dst)
        else:
            if cid.anonymous and dtype is None:
                tkey, ident = ('anon', cid.dtid), 'anon %d' % cid.dtid
            else:
                tkey, ident = ('msg', cid.dtid), str(cid.dtid)
            src_label = 'anon' if cid.anonymous else str(cid.src)
        stats = self.types.get(tkey)
        if stats is None:
            name = dtype.full_name if dtype is not None else '(unknown)'
            if cid.service:
                name += ' ' + ('request' if cid.request else 'response')
            stats = self.types[tkey] = TypeStats(name, ident, dtype)
        stats.add(src_label, ts, cid.priority)

        example = None
        s = dtype.struct_for(cid.request is not False) if dtype is not None else None
        if dtype is None or s is None:
            if dtype is not None:
                limit = dtype.max_bits(cid.request is not False)
                if limit is not None and len(payload) > (limit + 7) // 8:
                    self.error('length', ln, '%s: %d bytes, at most %d' % (
                        dtype.full_name, len(payload), (limit + 7) // 8))
            example = 'payload ' + (' '.join('%02X' % b for b in payload) or '(empty)')
        else:
            try:
                values, problems = decode_struct(s, payload)
            except PayloadError as e:
                msg = '%s: %s' % (dtype.full_name, e.msg)
                if s.is_fixed_size():
                    msg += ' (fixed size %d bytes)' % ((s.max_bits() + 7) // 8)
                self.error(e.counter, ln, msg)
                return
            problems += check_values(dtype, values, self.opts)
            for counter, msg in problems:
                if counter in self.errors:
                    self.error(counter, ln, msg)
                else:
                    self.note(counter, ln, msg)
            example = format_values(values)
        if stats.example is None:
            src = 'src ' + src_label
            stats.example = 'line %d, %s, prio %d, TID %d%s: %s' % (
                ln, src, cid.priority, fr.data[-1] & 0x1F,
                '' if ts is None else ', t=%.6f' % ts, example)

    def finish(self):
        if self.finished:
            return self
        self.finished = True
        for key in sorted(self.states, key=lambda k: tuple(str(x) for x in k)):
            st = self.states[key]
            if not st.open:
                continue
            if (self.last_ts is not None and st.last_ts is not None
                    and self.last_ts - st.last_ts > TRANSFER_TIMEOUT_S):
                self.error('incomplete', st.start_line, 'transfer (TID %d) never finished' % st.tid)
            else:
                self.note('truncated_end', st.start_line, 'transfer (TID %d) cut by the end of the log'
                          % st.tid)
            st.open = False
        for t in self.opts.require:
            if not any(s.dtype is t for s in self.types.values()):
                self.error('required_missing', None, '%s (%d) not found' % (t.full_name, t.dtid))
        return self

    # -- queries (for tests and the report)
    def decoded(self, full_name):
        """Stats of a type by full name (None if no transfer)."""
        for s in self.types.values():
            if s.dtype is not None and s.dtype.full_name == full_name:
                return s
        return None

    def report(self, out, quiet=False):
        errs = self.error_total()
        if quiet:
            if errs:
                out.write('%s: %d error(s): %s\n' % (self.name, errs, ', '.join(
                    '%s %d' % (ERROR_COUNTERS[k], v) for k, v in self.errors.items() if v)))
            return
        span = None
        if self.first_ts is not None and self.last_ts is not None:
            span = self.last_ts - self.first_ts
        out.write('== %s: %d lines, %d frames (%d DroneCAN), %d transfers%s\n' % (
            self.name, self.lines, self.frames, self.dronecan_frames, self.transfers,
            '' if span is None else ', %.3f s' % span))
        if self.types:
            out.write('transfers:\n')
            for key in sorted(self.types, key=lambda k: tuple(str(x).zfill(6) for x in k)):
                s = self.types[key]
                parts = []
                for src, (n, t0, t1) in s.per_src.items():
                    rate = ''
                    if n > 1 and t0 is not None and t1 is not None and t1 > t0:
                        rate = ' @ %.4g Hz' % ((n - 1) / (t1 - t0))
                    parts.append('src %s: %d%s' % (src, n, rate))
                out.write('  %-10s %-44s %s; prio %s\n' % (
                    s.ident, s.name, ', '.join(parts),
                    ','.join(str(p) for p in sorted(s.priorities))))
            out.write('first of each type:\n')
            for key in sorted(self.types, key=lambda k: tuple(str(x).zfill(6) for x in k)):
                s = self.types[key]
                out.write('  %s: %s\n' % (s.name, s.example))
        notes = [(k, v) for k, v in self.notes.items() if v]
        if notes:
            out.write('notes:\n')
            for k, v in notes:
                out.write('  %-60s %d\n' % (NOTE_COUNTERS[k], v))
                for d in self.details.get(k, [])[:1]:
                    out.write('      %s\n' % d)
        out.write('errors: %s\n' % (errs if errs else 'none'))
        for k, v in self.errors.items():
            if v:
                out.write('  %-60s %d\n' % (ERROR_COUNTERS[k], v))
                for d in self.details.get(k, []):
                    out.write('      %s\n' % d)
        out.write('result: %s\n' % ('FAIL' if errs else 'OK'))


def check_stream(registry, opts, name, stream):
    """Check a binary stream of candump lines; returns the finished LogChecker."""
    chk = LogChecker(registry, opts, name)
    lineno = 0
    for raw in stream:
        lineno += 1
        partial = not raw.endswith(b'\n')
        line = raw.decode('latin-1').rstrip('\r\n')
        chk.feed(lineno, line, partial=partial)
    return chk.finish()


# ============================================================================ command line

def main(argv=None):
    ap = argparse.ArgumentParser(
        prog='check_candump.py',
        description='Check that candump logs (candump -L format) of a DroneCAN (UAVCAN v0) bus '
                    'are well-formed: frame IDs, tail bytes, multi-frame reassembly, transfer CRC, '
                    'payload decoding and value checks. Exit 0: no errors; 1: errors; 2: usage.')
    ap.add_argument('logs', nargs='*', metavar='LOG', help="candump log file ('-' = stdin)")
    ap.add_argument('--dsdl', metavar='DIR', action='append',
                    help='DSDL root with our own types (default: tools/dsdl of this repository); '
                         'may be repeated')
    ap.add_argument('--require', metavar='TYPE[,TYPE...]', action='append', default=[],
                    help='the absence of these types (full name, short name or message ID) is an error')
    ap.add_argument('--quiet', '-q', action='store_true',
                    help='print nothing but a one-line summary of each file with errors')
    ap.add_argument('--allow-unknown', action='store_true',
                    help='frames of unknown data types are a note, not an error')
    ap.add_argument('--esc-count', type=int, default=4, metavar='N',
                    help='ESC Status esc_index must be in 0..N-1 (default 4)')
    ap.add_argument('--details', type=int, default=3, metavar='N',
                    help='show the first N occurrences of each error (default 3)')
    ap.add_argument('--list-types', action='store_true',
                    help='list the known data types with their signatures and exit')
    args = ap.parse_args(argv)

    try:
        registry = make_registry(args.dsdl)
    except OSError as e:
        ap.error(str(e))
    if not args.quiet:
        for w in registry.warnings:
            sys.stderr.write('check_candump: warning: %s\n' % w)

    if args.list_types:
        for t in registry.all():
            sizes = [t.max_bits(True)] if not t.service else [t.max_bits(True), t.max_bits(False)]
            sys.stdout.write('%-8s %-45s 0x%016X seed 0x%04X max bits %s  (%s)\n' % (
                ('srv ' if t.service else '') + str(t.dtid), t.full_name, t.signature,
                crc_seed(t.signature), '/'.join(str(s) for s in sizes), t.origin))
        return 0
    if not args.logs:
        ap.error('no log files given')
    if args.esc_count < 1:
        ap.error('--esc-count must be >= 1')

    required = []
    for spec in args.require:
        for name in [s.strip() for s in spec.split(',') if s.strip()]:
            t = registry.lookup(name)
            if t is None:
                ap.error('--require: unknown data type %r' % name)
            required.append(t)
    for path in args.logs:
        if path != '-' and not os.path.isfile(path):
            ap.error('%s: no such file' % path)

    opts = Options(args.allow_unknown, args.esc_count, max(args.details, 0), required)
    total_errors = 0
    failed = 0
    for path in args.logs:
        try:
            if path == '-':
                chk = check_stream(registry, opts, '<stdin>', sys.stdin.buffer)
            else:
                with open(path, 'rb') as f:
                    chk = check_stream(registry, opts, path, f)
        except (OSError, IOError) as e:
            sys.stderr.write('check_candump: %s: %s\n' % (path, e))
            return 2
        chk.report(sys.stdout, args.quiet)
        n = chk.error_total()
        total_errors += n
        failed += 1 if n else 0
    if len(args.logs) > 1 and not args.quiet:
        sys.stdout.write('%d files, %d with errors, %d errors in all\n' % (
            len(args.logs), failed, total_errors))
    return 1 if total_errors else 0


if __name__ == '__main__':
    sys.exit(main())
