#!/usr/bin/python3
"""Output of the quadrilateral, brick and wedge elements: a short explicit run of a CPS4R, a
CPE4I, a C3D8R, a C3D8 and a C3D6 mesh writes XDMF grids that meshio reads with the right cell
types (Quadrilateral -> quad, Hexahedron -> hexahedron, Wedge -> wedge, so ParaView shows them),
S with 4 or 6 components per element, EVOL summing to the mesh volume, and ALLAE in the history
of the reduced elements; cleave-convert turns the job file into VTU files meshio reads back. A
wedge mesh with cohesive elements inserted everywhere (COH3D6 between the layers, COH3D8 on the
sides) runs and writes all three grids with SDEG."""
import subprocess
import tempfile
import unittest
from pathlib import Path

import numpy as np

import helpers
import cleavedeck as cd

EXE = helpers.cleave_bin()


def grid_deck(etype, n=4):
    """An n x n (x n) unit-cell block of `etype`, pulled at x = n with a smooth velocity."""
    three = etype.startswith("C3D")
    d = cd.Deck(f"{etype} block")
    pts, labels = [], []
    rng = range(n + 1)
    def nid(i, j, k=0):
        return 1 + i + (n + 1) * (j + (n + 1) * k)
    for k in (rng if three else [0]):
        for j in rng:
            for i in rng:
                labels.append(nid(i, j, k))
                pts.append([float(i), float(j), float(k)])
    d.set_nodes(np.array(labels), np.array(pts), 3 if three else 2)
    conn = []
    for k in (range(n) if three else [0]):
        for j in range(n):
            for i in range(n):
                q = [nid(i, j, k), nid(i + 1, j, k), nid(i + 1, j + 1, k), nid(i, j + 1, k)]
                top = [nid(i, j, k + 1), nid(i + 1, j, k + 1), nid(i + 1, j + 1, k + 1),
                       nid(i, j + 1, k + 1)]
                if etype == "C3D6":  # two wedges per cube, cut along the diagonal 1-3
                    conn.append([q[0], q[1], q[2], top[0], top[1], top[2]])
                    conn.append([q[0], q[2], q[3], top[0], top[2], top[3]])
                else:
                    conn.append(q + (top if three else []))
    d.add_elements(etype, np.arange(1, len(conn) + 1), np.array(conn), elset="ALL")
    d.add_nset("LEFT", [nid(0, j, k) for k in (rng if three else [0]) for j in rng])
    d.add_nset("RIGHT", [nid(n, j, k) for k in (rng if three else [0]) for j in rng])
    text = d.text()
    text += ("*MATERIAL, NAME=M\n*ELASTIC\n1000., 0.3\n*DENSITY\n1e-6\n"
             "*SOLID SECTION, ELSET=ALL, MATERIAL=M\n" + ("\n" if three else "1.\n") +
             "*STEP, NLGEOM=YES\n*DYNAMIC, EXPLICIT\n, 2e-3\n"
             "*BOUNDARY\nLEFT, 1, 1\n*BOUNDARY, TYPE=VELOCITY\nRIGHT, 1, 1, 0.5\n"
             "*OUTPUT, FIELD, NUMBER INTERVAL=4\n*NODE OUTPUT\nU\n*ELEMENT OUTPUT\nS, LE, EVOL\n"
             "*OUTPUT, HISTORY, FREQUENCY=50\n*ENERGY OUTPUT\nALLSE, ALLAE, ALLIE, ALLKE, ALLWK\n"
             "*END STEP\n")
    return text, (n ** 3 if three else n * n)


