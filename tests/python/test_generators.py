#!/usr/bin/python3
"""The specimen generators, run on coarse meshes: meshio reads every deck with the expected
element types, areas/volumes and named sets; the fissure angle measured back from the
fissure's boundary nodes matches --angle; a second run is byte-identical; the delamination
row is zero-thickness, oriented and covers exactly the bonded length; and, where CLEAVE_BIN
has the commands, `cleave insert-cohesive` and `cleave check` accept the decks."""
import math
import tempfile
import unittest
from pathlib import Path

import numpy as np

import helpers
import cleavedeck as cd

TMP = tempfile.TemporaryDirectory(prefix="cleave-gen-test-")
_count = [0]


def gen(tool, *args):
    """Runs a generator into a fresh file; returns (path, text, meshio mesh)."""
    _count[0] += 1
    out = Path(TMP.name) / f"{tool}-{_count[0]}.inp"
    helpers.run_tool(tool, "--output", out, *args)
    return out, out.read_text(), helpers.read_inp(out)


def gen_raw(tool, *args):
    """As gen, without meshio (whose Abaqus reader lacks CPS4I, CPE4R, ...): (path, text)."""
    _count[0] += 1
    out = Path(TMP.name) / f"{tool}-{_count[0]}.inp"
    helpers.run_tool(tool, "--output", out, *args)
    return out, out.read_text()


def contains(tc, text, needle):
    """assertIn that prints the missing snippet only, not the whole deck."""
    tc.assertTrue(needle in text, f"deck lacks:\n{needle}")


def measure(m, kind):
    """Total area (triangles) or volume (tetrahedra) of the bulk cells, from the mesh."""
    for c in m.cells:
        if c.type == kind == "triangle":
            p = m.points[c.data][:, :, :2]
            a, b = p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]
            s = 0.5 * (a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0])
            assert np.all(s > 0), "triangle with non-positive area"
            return s.sum()
        if c.type == kind == "tetra":
            p = m.points[c.data]
            v = np.einsum("ij,ij->i", np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]), p[:, 3] - p[:, 0]) / 6
            assert np.all(v > 0), "tetrahedron with non-positive volume"
            return v.sum()
    raise AssertionError(f"no {kind} cells")


def pset(m, name):
    return m.points[m.point_sets[name]]


def check_deck(tc, path, m):
    """`cleave check --json` agrees with meshio's counts (when CLEAVE_BIN has check)."""
    if not helpers.cleave_has("check"):
        return
    r = cd.run_check(path, helpers.cleave_bin())
    tc.assertFalse(r["errors"], f"cleave check {path}: {r['errors']}")
    tc.assertFalse(r["unsupported"], f"cleave check {path}: {r['unsupported']}")
    tc.assertEqual(r["nodes"], m.points.shape[0])
    tc.assertEqual(sum(r["elements"].values()), sum(len(c.data) for c in m.cells))
    for name, idx in m.point_sets.items():
        tc.assertEqual(r["node_sets"][name], len(idx))


