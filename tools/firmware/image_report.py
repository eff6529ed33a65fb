#!/usr/bin/env python3
"""Flash, RAM and the deepest stack of a Cortex-M image, against the chip's limits.

    image_report.py IMAGE.elf --flash BYTES --ram BYTES --callgraph-dir DIR [--check]

Flash is every section loaded into flash (.isr_vector, .text, .ARM.*, .init_array, the .data
initialisers); RAM is .stack + .data + .bss + .noinit. The stack bound is static, from GCC's
-fcallgraph-info=su files (.ci) under DIR: the deepest path from the reset handler through main,
plus every interrupt handler's deepest path, as if all of them nested at once, plus an exception
frame for each (104 bytes: the Cortex-M4F's frame with the FPU registers). Handlers the image does
not define (the vector table's weak branches to the fault handler) count as the fault handler. That is an upper bound:
handlers of one priority cannot nest. Calls through a pointer (the virtual CanPort, ByteStream
and Clock methods) are taken as the deepest of the image's functions of those names; library
functions without call-graph data (memcpy, memset, ...) as the stated 64 bytes each. With --check,
exit 1 if flash, RAM or the stack bound is over its limit. Standard library only.
"""
import argparse
import glob
import os
import re
import subprocess
import sys

EXCEPTION_FRAME = 104
UNKNOWN_FRAME = 64
INDIRECT_NAMES = re.compile(r"::(send|receive|stats|now_us|read|write)\(")
HANDLER = re.compile(r"^(Reset_Handler|[A-Z][A-Za-z0-9_]*_IRQHandler|quv_fault_entry)$")


def run(*cmd):
    return subprocess.run(cmd, check=True, capture_output=True, text=True).stdout


def sections(elf, tool_prefix):
    out = {}
    for line in run(tool_prefix + "size", "-A", "-d", elf).splitlines():
        parts = line.split()
        if len(parts) == 3 and parts[0].startswith("."):
            out[parts[0]] = int(parts[1])
    return out


def image_functions(elf, tool_prefix):
    """Mangled and demangled names of the functions linked into the image."""
    mangled = set()
    for line in run(tool_prefix + "nm", "--defined-only", elf).splitlines():
        parts = line.split()
        if len(parts) == 3 and parts[1] in "tTwW":
            mangled.add(parts[2])
    return mangled


def symbol(title):
    # A function with internal linkage is titled "file:symbol"; symbols themselves have no ':'.
    return title.rsplit(":", 1)[-1]


LTRANS = re.compile(r"([^/\\]+)\.elf\.ltrans\d+\.ltrans\.ci$")


def image_of(path):
    """The CMake target whose objects hold this .ci file (its CMakeFiles/<target>.dir), or for the
    code of a link-time optimised image the image itself (<image>.elf.ltrans<N>.ltrans.ci), or None."""
    m = LTRANS.search(path)
    if m:
        return m.group(1)
    m = re.search(r"CMakeFiles[/\\]([^/\\]+)\.dir[/\\]", path)
    return m.group(1) if m else None


def read_callgraphs(directory, image):
    """The call graphs of the build's objects, less those of the other executables: every image
    has its own main and interrupt handlers, and a graph merged across images would take the
    deepest main of them all (the board's handlers counted in the QEMU image)."""
    frames, edges, labels = {}, {}, {}
    node = re.compile(r'node: \{ title: "([^"]+)" label: "([^"]*)"')
    edge = re.compile(r'edge: \{ sourcename: "([^"]+)" targetname: "([^"]+)"')
    paths = glob.glob(os.path.join(directory, "**", "*.ci"), recursive=True)
    # A link-time optimised image has its whole call graph in its own files; reading only those
    # also keeps out the files of an image being linked beside it (a parallel build).
    own = [p for p in paths if LTRANS.search(p) and image_of(p) == image]
    if own:
        paths = own
    defines_main = set()
    for path in paths:
        with open(path, errors="replace") as f:
            if re.search(r'node: \{ title: "main"', f.read()):
                defines_main.add(image_of(path))
    for path in paths:
        owner = image_of(path)
        if owner in defines_main and owner != image:
            continue
        with open(path, errors="replace") as f:
            for line in f:
                m = node.search(line)
                if m:
                    title, label = symbol(m.group(1)), m.group(2)
                    size = re.search(r"\\n(\d+) bytes", label)
                    if size:
                        frames[title] = max(frames.get(title, 0), int(size.group(1)))
                    labels[title] = label.split("\\n")[0]
                    continue
                m = edge.search(line)
                if m:
                    edges.setdefault(symbol(m.group(1)), set()).add(symbol(m.group(2)))
    return frames, edges, labels


