#!/usr/bin/python3
"""cleavedeck: the writer's syntax and determinism, round trips through its own reader and
meshio's, the checks that refuse bad decks, the history reader, and `cleave check`."""
import random
import tempfile
import unittest
from pathlib import Path

import numpy as np

import helpers
import cleavedeck as cd


def full_deck():
    """Two CPS3 + one COH2D4 between them, every kind of object the module writes."""
    d = cd.Deck("cleavedeck round trip")
    d.comments = ["a test deck", "second comment"]
    xy = [[0, 0], [1, 0], [0, 1], [1, 0], [1, 1], [0, 1], [0.1 + 0.2, 1e-17]]
    d.set_nodes(range(11, 18), xy)
    d.add_elements("CPS3", [1, 2], [[11, 12, 13], [14, 15, 16]], elset="SOLIDS")
    d.add_elements("COH2D4", [7], [[12, 13, 16, 14]])
    d.add_elset("COH", [7])
    d.add_nset("TOP", [13, 15, 16])
    d.add_nset("MANY", list(range(11, 18)) * 3)       # 7 unique labels
    d.add_nset("BOT", [11, 12, 14, 17])
    big = list(range(1, 40))
    d.add(cd.Material("ROCK", elastic=cd.isotropic(20000, 0.25), density=2.5e-9),
          cd.Material("PLY", elastic=cd.engineering_constants(122700., 10100., 10100., .25, .25,
                                                              .45, 5500., 5500., 3700.)),
          cd.Material("GLUE", elastic=cd.traction(1e6, 5e5),
                      initiation=cd.DamageInitiation("quads", [80, 100, 100]),
                      evolution=cd.DamageEvolution("ENERGY", "LINEAR", [[0.969, 1.719, 1.719]],
                                                   "BK", 2.284),
                      stabilization=1e-5),
          cd.Material("GLUE2", elastic=cd.traction(1e5),
                      initiation=cd.DamageInitiation("MAXE", [1e-4, 2e-4, 2e-4]),
                      evolution=cd.DamageEvolution("DISPLACEMENT", "EXPONENTIAL", [[0.02, 5.0]])),
          cd.Material("GLUE3", elastic=cd.traction(1e5),
                      initiation=cd.DamageInitiation("MAXS", [5, 15, 15]),
                      evolution=cd.DamageEvolution("ENERGY", "LINEAR", [[0.02, 0.2, 0.2]],
                                                   "POWER LAW", 1.0)),
          cd.SectionControls("CTRL", element_deletion=True, max_degradation=0.99, viscosity=1e-4),
          cd.SolidSection("SOLIDS", "ROCK", 25.0),
          cd.CohesiveSection("COH", "GLUE", 1.0, 25.0, controls="CTRL"),
          cd.Amplitude("SMOOTH", [(0, 0), (1e-3, 1)], "SMOOTH STEP"),
          cd.Amplitude("TAB", [(t, t * t) for t in big], time="TOTAL TIME"),
          cd.GeneralContact("CONT", 0.3, 25.0),
          cd.Boundary("BOT", 2, 2),
          cd.Step("PULL", cd.DynamicExplicit(1e-3), nlgeom=False,
                  boundaries=[cd.Boundary("BOT", 1, 1, 0.0),
                              cd.Boundary("TOP", 2, 2, 0.1, amplitude="SMOOTH")],
                  loads=[cd.Cload(17, 1, -2.5, "TAB")],
                  outputs=[cd.Output("FIELD", [cd.NodeOutput(["U", "rf"]),
                                               cd.ElementOutput(["S", "SDEG", "STATUS"])],
                                     number_interval=20),
                           cd.Output("HISTORY", [cd.NodeOutput(["RF2", "U2"], nset="TOP"),
                                                 cd.EnergyOutput(["ALLKE", "ALLDMD"]),
                                                 cd.ElementOutput(["NDMG90", "NDEL"], elset="COH")],
                                     time_interval=1e-5)]),
          cd.Step("HOLD", cd.Static(0.01, 1.0, 1e-8, 0.1), inc=500))
    return d


class Numbers(unittest.TestCase):
    def test_repr_round_trip(self):
        rng = random.Random(7)
        for _ in range(2000):
            x = rng.uniform(-1, 1) * 10 ** rng.randint(-30, 30)
            self.assertEqual(float(cd.fmt_number(x)), x)
        self.assertEqual(cd.fmt_number(3), "3")
        self.assertEqual(cd.fmt_number(np.int64(3)), "3")
        self.assertEqual(cd.fmt_real(60), "60.0")
        self.assertEqual(cd.fmt_number(1e-5), "1e-05")
        for bad in (float("nan"), float("inf"), True):
            with self.assertRaises(cd.DeckError):
                cd.fmt_number(bad)