class FissuredRock(unittest.TestCase):
    COARSE = ("--size", 5, "--fissure-size", 1.0, "--tip-size", 0.5, "--no-cohesive")

    def test_angle_measured_back(self):
        for angle in (0.0, 30.0, 45.0, 72.5, 90.0):
            with self.subTest(angle=angle):
                path, text, m = gen("gen-fissured-rock", "--angle", angle, *self.COARSE)
                self.assertEqual([c.type for c in m.cells], ["triangle"])
                contains(self, text, "*ELEMENT, TYPE=CPS3")
                p = pset(m, "FISSURE")[:, :2]
                q = p - p.mean(axis=0)
                w, v = np.linalg.eigh(q.T @ q)
                axis = v[:, np.argmax(w)]
                measured = math.degrees(math.atan2(axis[1], axis[0])) % 180.0
                diff = min(abs(measured - angle), 180.0 - abs(measured - angle))
                self.assertLess(diff, 0.05, f"measured {measured} for --angle {angle}")
                s, n = q @ axis, q @ np.array([-axis[1], axis[0]])
                self.assertAlmostEqual(s.max() - s.min(), 20.0, places=9)
                self.assertAlmostEqual(n.max() - n.min(), 0.4, places=9)
                self.assertAlmostEqual(measure(m, "triangle"), 50 * 100 - 20 * 0.4, places=6)
                check_deck(self, path, m)

    def test_size_options(self):
        _, _, m = gen("gen-fissured-rock", "--angle", 45, *self.COARSE)
        tri = m.cells[0].data
        p = m.points[tri][:, :, :2]
        h = np.mean([np.linalg.norm(p[:, i] - p[:, (i + 1) % 3], axis=1) for i in range(3)], axis=0)
        c = p.mean(axis=1)
        u = np.array([np.cos(np.pi / 4), np.sin(np.pi / 4)])
        tips = [np.array([25.0, 50.0]) + s * 10.0 * u for s in (1, -1)]
        near_tip = np.min([np.linalg.norm(c - t, axis=1) for t in tips], axis=0) < 0.6
        far = np.min(np.abs(np.stack([c[:, 0], 50 - c[:, 0], c[:, 1], 100 - c[:, 1]])), axis=0) < 3.0
        self.assertLess(h[near_tip].mean(), 0.75)            # --tip-size 0.5
        self.assertGreater(h[far].mean(), 3.5)               # --size 5 at the edges

    def test_sets_loading_outputs(self):
        path, text, m = gen("gen-fissured-rock", "--angle", 60, *self.COARSE)
        self.assertTrue(np.allclose(pset(m, "TOP")[:, 1], 100.0))
        self.assertTrue(np.allclose(pset(m, "BOTTOM")[:, 1], 0.0))
        self.assertEqual(pset(m, "GAUGE_TOP").tolist(), [[25.0, 100.0]])
        self.assertEqual(len(m.point_sets["TOP"]), 11)          # 50 mm / size 5 + 1
        for s in ("*DYNAMIC, EXPLICIT\n, 0.001\n",
                  "*AMPLITUDE, NAME=SMOOTH, DEFINITION=SMOOTH STEP\n0.0, 0.0, 0.001, 1.0\n",
                  "*BOUNDARY, AMPLITUDE=SMOOTH\nTOP, 2, 2, -1.0\n",
                  "*NODE OUTPUT, NSET=TOP\nRF2, U2\n", "*ENERGY OUTPUT\n"):
            contains(self, text, s)
        self.assertNotIn("COHESIVE", text.split("** options")[1])   # --no-cohesive: no COH parts
        self.assertNotIn("*CONTACT", text)
        _, scaled, _ = gen("gen-fissured-rock", "--angle", 60, "--dt-scale", 0.6, *self.COARSE)
        contains(self, scaled, "*DYNAMIC, EXPLICIT, SCALE FACTOR=0.6\n, 0.001\n")
        r = helpers.run_tool("gen-fissured-rock", "--output", Path(TMP.name) / "y.inp",
                             "--dt-scale", 0, *self.COARSE, check=False)
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("SCALE FACTOR must be positive", r.stderr)

    def test_repeatable_and_variants(self):
        args = ("--angle", 30, *self.COARSE)
        a, b = gen("gen-fissured-rock", *args)[1], gen("gen-fissured-rock", *args)[1]
        self.assertEqual(a, b)
        _, text, m = gen("gen-fissured-rock", "--intact", "--plane-strain", "--contact", *self.COARSE)
        contains(self, text, "*ELEMENT, TYPE=CPE3")
        self.assertNotIn("FISSURE", m.point_sets)
        self.assertAlmostEqual(measure(m, "triangle"), 5000.0, places=6)
        contains(self, text, "*CONTACT INCLUSIONS, ALL EXTERIOR\n")
        contains(self, text, "*FRICTION\n0.5,\n")
        r = helpers.run_tool("gen-fissured-rock", "--output", Path(TMP.name) / "x.inp",
                             "--angle", 120, check=False)
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("0..90", r.stderr)

    @unittest.skipUnless(helpers.cleave_has("insert-cohesive"), "CLEAVE_BIN (the cleave binary) is missing or lacks insert-cohesive")
    def test_cohesive_everywhere(self):
        args = ("--angle", 45, "--size", 5, "--fissure-size", 2.0, "--tip-size", 1.0)
        _, _, bulk = gen("gen-fissured-rock", "--no-cohesive", *args)
        path, text, m = gen("gen-fissured-rock", *args)
        self.assertEqual(text, gen("gen-fissured-rock", *args)[1])
        tri = bulk.cells[0].data
        edges = np.sort(np.vstack([tri[:, [0, 1]], tri[:, [1, 2]], tri[:, [2, 0]]]), axis=1)
        _, counts = np.unique(edges, axis=0, return_counts=True)
        quads = [c.data for c in m.cells if c.type == "quad"]
        self.assertEqual(sum(len(q) for q in quads), int(np.sum(counts == 2)))
        self.assertEqual(sum(len(s) for s in m.cell_sets["COHESIVE"]), int(np.sum(counts == 2)))
        q = np.vstack(quads)
        self.assertTrue(np.allclose(m.points[q[:, 0]], m.points[q[:, 3]]))   # zero thickness
        contains(self, text, "*COHESIVE SECTION, ELSET=COHESIVE")
        contains(self, text, "*ELEMENT OUTPUT, ELSET=COHESIVE\nNDMG90, NDEL\n")
        self.assertTrue(np.allclose(pset(m, "TOP")[:, 1], 100.0))
        check_deck(self, path, m)