@unittest.skipUnless(EXE, "CLEAVE_BIN is not set: cleave is not built")
class QuadsAndBricks(unittest.TestCase):
    def run_one(self, etype, cell, n_stress):
        import meshio
        with tempfile.TemporaryDirectory() as tmp:
            deck = Path(tmp) / f"{etype.lower()}.inp"
            text, volume = grid_deck(etype)
            deck.write_text(text)
            out = Path(tmp) / "out"
            r = subprocess.run([EXE, "run", str(deck), "--output-dir", str(out), "--quiet"],
                               capture_output=True, text=True, timeout=300)
            self.assertEqual(r.returncode, 0, r.stderr)
            job = deck.stem
            with meshio.xdmf.TimeSeriesReader(str(out / f"{job}.xdmf")) as rd:
                points, cells = rd.read_points_cells()
                self.assertEqual([c.type for c in cells], [cell])
                self.assertEqual(rd.num_steps, 5)
                t, pd, cdata = rd.read_data(rd.num_steps - 1)
                self.assertEqual(cdata["S"][0].shape[1], n_stress)
                # EVOL: the current volume; the bar is stretched a little (NLGEOM)
                self.assertGreater(cdata["EVOL"][0].sum(), volume)
                self.assertLess(cdata["EVOL"][0].sum(), 1.01 * volume)
                # LE = ln V of the element's mean F: finite, and its volumetric part is ln of
                # the volume ratio (the trace of ln V is ln det F, exactly for the mean F)
                le = cdata["LE"][0]
                self.assertTrue(np.all(np.isfinite(le)), f"{etype}: LE is not finite")
                self.assertGreater(le[:, 0].max(), 1e-5)  # stretched along x
                if n_stress == 6:
                    # EVOL is the element's current volume; the trace of LE is ln det of its
                    # mean F, close to ln(EVOL / V0) for these nearly affine elements
                    np.testing.assert_allclose(le[:, 0] + le[:, 1] + le[:, 2],
                                               np.log(cdata["EVOL"][0] * len(le) / volume),
                                               atol=1e-5)
            names = (out / f"{job}_history.csv").read_text().splitlines()[0].split(",")
            self.assertIn("ALLAE", names)
            rows = np.loadtxt(out / f"{job}_history.csv", delimiter=",", skiprows=1, ndmin=2)
            ae = rows[:, names.index("ALLAE")]
            if etype.endswith("R"):
                self.assertTrue(np.all(ae >= 0.0))
            else:
                self.assertTrue(np.all(ae == 0.0))
            vtu = Path(tmp) / "vtu"
            helpers.run_tool("cleave-convert", out / f"{job}.h5", "--vtu", vtu)
            files = sorted(vtu.glob(f"{job}_*.vtu"))
            self.assertEqual(len(files), 5)
            m = meshio.read(files[-1])
            self.assertEqual({c.type for c in m.cells}, {cell})
            self.assertEqual(m.cells[0].data.shape[1],
                             {"hexahedron": 8, "wedge": 6, "quad": 4}[cell])

    def test_cps4r(self):
        self.run_one("CPS4R", "quad", 4)

    def test_cpe4i(self):
        self.run_one("CPE4I", "quad", 4)

    def test_c3d8r(self):
        self.run_one("C3D8R", "hexahedron", 6)

    def test_c3d8(self):
        self.run_one("C3D8", "hexahedron", 6)

    def test_c3d6(self):
        self.run_one("C3D6", "wedge", 6)

    def test_integration_point_output(self):
        """POSITION=INTEGRATION POINTS writes S and E at each point beside the element values,
        IVOL the points' volumes: the IVOL-weighted mean of the points is the element value,
        IVOL sums to EVOL; one-point elements repeat the element's values."""
        import h5py
        for etype, npts in (("C3D8", 8), ("C3D6", 2), ("CPE4I", 4), ("CPS4R", 1)):
            with self.subTest(etype=etype), tempfile.TemporaryDirectory() as tmp:
                deck = Path(tmp) / "ip.inp"
                text, volume = grid_deck(etype, n=2)
                text = text.replace("*ELEMENT OUTPUT\nS, LE, EVOL\n",
                                    "*ELEMENT OUTPUT, POSITION=INTEGRATION POINTS\n"
                                    "S, E, EVOL, IVOL\n")
                deck.write_text(text)
                out = Path(tmp) / "out"
                r = subprocess.run([EXE, "run", str(deck), "--output-dir", str(out), "--quiet"],
                                   capture_output=True, text=True, timeout=300)
                self.assertEqual(r.returncode, 0, r.stderr)
                with h5py.File(out / "ip.h5", "r") as f:
                    fr = f["frames"][sorted(f["frames"])[-1]]["solid"]
                    S, Sip, E, Eip = (fr[k][()] for k in ("S", "S_IP", "E", "E_IP"))
                    ev, iv = fr["EVOL"][()].reshape(-1), fr["IVOL"][()].reshape(len(S), -1)
                nc = S.shape[1]
                self.assertEqual(Sip.shape, (len(S), npts * nc))
                self.assertEqual(iv.shape[1], npts)
                np.testing.assert_allclose(iv.sum(axis=1), ev, rtol=1e-12)
                # the element value is the mean over the points weighted by their reference
                # volumes; IVOL is the current one (NLGEOM: times det F at the point, here
                # within 1e-5 of the element's): the IVOL-weighted mean agrees to 1e-4
                w = iv / iv.sum(axis=1, keepdims=True)
                for A, Aip in ((S, Sip), (E, Eip)):
                    mean = np.einsum("eq,eqc->ec", w, Aip.reshape(len(S), npts, nc))
                    np.testing.assert_allclose(mean, A, rtol=1e-4, atol=1e-9 * np.abs(A).max())
                if npts > 1:  # a bar pulled at one end with NLGEOM: the points differ a little
                    self.assertGreater(np.ptp(Sip.reshape(len(S), npts, nc)[:, :, 0], axis=1).max(), 0)

    def test_wedges_with_cohesive_everywhere(self):
        import meshio
        with tempfile.TemporaryDirectory() as tmp:
            src, fdem = Path(tmp) / "wedges.inp", Path(tmp) / "fdem.inp"
            text, volume = grid_deck("C3D6", n=2)
            src.write_text(text)
            r = subprocess.run([EXE, "insert-cohesive", str(src), str(fdem)], capture_output=True,
                               text=True, timeout=120)
            self.assertEqual(r.returncode, 0, r.stderr)
            deck = fdem.read_text()
            self.assertIn("TYPE=COH3D6", deck)
            self.assertIn("TYPE=COH3D8", deck)
            # a cohesive section and law for the inserted set, and SDEG in the field output
            deck = deck.replace("*STEP", "*MATERIAL, NAME=GLUE\n*ELASTIC, TYPE=TRACTION\n"
                                "1e5, 1e5, 1e5\n*DAMAGE INITIATION, CRITERION=MAXS\n5., 5., 5.\n"
                                "*DAMAGE EVOLUTION, TYPE=ENERGY\n0.01\n*DENSITY\n1e-6\n"
                                "*COHESIVE SECTION, ELSET=COHESIVE, MATERIAL=GLUE, "
                                "RESPONSE=TRACTION SEPARATION\n1.\n*STEP", 1)
            deck = deck.replace("S, LE, EVOL", "S, LE, EVOL, SDEG, STATUS")
            fdem.write_text(deck)
            out = Path(tmp) / "out"
            r = subprocess.run([EXE, "run", str(fdem), "--output-dir", str(out), "--quiet"],
                               capture_output=True, text=True, timeout=300)
            self.assertEqual(r.returncode, 0, r.stderr)
            # one temporal collection per block (meshio reads one of them: parse the XDMF)
            import xml.etree.ElementTree as ET
            root = ET.parse(out / "fdem.xdmf").getroot()
            last = {}
            for coll in root.findall("./Domain/Grid"):
                g = coll.findall("Grid")[-1]
                topo = g.find("Topology")
                last[coll.get("Name")] = (topo.get("TopologyType"),
                                          int(topo.get("NumberOfElements")),
                                          {a.get("Name") for a in g.findall("Attribute")})
            # n = 2: 2 n^3 = 16 C3D6; COH3D6 on the triangles between the layers,
            # 2 n^2 (n - 1) = 8; COH3D8 on the diagonals and walls, n^3 + 2 n^2 (n - 1) = 16
            by_topology = sorted((t, n) for t, n, _ in last.values())
            self.assertEqual(by_topology, [("Hexahedron", 16), ("Wedge", 8), ("Wedge", 16)])
            for name, (t, n, attrs) in last.items():
                if name.startswith("cohesive"):
                    self.assertIn("SDEG", attrs, name)
                    self.assertIn("STATUS", attrs, name)
            # ParaView's reader (meshio's) opens the file and finds wedges
            with meshio.xdmf.TimeSeriesReader(str(out / "fdem.xdmf")) as rd:
                points, cells = rd.read_points_cells()
                self.assertIn(cells[0].type, ("wedge", "hexahedron"))


