#!/usr/bin/env python3
"""Compares two trajectory.csv files column by column: the same header, the same times, the same
flags, the wrench U1..U3 within U_TOLERANCE and every other column within TOLERANCE (absolute).
Prints the largest difference per column; exit status 0 when within, 1 when not.

usage: compare_trajectory_csv.py A.csv B.csv TOLERANCE [U_TOLERANCE (default TOLERANCE)]
"""
import csv
import sys


def read(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], [[float(c) for c in r] for r in rows[1:]]


def main():
    a_path, b_path, tol = sys.argv[1], sys.argv[2], float(sys.argv[3])
    u_tol = float(sys.argv[4]) if len(sys.argv) > 4 else tol
    head_a, a = read(a_path)
    head_b, b = read(b_path)
    if head_a != head_b:
        print(f"headers differ:\n  {head_a}\n  {head_b}")
        return 1
    if len(a) != len(b) or not a:
        print(f"row counts differ or are zero: {len(a)} and {len(b)}")
        return 1
    ok = True
    for j, name in enumerate(head_a):
        worst, at = max((abs(ra[j] - rb[j]), ra[0]) for ra, rb in zip(a, b))
        exact = name in ("t", "flags")
        bad = worst != 0.0 if exact else not worst <= (u_tol if name.startswith("U") else tol)
        ok = ok and not bad
        where = f" (t = {at:g} s)" if worst > 0 else ""
        print(f"{name:8s} largest difference {worst:.3g}{where}{'  <-- too large' if bad else ''}")
    print(f"{len(a)} rows; {'within' if ok else 'NOT within'} {tol:g} (U: {u_tol:g}; t and flags exactly)")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