# A stand-in `cleave` for the generators' insertion path while the real command is not built:
# it splits every node per triangle and puts a COH2D4 on every interior edge (bottom face on
# the first triangle, normal into the second), keeping BULK and the node sets valid.
FAKE_CLEAVE = """#!/usr/bin/python3
import sys
sys.path.insert(0, TOOLS_DIR)
import numpy as np
import cleavedeck as cd
if sys.argv[1] == "help":
    print("commands: insert-cohesive")
    sys.exit(0)
assert sys.argv[1] == "insert-cohesive"
m = cd.read_mesh(sys.argv[2])
tri = m.blocks[0].connectivity
pos = {int(l): i for i, l in enumerate(m.node_labels)}
new = np.arange(1, tri.size + 1).reshape(tri.shape)          # own nodes per triangle
owner = {}
quads = []
for e, t in enumerate(tri):
    for a in range(3):
        p, q = int(t[a]), int(t[(a + 1) % 3])
        if (q, p) in owner:
            f, b = owner.pop((q, p))
            quads.append([new[f][(b + 1) % 3], new[f][b], new[e][(a + 1) % 3], new[e][a]])
        else:
            owner[(p, q)] = (e, a)
d = cd.Deck("inserted")
d.set_nodes(new.ravel(), m.coords[[pos[int(l)] for l in tri.ravel()]], 2)
d.add_elements(m.blocks[0].type, m.blocks[0].labels, new)
ne = int(m.blocks[0].labels.max())
d.add_elements("COH2D4", np.arange(ne + 1, ne + 1 + len(quads)), quads, elset="COHESIVE")
d.add_elset("BULK", m.blocks[0].labels)
for n, s in m.nsets.items():
    d.add_nset(n, new.ravel()[np.isin(tri.ravel(), s)])
d.write(sys.argv[3])
"""


class InsertionPipeline(unittest.TestCase):
    def test_with_stand_in_insertion(self):
        import os
        fake = Path(TMP.name) / "fake-cleave"
        fake.write_text(FAKE_CLEAVE.replace("TOOLS_DIR", repr(str(helpers.TOOLS))))
        fake.chmod(0o755)
        env = dict(os.environ, CLEAVE_BIN=str(fake))
        args = ("--size", 10, "--platen-width", 10)
        out = Path(TMP.name) / "disc-coh.inp"
        bulk = Path(TMP.name) / "disc-bulk.inp"
        for o, extra in ((out, ()), (bulk, ("--no-cohesive",))):
            r = helpers.subprocess.run(["/usr/bin/python3", str(helpers.TOOLS / "gen-brazilian-disc"),
                                        "--output", str(o), *map(str, args), *extra],
                                       env=env, capture_output=True, text=True, timeout=300)
            self.assertEqual(r.returncode, 0, r.stderr)
        m, b = helpers.read_inp(out), helpers.read_inp(bulk)
        tri = b.cells[0].data
        edges = np.sort(np.vstack([tri[:, [0, 1]], tri[:, [1, 2]], tri[:, [2, 0]]]), axis=1)
        interior = int(np.sum(np.unique(edges, axis=0, return_counts=True)[1] == 2))
        self.assertEqual([c.type for c in m.cells], ["triangle", "quad"])
        self.assertEqual(len(m.cells[1].data), interior)
        q = m.cells[1].data
        self.assertTrue(np.array_equal(m.points[q[:, 0]], m.points[q[:, 3]]))   # zero thickness
        self.assertEqual(m.points.shape[0], 3 * len(tri))
        self.assertEqual(sum(len(s) for s in m.cell_sets["COHESIVE"]), interior)
        top = m.point_sets["TOP"]
        self.assertTrue(np.allclose(m.points[top, 1], np.sqrt(25.0 ** 2 - 5.0 ** 2)))
        self.assertGreater(len(top), len(b.point_sets["TOP"]))         # duplicates included
        self.assertEqual(len(m.point_sets["GAUGE_CENTRE"]), 1)
        text = out.read_text()
        for s in ("*MATERIAL, NAME=COH\n*ELASTIC, TYPE=TRACTION\n40000.0, 40000.0, 40000.0\n",
                  "*SECTION CONTROLS, NAME=COH_CTRL, ELEMENT DELETION=YES, MAX DEGRADATION=0.99\n",
                  "*COHESIVE SECTION, ELSET=COHESIVE, MATERIAL=COH, RESPONSE=TRACTION SEPARATION, "
                  "CONTROLS=COH_CTRL, THICKNESS=SPECIFIED\n1.0, 25.0\n",
                  "*ELEMENT OUTPUT, ELSET=COHESIVE\nSDEG\n",
                  "*ELEMENT OUTPUT, ELSET=COHESIVE\nNDMG90, NDEL\n"):
            contains(self, text, s)
        r = helpers.subprocess.run(["/usr/bin/python3", str(helpers.TOOLS / "gen-brazilian-disc"),
                                    "--output", str(out), *map(str, args)],
                                   env=dict(os.environ, CLEAVE_BIN=str(Path(TMP.name) / "none")),
                                   capture_output=True, text=True, timeout=300)
        self.assertEqual(r.returncode, 2)
        self.assertIn("--no-cohesive", r.stderr)