CRUSH = """*NODE
1, 0, 0
2, 1, 0
3, 1, 1
4, 0, 1
*ELEMENT, TYPE={etype}, ELSET=ALL
7, 1, 2, 3, 4
*MATERIAL, NAME=M
*ELASTIC
1000., 0.3
*DENSITY
1e-6
*SOLID SECTION, ELSET=ALL, MATERIAL=M
1.
*STEP, NLGEOM=YES
{procedure}
*BOUNDARY
1, 1, 2
2, 1, 2
*BOUNDARY{velocity}
3, 2, 2, {value}
4, 2, 2, {value}
*OUTPUT, FIELD, NUMBER INTERVAL=20
*NODE OUTPUT
U
*END STEP
"""


@unittest.skipUnless(EXE, "CLEAVE_BIN is not set: cleave is not built")
class Inversion(unittest.TestCase):
    """An element crushed through itself under NLGEOM: the run stops naming the element, the
    increment and the time (explicit: where it inverts or where its stable increment
    collapses just before), and what it wrote before stays readable."""

    def crush(self, etype, explicit):
        import h5py
        with tempfile.TemporaryDirectory() as tmp:
            deck = Path(tmp) / "crush.inp"
            if explicit:
                text = CRUSH.format(etype=etype, procedure="*DYNAMIC, EXPLICIT\n, 0.015",
                                    velocity=", TYPE=VELOCITY", value="-100.")
            else:
                text = CRUSH.format(etype=etype, procedure="*STATIC\n0.05, 1., 1e-6, 0.05",
                                    velocity="", value="-1.5")
            deck.write_text(text)
            out = Path(tmp) / "out"
            r = subprocess.run([EXE, "run", str(deck), "--output-dir", str(out), "--quiet"],
                               capture_output=True, text=True, timeout=300)
            self.assertNotEqual(r.returncode, 0)
            self.assertRegex(r.stderr, r"increment \d+")
            # explicit: the element inverts, or its stable increment collapses on the way
            self.assertRegex(r.stderr, r"(element 7 \(" + etype + r"\) inverted \(J <= 0\))|"
                             r"(stable time increment collapsed.*limited by element 7 \(" +
                             etype + r"\))")
            self.assertIn("t = " if explicit else "increment", r.stderr)
            with h5py.File(out / "crush.h5", "r") as f:
                frames = sorted(f["frames"].keys(), key=int)
                self.assertGreater(len(frames), 1)
                for k in frames:
                    self.assertTrue(np.all(np.isfinite(f["frames"][k]["nodal/U"][()])))

    def test_explicit(self):
        for t in ("CPS4R", "CPE4", "CPE4I"):
            with self.subTest(t):
                self.crush(t, True)

    def test_static(self):
        for t in ("CPS4R", "CPE4", "CPE4I"):
            with self.subTest(t):
                self.crush(t, False)


if __name__ == "__main__":
    helpers.main(__name__)
