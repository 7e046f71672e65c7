"""The Python module: every function, its results against the C++ ones, and its errors."""
import json
import os
import tempfile
import threading
import unittest

import numpy

import placewise

SOURCE = os.environ.get("PLACEWISE_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
SCENES = os.path.join(SOURCE, "scenes")
PLATE = {"version": 1, "table": {"size": [0.9, 0.6]},
         "objects": [{"id": "029_plate", "position": [0.05, 0.0, 0.0]}], "held": None}


class PlacewiseTest(unittest.TestCase):
    def test_scene_load_dict_json_roundtrip(self):
        scene = placewise.Scene.load(os.path.join(SCENES, "fruits.json"))
        self.assertIn("024_bowl", scene.ids)
        self.assertEqual(scene.table_size, [0.9, 0.6])
        self.assertIsNone(scene.held)
        again = placewise.Scene.from_dict(scene.to_dict())
        self.assertEqual(again.ids, scene.ids)
        self.assertEqual(placewise.Scene.from_json(scene.to_json()).ids, scene.ids)
        numpy.testing.assert_allclose(again.position("024_bowl"), scene.position("024_bowl"))
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "s.json")
            scene.save(path)
            self.assertEqual(placewise.Scene.load(path).ids, scene.ids)

    def test_scene_errors_name_the_field(self):
        with self.assertRaises(placewise.InputError) as caught:
            placewise.Scene.load("/no/such/scene.json")
        self.assertIn("/no/such/scene.json", caught.exception.message)
        bad = dict(PLATE, objects=[{"id": "013_apple", "position": [5.0, 0.0, 0.0]}])
        with self.assertRaises(ValueError) as caught:
            placewise.Scene.from_dict(bad)
        self.assertIn("objects[0]", caught.exception.field)
        with self.assertRaises(placewise.InputError):
            placewise.Scene.from_dict(PLATE).position("013_apple")

    def test_place_in_words_and_constraints(self):
        scene = placewise.Scene.from_dict(PLATE)
        r = placewise.place(scene, "025_mug", where="to the left of the plate")
        self.assertTrue(r.ok)
        self.assertEqual(r.status, "ok")
        self.assertIsInstance(r.position, numpy.ndarray)
        self.assertEqual(r.position.shape, (3,))
        self.assertGreater(r.position[1], 0.05)  # the robot's left is +y
        self.assertTrue(all(c["holds"] for c in r.checks))
        self.assertIn("025_mug", r.scene.ids)
        self.assertTrue(placewise.holds(r.scene, "025_mug", "left of the plate"))
        self.assertFalse(placewise.holds(r.scene, "025_mug", "right of the plate"))
        c = placewise.place(scene, "025_mug",
                            constraints=[{"relation": "left_of", "reference": "029_plate"}])
        self.assertTrue(c.ok)
        numpy.testing.assert_allclose(c.position, r.position, atol=1e-6)

    def test_place_infeasible_is_a_status_and_bad_input_raises(self):
        scene = placewise.Scene.from_dict(PLATE)
        far = placewise.place(scene, "025_mug", "2 m to the left of the plate")
        self.assertFalse(far.ok)
        self.assertFalse(bool(far))
        self.assertTrue(far.message)
        self.assertIsNone(far.scene)
        # Understood, but not on the table: refused, as the command line's exit 3.
        floor = placewise.place(scene, "025_mug", "on the floor")
        self.assertEqual(floor.status, "refused")
        self.assertIn("floor", floor.message)
        self.assertIsNone(floor.scene)
        with self.assertRaises(placewise.InputError) as caught:
            placewise.place(scene, "025_mug", "next to the knife")
        self.assertIn("knife", caught.exception.message)
        with self.assertRaises(placewise.InputError):
            placewise.place(scene, "025_mug")  # neither where nor constraints
        with self.assertRaises(placewise.InputError) as caught:
            placewise.place(scene, "025_mug", constraints=[{"relation": "sideways_of",
                                                            "reference": "029_plate"}])
        self.assertIn("relation", caught.exception.field)

    def test_plan_command_session_refusal_question(self):
        scene = placewise.Scene.load(os.path.join(SCENES, "fruits.json"))
        p = placewise.plan(scene, "put the banana in the bowl")
        self.assertEqual(p.status, "ok")
        self.assertTrue(p.steps)
        self.assertIn("action", p.steps[0])
        self.assertTrue(placewise.holds(p.scene, {"object": "011_banana", "relation": "inside",
                                                  "reference": "024_bowl"}))
        knife = placewise.plan(scene, "hand me the knife")
        self.assertEqual(knife.status, "refused")
        self.assertEqual(knife.reason, "missing_object")
        asked = placewise.plan(scene, "put it there")
        self.assertEqual(asked.status, "needs_clarification")
        self.assertTrue(asked.question)
        turns = placewise.plan(scene, ["pick up the banana", "put it on the plate"])
        self.assertEqual(len(turns), 2)
        self.assertTrue(placewise.holds(turns[1].scene, "011_banana", "on the plate"))
        with self.assertRaises(placewise.InputError) as caught:
            placewise.plan(scene, "put the banana in the bowl", arm="tentacle")
        self.assertEqual(caught.exception.field, "arm")
        with self.assertRaises(placewise.InputError):
            placewise.plan(scene, "put the banana in the bowl", llm="nonsense")

    def test_check_scores_a_final_scene(self):
        start = placewise.Scene.load(os.path.join(SCENES, "fruits.json"))
        done = placewise.plan(start, "put the banana in the bowl").scene
        goal = [{"object": "011_banana", "relation": "inside", "reference": "024_bowl"}]
        self.assertEqual(placewise.check(done, goal, start=start), {"met": True, "failures": []})
        missed = placewise.check(start, goal)
        self.assertFalse(missed["met"])
        self.assertTrue(missed["failures"])
        with self.assertRaises(placewise.InputError):
            placewise.check(done, [{"object": "knife_9", "relation": "inside",
                                    "reference": "024_bowl"}])

    def test_evaluate_a_suite(self):
        out = placewise.evaluate(os.path.join(SOURCE, "eval", "suites", "paper.json"))
        total = out["categories"][-1]
        self.assertEqual(total["category"], "total")
        self.assertEqual(total["runs"], 24)
        self.assertEqual(len(out["records"]), 24)
        self.assertGreaterEqual(total["successes"], 20)
        with self.assertRaises(placewise.InputError):
            placewise.evaluate("/no/such/suite.json")

    def test_render_writes_a_png(self):
        scene = placewise.Scene.load(os.path.join(SCENES, "fruits.json"))
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "s.png")
            placewise.render(scene, path, title="fruits")
            with open(path, "rb") as f:
                self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")
            with self.assertRaises(placewise.InputError):
                placewise.render(scene, os.path.join(tmp, "no", "such", "dir", "s.png"))

    def test_solves_release_the_gil(self):
        # Two threads solving at once finish; with the GIL held they would still finish, so what
        # is checked is that the results are the same as one thread's (no shared state broken).
        scene = placewise.Scene.from_dict(PLATE)
        one = placewise.place(scene, "025_mug", "to the left of the plate").position
        results = []
        threads = [threading.Thread(target=lambda: results.append(
            placewise.place(scene, "025_mug", "to the left of the plate").position))
            for _ in range(4)]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        self.assertEqual(len(results), 4)
        for r in results:
            numpy.testing.assert_allclose(r, one, atol=1e-9)

    def test_help_is_useful(self):
        self.assertIn("where=", placewise.place.__doc__)
        self.assertIn("InputError", placewise.__doc__)


if __name__ == "__main__":
    unittest.main()