class OtherSpecimens(unittest.TestCase):
    def test_brazilian_disc(self):
        path, text, m = gen("gen-brazilian-disc", "--size", 4, "--no-cohesive")
        r, w = 25.0, 2.5
        yt = math.sqrt(r * r - w * w)
        top = pset(m, "TOP")
        self.assertTrue(np.allclose(top[:, 1], yt))
        self.assertAlmostEqual(top[:, 0].min(), -w, places=9)
        self.assertAlmostEqual(top[:, 0].max(), w, places=9)
        self.assertEqual(pset(m, "GAUGE_CENTRE").tolist(), [[0.0, 0.0]])
        self.assertTrue(np.allclose(np.hypot(*m.points[:, :2].T).max(), r))
        seg = r * r * math.acos(yt / r) - w * yt             # area cut off by one flat
        self.assertAlmostEqual(measure(m, "triangle") / (math.pi * r * r - 2 * seg), 1.0, delta=0.01)
        contains(self, text, "*SOLID SECTION, ELSET=BULK, MATERIAL=ROCK\n25.0,\n")
        contains(self, text, "2P/(pi D t)")
        check_deck(self, path, m)

    def test_notched_specimen(self):
        path, text, m = gen("gen-notched-specimen", "--size", 8, "--no-cohesive")
        self.assertAlmostEqual(measure(m, "triangle"), 60 * 120 - 15 * 1.0, places=6)
        self.assertEqual(pset(m, "GAUGE_UPPER").tolist(), [[0.0, 60.5]])
        self.assertTrue(np.allclose(pset(m, "TOP")[:, 1], 120.0))
        check_deck(self, path, m)
        path, text, m = gen("gen-notched-specimen", "--dim", "3", "--size", 12, "--no-cohesive")
        contains(self, text, "*ELEMENT, TYPE=C3D4")
        contains(self, text, "*SOLID SECTION, ELSET=BULK, MATERIAL=ROCK\n,\n")
        self.assertNotIn("\n\n", text)
        self.assertAlmostEqual(measure(m, "tetra"), (60 * 120 - 15 * 1.0) * 20, places=5)
        self.assertTrue(np.allclose(pset(m, "FIX_X")[:, :2], [30.0, 0.0]))
        self.assertEqual(len(m.point_sets["FIX_Z"]), 1)
        check_deck(self, path, m)

    def test_three_point_bending(self):
        for dim, kind, size in ((2, "triangle", 25), (3, "tetra", 50)):
            with self.subTest(dim=dim):
                path, text, m = gen("gen-three-point-bending", "--dim", dim, "--size", size,
                                    "--no-cohesive")
                area = 550 * 150 - 25 * 5
                self.assertAlmostEqual(measure(m, kind), area * (150 if dim == 3 else 1), places=4)
                self.assertTrue(np.allclose(pset(m, "LOAD")[:, :2], [275.0, 150.0]))
                self.assertTrue(np.allclose(pset(m, "SUPPORT_LEFT")[:, :2], [25.0, 0.0]))
                self.assertTrue(np.allclose(pset(m, "SUPPORT_RIGHT")[:, :2], [525.0, 0.0]))
                self.assertEqual(len(m.point_sets["LOAD"]) > 1, dim == 3)   # a line in 3-D
                contains(self, text, "*BOUNDARY, AMPLITUDE=SMOOTH\nLOAD, 2, 2, -0.5\n")
                check_deck(self, path, m)
        _, text, m = gen("gen-three-point-bending", "--size", 25, "--notch-depth", 0, "--no-cohesive")
        self.assertAlmostEqual(measure(m, "triangle"), 550 * 150, places=6)
        self.assertNotIn("GAUGE_CMOD_LEFT", m.point_sets)


