#!/usr/bin/env python3
"""Writes the elastic C3D4 (or C3D8R) deck that bench/run-benchmarks gives to both cleave and
CalculiX.

usage: make_c3d4_deck.py OUT.inp N INCREMENTS [ccx|abaqus] [C3D4|C3D8R] [DT]
A box of N^3 unit cubes (mm), six C3D4 each (or one C3D8R), steel, face x = 0 fixed, a load on
face x = N; DT (default 1e-8 s) the increment;
*DYNAMIC, EXPLICIT over INCREMENTS increments of DT = 1e-8 s. The two dialects differ only
in how the increment is fixed: Abaqus/cleave take DIRECT USER CONTROL; ccx 2.20 always takes
its own stable increment (1.0008e-8 s for this mesh, printed as "SELECTED time increment"),
so the same period gives it the same number of increments. The cleave dialect asks for one
field and one history output at the end of the step (ccx writes none).
"""
import sys

out, n, incs = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
dialect = sys.argv[4] if len(sys.argv) > 4 else "abaqus"
etype = sys.argv[5].upper() if len(sys.argv) > 5 else "C3D4"
# s; C3D4: just below ccx's stable increment for the 1 mm steel tetrahedra; C3D8R: give ccx's
# own ("SELECTED time increment"), which run-benchmarks reads from a first ccx run
dt = float(sys.argv[6]) if len(sys.argv) > 6 else 1.0e-8


def nid(i, j, k):
    return 1 + (k * (n + 1) + j) * (n + 1) + i


paths = [(1, 3, 7), (1, 5, 7), (2, 3, 7), (2, 6, 7), (4, 5, 7), (4, 6, 7)]


def pos(b):
    return (b & 1, (b >> 1) & 1, (b >> 2) & 1)


lines = ["*HEADING", f"cleave benchmark: elastic {etype} box, fixed-increment explicit dynamics", "*NODE"]
for k in range(n + 1):
    for j in range(n + 1):
        for i in range(n + 1):
            lines.append(f"{nid(i, j, k)}, {i}., {j}., {k}.")
lines.append(f"*ELEMENT, TYPE={etype}, ELSET=ALL")
e = 1
for k in range(n):
    for j in range(n):
        for i in range(n):
            if etype == "C3D8R":
                ids = [nid(i + di, j + dj, k + dk) for dk in (0, 1)
                       for (di, dj) in ((0, 0), (1, 0), (1, 1), (0, 1))]
                lines.append(f"{e}, " + ", ".join(map(str, ids)))
                e += 1
                continue
            for p in paths:
                v = [0, *p]
                a, b, c, d = (pos(x) for x in v)
                u1 = [b[q] - a[q] for q in range(3)]
                u2 = [c[q] - a[q] for q in range(3)]
                u3 = [d[q] - a[q] for q in range(3)]
                det = (u1[0] * (u2[1] * u3[2] - u2[2] * u3[1]) - u1[1] * (u2[0] * u3[2] - u2[2] * u3[0])
                       + u1[2] * (u2[0] * u3[1] - u2[1] * u3[0]))
                if det < 0:
                    v[1], v[2] = v[2], v[1]
                ids = [nid(i + (x & 1), j + ((x >> 1) & 1), k + ((x >> 2) & 1)) for x in v]
                lines.append(f"{e}, " + ", ".join(map(str, ids)))
                e += 1


def nset(name, pred):
    lines.append(f"*NSET, NSET={name}")
    ids = [nid(i, j, k) for k in range(n + 1) for j in range(n + 1) for i in range(n + 1) if pred(i, j, k)]
    for s in range(0, len(ids), 16):
        lines.append(", ".join(map(str, ids[s:s + 16])))


nset("X0", lambda i, j, k: i == 0)
nset("X1", lambda i, j, k: i == n)
direct = "" if dialect == "ccx" else ", DIRECT USER CONTROL"
lines += [
    "*MATERIAL, NAME=STEEL", "*ELASTIC", "210000., 0.3", "*DENSITY", "7.8e-9",
    "*SOLID SECTION, ELSET=ALL, MATERIAL=STEEL", "",
    "*STEP, INC=10000000", f"*DYNAMIC, EXPLICIT{direct}", f"{dt:.6e}, {dt * incs:.6e}",
    "*BOUNDARY", "X0, 1, 3, 0.", "*CLOAD", "X1, 1, 1.",
]
if dialect != "ccx":
    # Output once, at the end: without requests the default intervals (Abaqus/Explicit's 20
    # field and 200 history ones) would shorten the increments of the short run.
    lines += ["*OUTPUT, FIELD, NUMBER INTERVAL=1", "*NODE OUTPUT", "U",
              "*OUTPUT, HISTORY, NUMBER INTERVAL=1", "*ENERGY OUTPUT", "ALLKE"]
lines += ["*END STEP"]
with open(out, "w") as f:
    f.write("\n".join(lines) + "\n")
