"""placewise from Python: load a scene, place a mug, plan a command, score the result, draw it.

    export PYTHONPATH=$PWD/build/python      # or install the package (cmake --install)
    python3 examples/python/quickstart.py [OUT_DIR]
"""
import os
import sys

import placewise

here = os.path.dirname(os.path.abspath(__file__))
out = sys.argv[1] if len(sys.argv) > 1 else "."
scene = placewise.Scene.load(os.path.join(here, "..", "..", "scenes", "breakfast.json"))
print("objects:", ", ".join(scene.ids))

# Where would the mug go? Words or constraints; the answer says what holds and by how much.
r = placewise.place(scene, "025_mug", where="to the right of the plate")
if not r.ok:
    sys.exit(f"no place for the mug: {r.message}")
x, y, z = r.position
print(f"mug at ({x:.3f}, {y:.3f}, {z:.3f}), yaw {r.yaw:.2f}")
for check in r.checks:
    print(f"  {check['description']}: holds by {check['margin'] * 100:.1f} cm")

# A command, planned offline (no model server), and the scene it leaves.
p = placewise.plan(scene, "put the banana on the plate")
print(p.status, "-", p.final_answer)
for step in p.steps:
    if step["action"]:
        print("  ", step["action"], step["action_input"])

# Score it the way a suite would: goal terms on the final scene, nothing else moved.
goal = [{"object": "011_banana", "relation": "on_top_of", "reference": "029_plate"}]
verdict = placewise.check(p.scene, goal, start=scene)
print("goal met:", verdict["met"], verdict["failures"])

placewise.render(p.scene, os.path.join(out, "quickstart_after.png"), title="after")
sys.exit(0 if verdict["met"] else 1)