class Delamination(unittest.TestCase):
    def row(self, m, kind):
        return [c.data for c in m.cells if c.type == kind][0]

    def check_row_2d(self, m, text, L, h, a0, b):
        q = self.row(m, "quad")
        p = m.points
        self.assertTrue(np.array_equal(p[q[:, 0]], p[q[:, 3]]) and np.array_equal(p[q[:, 1]], p[q[:, 2]]))
        self.assertEqual(len(np.intersect1d(q[:, :2], q[:, 2:])), 0)      # nodes duplicated
        self.assertTrue(np.all(p[q[:, 1], 0] > p[q[:, 0], 0]))            # 1 -> 2 along +x
        self.assertTrue(np.allclose(p[q, 1], h))
        self.assertAlmostEqual(np.sum(p[q[:, 1], 0] - p[q[:, 0], 0]), L - a0, places=9)
        self.assertAlmostEqual(p[q[:, 0], 0].min(), a0, places=9)
        self.assertAlmostEqual(measure(m, "triangle"), L * 2 * h, places=6)
        contains(self, text, f"*COHESIVE SECTION, ELSET=COHESIVE, MATERIAL=INTERFACE, RESPONSE=TRACTION "
                      f"SEPARATION, THICKNESS=SPECIFIED\n1.0, {b!r}\n")

    def test_dcb_2d(self):
        path, text, m = gen("gen-delamination", "--size", 1.0)
        self.check_row_2d(m, text, 102.0, 1.56, 32.9, 25.4)
        self.assertEqual(pset(m, "LOAD").tolist(), [[0.0, 3.12]])
        contains(self, text, "*STATIC\n")
        contains(self, text, "*BOUNDARY\nLOAD_BOTTOM, 1, 2, 0.0\nLOAD, 1, 1, 0.0\nLOAD, 2, 2, 10.0\n")
        contains(self, text, "*NODE OUTPUT, NSET=LOAD\nRF2, U2\n")
        contains(self, text, "*ELASTIC, TYPE=ENGINEERING CONSTANTS\n122700.0, 10100.0, 10100.0, 0.25, 0.25, "
                      "0.45, 5500.0, 5500.0,\n3700.0\n")
        contains(self, text, "MIXED MODE BEHAVIOR=BK, POWER=2.284\n0.969, 1.719, 1.719\n")
        self.assertEqual(text, gen("gen-delamination", "--size", 1.0)[1])
        check_deck(self, path, m)

    def test_enf_mmb_explicit(self):
        path, text, m = gen("gen-delamination", "--specimen", "enf", "--size", 1.0, "--explicit")
        self.check_row_2d(m, text, 101.6, 1.56, 39.3, 25.4)
        self.assertEqual(pset(m, "LOAD").tolist(), [[50.8, 3.12]])
        crack = [c.data for c in m.cells if c.type == "quad"][1]        # the penalty row
        self.assertEqual(sum(len(s) for s in m.cell_sets["CRACK_FACES"]), len(crack))
        self.assertAlmostEqual(np.sum(m.points[crack[:, 1], 0] - m.points[crack[:, 0], 0]), 39.3, places=9)
        contains(self, text, "*MATERIAL, NAME=CRACK_PENALTY\n*ELASTIC, TYPE=TRACTION\n1000000.0, 0.0001, 0.0001\n")  # shear 1e-10 K: frictionless faces
        contains(self, text, "*DYNAMIC, EXPLICIT\n")
        contains(self, text, "*BOUNDARY, AMPLITUDE=SMOOTH\nLOAD, 2, 2, -5.0\n")
        check_deck(self, path, m)
        path, text, m = gen("gen-delamination", "--specimen", "mmb", "--size", 1.0)
        self.check_row_2d(m, text, 100.8, 2.25, 25.4, 25.4)
        c, L, P = 41.3, 50.4, 500.0
        contains(self, text, f"*CLOAD\nEND, 2, {P * c / L / 1!r}\nLOAD, 2, {-P * (c + L) / L / 1!r}\n")
        check_deck(self, path, m)

    def test_3d_row(self):
        path, text, m = gen("gen-delamination", "--dim", 3, "--preset", "compdam", "--size", 2.0)
        w = self.row(m, "wedge")
        p = m.points
        self.assertTrue(np.array_equal(p[w[:, :3]], p[w[:, 3:]]))
        self.assertTrue(np.allclose(p[w, 1], 3.8))
        n = np.cross(p[w[:, 1]] - p[w[:, 0]], p[w[:, 2]] - p[w[:, 0]])
        self.assertTrue(np.all(n[:, 1] > 0))                              # normal to the top arm
        self.assertAlmostEqual(0.5 * n[:, 1].sum(), (120.0 - 50.8) * 1.0, places=9)
        self.assertAlmostEqual(measure(m, "tetra"), 120.0 * 7.6 * 1.0, places=6)
        self.assertEqual(len(m.point_sets["FIX_Z"]), 1)
        check_deck(self, path, m)

    def test_quadrilateral_arms(self):
        # --element: structured quadrilateral arms, counter-clockwise, grid lines at the crack
        # tip; the COH2D4 row is the same as with triangles
        for etype in ("CPS4I", "CPE4R"):
            with self.subTest(etype=etype):
                path, text = gen_raw("gen-delamination", "--preset", "isotropic-alfano",
                                     "--element", etype, "--size", 0.5)
                md = cd.read_mesh(path)
                self.assertEqual([b.type for b in md.blocks], [etype, "COH2D4"])
                pos = {int(l): i for i, l in enumerate(md.node_labels)}
                P = md.coords[np.vectorize(pos.get)(md.blocks[0].connectivity)][:, :, :2]
                area = 0.5 * sum(P[:, k, 0] * P[:, (k + 1) % 4, 1] - P[:, (k + 1) % 4, 0] * P[:, k, 1]
                                 for k in range(4))
                self.assertTrue(np.all(area > 0))
                self.assertAlmostEqual(area.sum(), 100.0 * 2 * 1.5, places=9)
                coh = md.blocks[1].connectivity
                x = md.coords[np.vectorize(pos.get)(coh)][:, :, 0]
                self.assertAlmostEqual(x.min(), 30.0, places=9)      # bonded from a0 on
                self.assertAlmostEqual(np.sum(x[:, 1] - x[:, 0]), 70.0, places=9)
                if helpers.cleave_has("check"):
                    r = cd.run_check(path, helpers.cleave_bin())
                    self.assertFalse(r["errors"], r["errors"])
                    self.assertEqual(r["elements"], {etype: len(md.blocks[0].labels),
                                                     "COH2D4": len(coh)})

    def test_brick_arms(self):
        # --element C3D8 / C3D8R / C3D8I: structured bricks (3-D implied), positive volumes
        # adding up to the arms' volume; a row of zero-thickness COH3D8, node i+4 over node i,
        # bottom face 1-2-3-4 on the lower arm and counter-clockwise seen from the upper one,
        # covering exactly (L - a0) b; --width-elements bricks across the width; the ENF's
        # closed pre-crack row; `cleave check` accepts every deck as it is
        L, h, a0, b, nz = 100.0, 1.5, 30.0, 20.0, 3
        for etype, specimen in (("C3D8R", "dcb"), ("C3D8", "dcb"), ("C3D8I", "enf"), ("C3D8R", "mmb")):
            with self.subTest(etype=etype, specimen=specimen):
                path, text = gen_raw("gen-delamination", "--preset", "isotropic-alfano",
                                     "--specimen", specimen, "--element", etype, "--size", 1.0,
                                     "--precrack-size", 2.0, "--arm-elements", 2,
                                     "--width-elements", nz, "--stabilization", 3e-5,
                                     *(["--explicit", "--mass-scaling-dt", 5e-8] if specimen == "mmb" else []))
                md = cd.read_mesh(path)
                types = [blk.type for blk in md.blocks]
                self.assertEqual(types, [etype, "COH3D8"] + (["COH3D8"] if specimen == "enf" else []))
                length = L if specimen == "dcb" else {"enf": 101.6, "mmb": 100.8}[specimen]
                crack = {"dcb": a0, "enf": 39.3, "mmb": 25.4}[specimen]
                pos = {int(lab): i for i, lab in enumerate(md.node_labels)}
                X = md.coords[np.vectorize(pos.get)(md.blocks[0].connectivity)]
                # volume: 2x2x2 Gauss points of the trilinear map (every Jacobian positive)
                vol = 0.0
                for g in np.array(np.meshgrid(*[[-1, 1]] * 3, indexing="ij")).reshape(3, -1).T / 3 ** 0.5:
                    s = np.array([[-1, -1, -1], [1, -1, -1], [1, 1, -1], [-1, 1, -1],
                                  [-1, -1, 1], [1, -1, 1], [1, 1, 1], [-1, 1, 1]], dtype=float)
                    dN = s * np.prod(1 + s * g, axis=1)[:, None] / (1 + s * g) / 8
                    J = np.einsum("eai,aj->eij", X, dN)
                    dj = np.linalg.det(J)
                    self.assertTrue(np.all(dj > 0))
                    vol += dj.sum()
                self.assertAlmostEqual(vol, length * 2 * h * b, places=6)
                self.assertEqual(len(np.unique(X[:, :, 2].round(9))), nz + 1)
                x = X[:, :, 0]
                dx = (x.max(axis=1) - x.min(axis=1))[x.max(axis=1) <= crack + 1e-9]
                self.assertTrue(np.allclose(dx, crack / round(crack / 2.0)))   # --precrack-size 2
                coh = md.blocks[1].connectivity
                P = md.coords[np.vectorize(pos.get)(coh)]
                self.assertTrue(np.array_equal(P[:, :4], P[:, 4:]))            # zero thickness, i+4 over i
                self.assertEqual(len(np.intersect1d(coh[:, :4], coh[:, 4:])), 0)
                self.assertTrue(np.allclose(P[:, :, 1], h))
                area = 0.5 * np.cross(P[:, 2] - P[:, 0], P[:, 3] - P[:, 1])
                self.assertTrue(np.all(area[:, 1] > 0))                        # towards the upper arm
                self.assertAlmostEqual(area[:, 1].sum(), (length - crack) * b, places=9)
                self.assertAlmostEqual(P[:, :, 0].min(), crack, places=9)
                lower = set(md.blocks[0].connectivity[md.blocks[0].labels <= len(md.blocks[0].labels) // 2].ravel())
                self.assertTrue(set(coh[:, :4].ravel()) <= lower)
                self.assertEqual(len(md.nsets["LOAD"]), nz + 1)                # a line across the width
                self.assertEqual(len(md.nsets["FIX_Z"]), 1)
                if specimen == "enf":
                    Q = md.coords[np.vectorize(pos.get)(md.blocks[2].connectivity)]
                    a = 0.5 * np.cross(Q[:, 2] - Q[:, 0], Q[:, 3] - Q[:, 1])
                    self.assertAlmostEqual(a[:, 1].sum(), crack * b, places=9)
                contains(self, text, "*DYNAMIC, EXPLICIT\n, 0.01\n*FIXED MASS SCALING, DT=5e-08, TYPE=BELOW MIN\n"
                         if specimen == "mmb" else "*STATIC\n")
                contains(self, text, "*COHESIVE SECTION, ELSET=COHESIVE, MATERIAL=INTERFACE, RESPONSE="
                                     "TRACTION SEPARATION, THICKNESS=SPECIFIED\n1.0\n")
                if helpers.cleave_has("check"):
                    r = cd.run_check(path, helpers.cleave_bin())
                    self.assertFalse(r["errors"], r["errors"])
                    self.assertFalse(r["unsupported"], r["unsupported"])
                    self.assertEqual(r["elements"], {t: sum(len(blk.labels) for blk in md.blocks if blk.type == t)
                                                     for t in types})
                    self.assertEqual(r["nodes"], len(md.node_labels))
        for bad in (["--element", "C3D8I", "--dim", "2"], ["--element", "CPS4I", "--dim", "3"],
                    ["--element", "CPS4", "--width-elements", "2"], ["--arm-elements", "2"],
                    ["--element", "C3D8R", "--plane-strain"], ["--mass-scaling-dt", "5e-8"]):
            with self.subTest(bad=bad):
                r = helpers.run_tool("gen-delamination", "-o", Path(TMP.name) / "bad.inp", *bad, check=False)
                self.assertEqual(r.returncode, 2, r.stderr)

    @unittest.skipUnless(helpers.cleave_bin(), "CLEAVE_BIN is not set")
    def test_quadrilateral_dcb_against_cbt(self):
        # CPS4I arms: the run ends and its peak lies within 5 % of corrected beam theory (82.98 N
        # for this isotropic DCB, REFERENCE.md 1.1; measured 79.76 N, -3.9 %)
        import subprocess
        path, text = gen_raw("gen-delamination", "--preset", "isotropic-alfano", "--element",
                             "CPS4I", "--size", 0.25, "--length", 50, "--opening", 2.6,
                             "--stabilization", 3e-5)  # as the CPS3 DCB of test_delamination
        out = Path(TMP.name) / "quad-dcb"
        subprocess.run([helpers.cleave_bin(), "run", str(path), "--quiet", "--overwrite",
                        "--output-dir", str(out)], check=True, timeout=600)
        hist = out / f"{path.stem}_history.csv"
        names = hist.read_text().splitlines()[0].split(",")
        rows = np.loadtxt(hist, delimiter=",", skiprows=1)
        rf = rows[:, [i for i, n in enumerate(names) if n.startswith("RF2@")][0]]
        self.assertAlmostEqual(rows[-1, 0], 1.0)
        self.assertLess(abs(rf.max() / 82.98 - 1), 0.05, rf.max())

    def test_presets(self):
        for preset in ("camanho2003", "turon2007", "alfano2001", "compdam", "isotropic-alfano"):
            with self.subTest(preset=preset):
                path, text, m = gen("gen-delamination", "--preset", preset, "--size", 2.0)
                contains(self, text, f"preset {preset}")
                self.assertGreater(len(self.row(m, "quad")), 0)
        contains(self, text, "*ELASTIC\n210000.0, 0.3\n")
        contains(self, text, "*DAMAGE EVOLUTION, TYPE=ENERGY, SOFTENING=LINEAR\n0.28\n")


class BeamTheory(unittest.TestCase):
    """--reference-csv against the [DERIVED] numbers of ../shared/reference/REFERENCE.md 1.1,
    1.3-1.5 and 5.5."""

    def curve(self, *args):
        out = Path(TMP.name) / f"ref-{_count[0]}.csv"
        gen("gen-delamination", "--size", 4.0, "--reference-csv", out, *args)
        h = cd.read_history(out)
        return h["delta"], h["P"]

    def test_dcb_cbt(self):
        # preset: (critical P, delta), further (delta, P) points on the propagation branch
        cases = {"camanho2003": ((138.51, 4.213), [(6.916, 108.11), (10.284, 88.65)]),
                 "turon2007": ((63.12, 4.354), [(5.968, 53.91), (7.836, 47.05)]),
                 "alfano2001": ((63.03, 1.940), [(3.305, 48.29), (5.032, 39.13)]),
                 "compdam": ((7.97, 1.355), [(2.441, 5.94), (4.5, 4.37)]),
                 "isotropic-alfano": ((82.98, 1.395), [(2.439, 62.74), (5.400, 42.17)])}
        for preset, ((pc, dc), points) in cases.items():
            with self.subTest(preset=preset):
                d, P = self.curve("--preset", preset)
                i = int(np.argmax(P))
                self.assertAlmostEqual(P[i], pc, delta=0.006 * pc + 0.01)
                self.assertAlmostEqual(d[i], dc, delta=0.002 * dc + 0.001)
                for x, y in points:
                    self.assertAlmostEqual(np.interp(x, d[i:], P[i:]), y, delta=0.005 * y + 0.01)

    def test_enf_sbt(self):
        d, P = self.curve("--specimen", "enf")
        i = int(np.argmax(P))
        self.assertAlmostEqual(P[i], 771.0, delta=1.0)     # ../shared/reference/REFERENCE.md 1.4 (illustrative)
        self.assertAlmostEqual(d[i], 3.62, delta=0.01)


class Help(unittest.TestCase):
    def test_help(self):
        for tool in ("gen-fissured-rock", "gen-brazilian-disc", "gen-notched-specimen",
                     "gen-three-point-bending", "gen-delamination", "cleave-plot", "cleave-convert",
                     "fissure-series"):
            r = helpers.run_tool(tool, "--help")
            self.assertIn("usage:", r.stdout)


if __name__ == "__main__":
    try:
        helpers.main(__name__)
    finally:
        TMP.cleanup()