def deepest(root, frames, edges, indirect_targets, memo, stack, notes):
    if root in memo:
        return memo[root]
    if root in stack:
        notes.add("recursion through " + root + " (its depth counted once)")
        return 0
    stack.add(root)
    if root == "__indirect_call":
        below = max((deepest(t, frames, edges, indirect_targets, memo, stack, notes) for t in indirect_targets), default=0)
        own = 0
    else:
        own = frames.get(root, UNKNOWN_FRAME)
        below = max((deepest(t, frames, edges, indirect_targets, memo, stack, notes) for t in edges.get(root, ())), default=0)
    stack.discard(root)
    memo[root] = own + below
    return memo[root]


def main():
    ap = argparse.ArgumentParser(description="flash, RAM and stack of a Cortex-M image")
    ap.add_argument("elf")
    ap.add_argument("--flash", type=int, required=True, help="the chip's flash, bytes")
    ap.add_argument("--ram", type=int, required=True, help="the RAM the image may use, bytes")
    ap.add_argument("--callgraph-dir", required=True, help="where the .ci files of its objects are")
    ap.add_argument("--tool-prefix", default="arm-none-eabi-")
    ap.add_argument("--check", action="store_true")
    args = ap.parse_args()

    s = sections(args.elf, args.tool_prefix)
    flash = sum(s.get(k, 0) for k in (".isr_vector", ".text", ".ARM.extab", ".ARM.exidx", ".init_array", ".data"))
    stack_size = s.get(".stack", 0)
    ram = stack_size + sum(s.get(k, 0) for k in (".data", ".bss", ".noinit"))

    linked = image_functions(args.elf, args.tool_prefix)
    image = os.path.splitext(os.path.basename(args.elf))[0]
    frames, edges, labels = read_callgraphs(args.callgraph_dir, image)
    indirect = [t for t in linked if t in labels and INDIRECT_NAMES.search(labels[t])]
    memo, notes = {}, set()
    thread = deepest("main", frames, edges, indirect, memo, set(), notes) + frames.get("Reset_Handler", UNKNOWN_FRAME)
    handlers = sorted(t for t in linked if HANDLER.match(t) and t != "Reset_Handler" and t in frames)
    # A handler the image does not define is the vector table's naked branch to the fault handler:
    # no frame, no call in the call graph. It is counted once, as the fault handler.
    handler_depths = [(h, deepest(h, frames, edges, indirect, memo, set(), notes) + EXCEPTION_FRAME) for h in handlers
                      if h == "quv_fault_entry" or frames.get(h, 0) > 0 or edges.get(h)]
    bound = thread + sum(d for _, d in handler_depths)

    name = os.path.basename(args.elf)
    print(f"{name}: flash {flash:,} of {args.flash:,} bytes ({100.0 * flash / args.flash:.1f} %), "
          f"RAM {ram:,} of {args.ram:,} bytes ({100.0 * ram / args.ram:.1f} %, of it the stack {stack_size:,})")
    print(f"{name}: deepest stack, static bound {bound:,} of {stack_size:,} bytes: main {thread:,}"
          + "".join(f", {h} {d:,}" for h, d in handler_depths))
    for n in sorted(notes):
        print(f"{name}: note: {n}")
    over = flash > args.flash or ram > args.ram or bound > stack_size
    if over:
        print(f"{name}: OVER THE LIMIT", file=sys.stderr)
    return 1 if (over and args.check) else 0


if __name__ == "__main__":
    sys.exit(main())