class Writer(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.path = Path(self.tmp.name) / "deck.inp"
        full_deck().write(self.path)
        self.text = self.path.read_text()

    def tearDown(self):
        self.tmp.cleanup()

    def test_syntax(self):
        lines = self.text.splitlines()
        self.assertEqual(lines[0], "*HEADING")
        for ln in lines:
            self.assertLessEqual(len(ln), 256, ln)
            self.assertTrue(ln.strip(), "blank line")
            if ln.startswith("*") and not ln.startswith("**"):
                kw = ln.split(",")[0]
                self.assertEqual(kw, kw.upper(), ln)
            elif lines.index(ln) > 1 and not ln.startswith("**"):
                self.assertLessEqual(len(ln.split(",")), 17, ln)   # 16 values (+ a trailing comma)
        cards = cd.parse_cards(self.text)
        kws = [c.keyword for c in cards]
        for k in ("NODE", "ELEMENT", "NSET", "ELSET", "MATERIAL", "ELASTIC", "DENSITY",
                  "DAMAGE INITIATION", "DAMAGE EVOLUTION", "DAMAGE STABILIZATION",
                  "SECTION CONTROLS", "SOLID SECTION", "COHESIVE SECTION", "AMPLITUDE",
                  "SURFACE INTERACTION", "FRICTION", "CONTACT", "CONTACT INCLUSIONS",
                  "CONTACT PROPERTY ASSIGNMENT", "BOUNDARY", "STEP", "DYNAMIC", "STATIC",
                  "CLOAD", "OUTPUT", "NODE OUTPUT", "ELEMENT OUTPUT", "ENERGY OUTPUT", "END STEP"):
            self.assertIn(k, kws)
        self.assertEqual(kws.count("STEP"), kws.count("END STEP"))
        # material data: at most 8 values per line (ENGINEERING CONSTANTS spills to line 2)
        ec = self.text.split("*ELASTIC, TYPE=ENGINEERING CONSTANTS\n")[1].splitlines()
        self.assertEqual(len(ec[0].rstrip(",").split(",")), 8)
        self.assertEqual(ec[1], "3700.0")
        self.assertIn("*DAMAGE EVOLUTION, TYPE=ENERGY, SOFTENING=LINEAR, MIXED MODE BEHAVIOR=BK, "
                      "POWER=2.284\n0.969, 1.719, 1.719\n", self.text)
        self.assertIn("*DAMAGE INITIATION, CRITERION=QUADS\n80.0, 100.0, 100.0\n", self.text)
        self.assertIn("*DYNAMIC, EXPLICIT\n, 0.001\n", self.text)
        self.assertIn("*COHESIVE SECTION, ELSET=COH, MATERIAL=GLUE, RESPONSE=TRACTION SEPARATION, "
                      "CONTROLS=CTRL, THICKNESS=SPECIFIED\n1.0, 25.0\n", self.text)
        self.assertIn("*CONTACT INCLUSIONS, ALL EXTERIOR\n*CONTACT PROPERTY ASSIGNMENT\n, , CONT\n",
                      self.text)
        self.assertIn("*BOUNDARY, AMPLITUDE=SMOOTH\nTOP, 2, 2, 0.1\n", self.text)

    def test_values_round_trip(self):
        cards = cd.parse_cards(self.text)
        amp = [c for c in cards if c.keyword == "AMPLITUDE" and c.params["NAME"] == "TAB"][0]
        vals = [float(v) for row in amp.data for v in row if v]
        self.assertEqual(vals, [v for t in range(1, 40) for v in (float(t), float(t * t))])
        rows = self.text.split("NAME=TAB, TIME=TOTAL TIME\n")[1].split("\n*")[0].splitlines()
        self.assertEqual(len(rows), 10)                            # 78 values, 8 per line
        self.assertTrue(all(len([v for v in r.split(",") if v.strip()]) <= 8 for r in rows))
        node = [c for c in cards if c.keyword == "NODE"][0]
        self.assertEqual(float(node.data[-1][1]), 0.1 + 0.2)      # repr precision
        self.assertEqual(float(node.data[-1][2]), 1e-17)

    def test_deterministic(self):
        self.assertEqual(full_deck().text(), self.text)

    def test_own_mesh_reader(self):
        m = cd.read_mesh(self.path)
        d = full_deck()
        np.testing.assert_array_equal(m.node_labels, d.node_labels)
        np.testing.assert_array_equal(m.coords[:, :2], d.coords)
        self.assertEqual([b.type for b in m.blocks], ["CPS3", "COH2D4"])
        np.testing.assert_array_equal(m.blocks[1].connectivity, [[12, 13, 16, 14]])
        self.assertEqual(m.nsets["MANY"].tolist(), list(range(11, 18)))
        self.assertEqual(m.elsets["COH"].tolist(), [7])

    def test_meshio_reader(self):
        m = helpers.read_inp(self.path)
        self.assertEqual(m.points.shape, (7, 2))
        self.assertEqual([c.type for c in m.cells], ["triangle", "quad"])
        self.assertEqual(sorted(m.point_sets), ["BOT", "MANY", "TOP"])
        self.assertEqual(m.point_sets["TOP"].tolist(), [2, 4, 5])   # 0-based rows of 13, 15, 16
        self.assertEqual(len(m.point_sets["MANY"]), 7)
        self.assertEqual([len(b) for b in m.cell_sets["COH"]], [0, 1])
        self.assertEqual([len(b) for b in m.cell_sets["SOLIDS"]], [2, 0])


class Refusals(unittest.TestCase):
    def deck(self):
        d = cd.Deck("bad")
        d.set_nodes([1, 2, 3], [[0, 0], [1, 0], [0, 1]])
        d.add_elements("CPS3", [1], [[1, 2, 3]], elset="B")
        return d

    def test_errors(self):
        d = self.deck()
        d.add_elements("CPS3", [2], [[1, 2, 9]])
        with self.assertRaisesRegex(cd.DeckError, "undefined node 9"):
            d.text()
        d = self.deck()
        d.add_nset("S", [4])
        with self.assertRaisesRegex(cd.DeckError, "NSET=S: undefined node 4"):
            d.text()
        d = self.deck()
        d.add(cd.SolidSection("B", "NOPE"))
        with self.assertRaisesRegex(cd.DeckError, "undefined material NOPE"):
            d.text()
        d = self.deck()
        d.add(cd.Step("S", cd.Static(0.1, 1.0), boundaries=[cd.Boundary("X", 1, 1)]))
        with self.assertRaisesRegex(cd.DeckError, "undefined node set X"):
            d.text()
        d = self.deck()
        d.add_nset("X", [1])
        d.add(cd.Step("S", cd.Static(0.1, 1.0), boundaries=[cd.Boundary("X", 1, 1, 1.0, "A")]))
        with self.assertRaisesRegex(cd.DeckError, "undefined amplitude A"):
            d.text()
        with self.assertRaisesRegex(cd.DeckError, "invalid node set name"):
            self.deck().add_nset("TWO WORDS", [1])
        with self.assertRaisesRegex(cd.DeckError, "needs POWER"):
            cd.DamageEvolution("ENERGY", "LINEAR", [[1, 2, 3]], "BK").lines()
        with self.assertRaisesRegex(cd.DeckError, "time order"):
            cd.Amplitude("A", [(1, 0), (0, 1)]).lines()
        with self.assertRaisesRegex(cd.DeckError, "not one cleave writes"):
            self.deck().add_elements("CAX4R", [5], [[1, 2, 3, 1]])

    def test_mass_scaling(self):
        step = cd.Step("S", cd.DynamicExplicit(1e-3), mass_scaling=[cd.FixedMassScaling(5e-8)])
        self.assertEqual(step.lines()[:3], ["*STEP, NAME=S", "*DYNAMIC, EXPLICIT", ", 0.001"])
        self.assertEqual(step.lines()[3], "*FIXED MASS SCALING, DT=5e-08, TYPE=BELOW MIN")
        self.assertEqual(cd.FixedMassScaling(1e-7, "UNIFORM", "BULK").lines(),
                         ["*FIXED MASS SCALING, DT=1e-07, TYPE=UNIFORM, ELSET=BULK"])
        with self.assertRaisesRegex(cd.DeckError, "only in a \\*DYNAMIC, EXPLICIT step"):
            cd.Step("S", cd.Static(0.1, 1.0), mass_scaling=[cd.FixedMassScaling(5e-8)]).lines()
        with self.assertRaisesRegex(cd.DeckError, "DT must be positive"):
            cd.FixedMassScaling(0.0).lines()
        with self.assertRaisesRegex(cd.DeckError, "TYPE BELOW MIN"):
            cd.FixedMassScaling(1e-7, "VARIABLE").lines()


class History(unittest.TestCase):
    def test_read(self):
        with tempfile.TemporaryDirectory() as tmp:
            p = Path(tmp) / "job_history.csv"
            p.write_text("time,RF2@TOP,U2@TIP.12\n0,0,0\n0.5,-1.25,1e-3\n1,-2.5000000000000004,2e-3\n")
            h = cd.read_history(p)
            self.assertEqual(list(h), ["time", "RF2@TOP", "U2@TIP.12"])
            np.testing.assert_array_equal(h["RF2@TOP"], [0.0, -1.25, -2.5000000000000004])
            p.write_text("time,A\n0,1\n1\n")
            with self.assertRaisesRegex(ValueError, ":3: 1 values"):
                cd.read_history(p)


class Runner(unittest.TestCase):
    """run_check / has_command / insert_cohesive against stand-in executables."""

    def fake(self, tmp, body, name="cleave"):
        exe = Path(tmp) / name
        exe.write_text("#!/usr/bin/python3\nimport json, os, sys\n" + body)
        exe.chmod(0o755)
        return str(exe)

    def test_check_parsing(self):
        with tempfile.TemporaryDirectory() as tmp:
            exe = self.fake(tmp, "if sys.argv[1] == 'help':\n    print('  check DECK [--json]  read')\n"
                                 "else:\n    print(json.dumps({'args': sys.argv[1:], "
                                 "'size': len(open(sys.argv[2]).read()), 'errors': []}))\n")
            self.assertTrue(cd.has_command("check", exe))
            self.assertFalse(cd.has_command("run", exe))
            r = cd.run_check(full_deck(), exe)              # a Deck: written to a temporary file
            self.assertEqual(r["args"][0], "check")
            self.assertEqual(r["args"][2], "--json")
            self.assertEqual(r["size"], len(full_deck().text()))
            bad = self.fake(tmp, "print('no json here'); sys.exit(3)", "bad-cleave")
            with self.assertRaisesRegex(cd.CleaveError, "printed no JSON \\(exit 3\\)"):
                cd.run_check(full_deck(), bad)
            with self.assertRaisesRegex(cd.CleaveError, "insert-cohesive failed \\(exit 3\\)"):
                cd.insert_cohesive(Path(tmp) / "a.inp", Path(tmp) / "b.inp", cleave=bad)
            self.assertFalse(cd.has_command("check", str(Path(tmp) / "missing")))


class Check(unittest.TestCase):
    @unittest.skipUnless(helpers.cleave_has("check"), "CLEAVE_BIN (the cleave binary) is missing or lacks `check`")
    def test_cleave_check_accepts(self):
        with tempfile.TemporaryDirectory() as tmp:
            # As written, the deck asks for what cleave does not run yet (general contact): check
            # names that, and stops there as run does (the builder, which needs a deck that reads
            # cleanly, is not reached).
            p = Path(tmp) / "deck.inp"
            full_deck().write(p)
            r = cd.run_check(p, helpers.cleave_bin())
            self.assertEqual(r["nodes"], 7)
            self.assertEqual(r["elements"], {"CPS3": 2, "COH2D4": 1})
            self.assertEqual(r["node_sets"]["TOP"], 3)
            self.assertTrue(r["errors"])
            self.assertTrue(all("contact" in e["message"] for e in r["errors"]), r["errors"])
            self.assertTrue(any("*CONTACT" in e["keyword"] for e in r["errors"]))
            # Without contact, the builder runs and names the density the explicit step needs.
            d = full_deck()
            d.contact = None
            r = cd.run_check(d, helpers.cleave_bin())
            self.assertTrue(any("GLUE" in e["keyword"] and "DENSITY" in e["message"] for e in r["errors"]),
                            r["errors"])
            # Without contact and with the density, the same deck checks cleanly.
            d = full_deck()
            d.contact = None
            for mat in d.materials:
                if mat.density is None:
                    mat.density = 1e-9
            r = cd.run_check(d, helpers.cleave_bin())
            self.assertEqual(r["nodes"], 7)
            self.assertFalse(r["errors"], r["errors"])


if __name__ == "__main__":
    helpers.main(__name__)
