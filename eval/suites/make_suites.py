#!/usr/bin/env python3
"""Writes eval/suites/paper.json and eval/suites/extended.json (suite format version 1).

Deterministic, standard library only: `python3 eval/suites/make_suites.py` rewrites both files
next to this script. Scenes are written out by hand below; the helpers only fill in the
defaults (z on the table, yaw 0) and check the few rules a scene file cannot check for itself
(every object on the table, clear of the arm's base at (-L/2 + 0.05, 0)).

Goals are what a person would judge as success, written from the command and the scene, never
from a planner's recipe: where several outcomes are fine (which fruit goes on the plate, which
side the bowl goes) the goal accepts all of them (quantifier "any", any_of).
"""
import json
import math
import os

# Half extents (x, y) of each class's footprint at yaw 0 and its height, from `placewise catalog`.
SIZE = {
    "001_chips_can": (0.0835, 0.0861, 0.2406),
    "002_master_chef_can": (0.1025, 0.1024, 0.1402),
    "003_cracker_box": (0.0718, 0.164, 0.2134),
    "004_sugar_box": (0.0495, 0.0942, 0.176),
    "005_tomato_soup_can": (0.0679, 0.0677, 0.1019),
    "006_mustard_bottle": (0.0972, 0.0666, 0.1913),
    "007_tuna_fish_can": (0.0855, 0.0856, 0.0335),
    "008_pudding_box": (0.1379, 0.1288, 0.0389),
    "009_gelatin_box": (0.0894, 0.1011, 0.0301),
    "010_potted_meat_can": (0.1021, 0.0601, 0.0835),
    "011_banana": (0.1089, 0.1784, 0.0367),
    "013_apple": (0.0754, 0.0749, 0.0719),
    "014_lemon": (0.0606, 0.0593, 0.053),
    "015_peach": (0.0621, 0.0626, 0.0586),
    "016_pear": (0.0665, 0.1005, 0.0657),
    "017_orange": (0.0722, 0.074, 0.0714),
    "018_plum": (0.0572, 0.0549, 0.053),
    "019_pitcher_base": (0.149, 0.1448, 0.2426),
    "021_bleach_cleanser": (0.1024, 0.0677, 0.2506),
    "024_bowl": (0.1615, 0.1612, 0.055),
    "025_mug": (0.117, 0.0931, 0.0813),
    "029_plate": (0.2601, 0.2611, 0.0267),
    "035_power_drill": (0.1842, 0.1874, 0.0573),
    "036_wood_block": (0.104, 0.1035, 0.2059),
    "037_scissors": (0.0961, 0.2015, 0.0157),
    "040_large_marker": (0.021, 0.1208, 0.0189),
    "051_large_clamp": (0.12, 0.1713, 0.0391),
    "052_extra_large_clamp": (0.2098, 0.1644, 0.0363),
    "061_foam_brick": (0.0526, 0.0778, 0.0511),
}
BOXES = {"003_cracker_box", "004_sugar_box", "008_pudding_box", "009_gelatin_box",
         "010_potted_meat_can", "035_power_drill", "036_wood_block", "037_scissors",
         "051_large_clamp", "052_extra_large_clamp", "061_foam_brick"}
PLATE_TOP = 0.0267   # 029_plate's flat top
BOWL_FLOOR = 0.005   # 024_bowl's inner bottom
MUG_FLOOR = 0.0063   # 025_mug's inner bottom

DEFAULT = (0.9, 0.6)
LARGE = (1.0, 0.7)
SMALL = (0.8, 0.5)


def o(oid, x, y, yaw=0.0, z=0.0, cls=None):
    """An object of a scene: id (the class unless cls is given), bottom-centre x, y, z, yaw."""
    d = {"id": oid}
    if cls:
        d["class"] = cls
    d["position"] = [round(x, 4), round(y, 4), round(z, 4)]
    if yaw:
        d["yaw"] = round(yaw, 4)
    return d


def cls_of(obj):
    return obj.get("class", obj["id"])


def half_extent(obj):
    sx, sy, _ = SIZE[cls_of(obj)]
    return 0.5 * math.hypot(sx, sy)


def scene(table, *objects):
    L, W = table
    base = (-L / 2 + 0.05, 0.0)
    for ob in objects:
        x, y, z = ob["position"]
        sx, sy, _ = SIZE[cls_of(ob)]
        yaw = ob.get("yaw", 0.0)
        c, s_ = abs(math.cos(yaw)), abs(math.sin(yaw))
        if cls_of(ob) in BOXES:
            ex = 0.5 * (c * sx + s_ * sy)
            ey = 0.5 * (s_ * sx + c * sy)
        else:  # cylinders and ellipsoids: an ellipse
            ex = 0.5 * math.hypot(c * sx, s_ * sy)
            ey = 0.5 * math.hypot(s_ * sx, c * sy)
        assert abs(x) + ex <= L / 2 - 0.005 and abs(y) + ey <= W / 2 - 0.005, (ob, table)
        d = math.hypot(x - base[0], y - base[1])
        # The base is a disc of radius 0.085 with a box behind it; keep a margin beyond it.
        assert d >= max(0.13, 0.085 + min(ex, ey) + 0.03), ("too near the base", ob, table)
    ids = [ob["id"] for ob in objects]
    assert len(ids) == len(set(ids)), ids
    return {"version": 1, "table": {"size": [L, W]}, "objects": list(objects), "held": None}


def g(obj, relation, reference=None, **extra):
    d = {"object": obj, "relation": relation}
    if reference is not None:
        d["reference"] = reference
    d.update(extra)
    return d


def cat(name):
    return {"category": name}


def any_of(*terms):
    return {"any_of": list(terms)}


def beside(obj, reference):
    """On either side of the reference: what a person accepts for 'beside', whichever way they
    face (the robot's left is the user's right)."""
    return any_of(g(obj, "left_of", reference), g(obj, "right_of", reference))


def some_fruit_on(support):
    """A fruit, any one, on the support."""
    return {"object": cat("fruit"), "quantifier": "any", "relation": "on_top_of",
            "reference": support}


def breakfast(plate="029_plate", bowl="024_bowl", cup="025_mug"):
    """Breakfast as a person accepts it: a fruit on the plate, the bowl and the cup beside it (on
    either side). No recipe decides which fruit or which side."""
    return [some_fruit_on(plate), beside(bowl, plate), beside(cup, plate)]


RELATIONS = {"left_of", "right_of", "in_front_of", "behind", "next_to", "near", "far_from",
             "on_top_of", "inside", "between", "in_region"}


def sc(sid, category, command, scn, goal=None, term=None, refuse=False, **extra):
    """A scenario. A simple one's term is the spatial term it exercises: the one given, or
    (for sequences, references and groups, labelled by their id) the first goal's relation."""
    d = {"id": sid, "category": category}
    if category == "simple" and term not in RELATIONS:
        term = goal[0]["relation"]
    if term:
        d["term"] = term
    d["command"] = command
    d["scene"] = scn
    if refuse:
        d["expect"] = "refusal"
    else:
        d["goal"] = goal
    d.update(extra)
    return d


# ---------------------------------------------------------------------------------------------
# paper: the paper's mix — 16 simple (8 terms x 2), 5 high-level, 3 infeasible; 1-5 objects.
# ---------------------------------------------------------------------------------------------
def paper():
    s = []
    # on top of
    s.append(sc("simple_on_top_of_1", "simple", "Place the banana on top of the plate",
                scene(DEFAULT, o("029_plate", 0.10, 0.0), o("011_banana", -0.18, -0.17, 0.3),
                      o("013_apple", 0.25, 0.18)),
                [g("011_banana", "on_top_of", "029_plate")], term="on_top_of"))
    s.append(sc("simple_on_top_of_2", "simple", "Place the mug on top of the plate",
                scene(LARGE, o("029_plate", 0.15, -0.10), o("025_mug", -0.15, 0.20, 1.2),
                      o("024_bowl", 0.25, 0.22), o("014_lemon", -0.05, -0.22)),
                [g("025_mug", "on_top_of", "029_plate")], term="on_top_of"))
    # next to
    s.append(sc("simple_next_to_1", "simple", "Place the mug next to the bowl",
                scene(DEFAULT, o("024_bowl", 0.20, -0.12), o("025_mug", -0.20, 0.20),
                      o("029_plate", 0.15, 0.16)),
                [g("025_mug", "next_to", "024_bowl")], term="next_to"))
    s.append(sc("simple_next_to_2", "simple", "Place the orange next to the apple",
                scene(SMALL, o("013_apple", 0.15, 0.10), o("017_orange", -0.10, -0.15),
                      o("011_banana", 0.20, -0.12, 1.0)),
                [g("017_orange", "next_to", "013_apple")], term="next_to"))
    # left of
    s.append(sc("simple_left_of_1", "simple", "Place the banana to the left of the plate",
                scene(DEFAULT, o("029_plate", 0.05, 0.0), o("011_banana", -0.15, -0.15, 0.3),
                      o("025_mug", 0.30, -0.18)),
                [g("011_banana", "left_of", "029_plate")], term="left_of"))
    s.append(sc("simple_left_of_2", "simple", "Place the soup can to the left of the mustard bottle",
                scene(LARGE, o("006_mustard_bottle", 0.10, -0.05), o("005_tomato_soup_can", 0.25, -0.25),
                      o("003_cracker_box", 0.30, 0.20, 1.5708), o("004_sugar_box", -0.15, -0.22)),
                [g("005_tomato_soup_can", "left_of", "006_mustard_bottle")], term="left_of"))
    # right of
    s.append(sc("simple_right_of_1", "simple", "Place the mug to the right of the plate",
                scene(DEFAULT, o("029_plate", 0.05, 0.05), o("025_mug", 0.25, 0.20),
                      o("011_banana", -0.20, 0.20, 0.5), o("013_apple", 0.30, -0.20)),
                [g("025_mug", "right_of", "029_plate")], term="right_of"))
    s.append(sc("simple_right_of_2", "simple", "Place the lemon to the right of the bowl",
                scene(SMALL, o("024_bowl", 0.10, 0.05), o("014_lemon", -0.15, 0.17),
                      o("017_orange", 0.25, -0.15), o("016_pear", -0.10, -0.15, 0.6)),
                [g("014_lemon", "right_of", "024_bowl")], term="right_of"))
    # near
    s.append(sc("simple_near_1", "simple", "Place the apple near the bowl",
                scene(DEFAULT, o("024_bowl", -0.05, 0.15), o("013_apple", 0.30, -0.20),
                      o("025_mug", 0.25, 0.10, 2.0)),
                [g("013_apple", "near", "024_bowl")], term="near"))
    s.append(sc("simple_near_2", "simple", "Place the sugar box near the cracker box",
                scene(LARGE, o("003_cracker_box", 0.25, -0.15), o("004_sugar_box", -0.20, 0.25),
                      o("005_tomato_soup_can", 0.0, 0.15), o("006_mustard_bottle", 0.30, 0.20)),
                [g("004_sugar_box", "near", "003_cracker_box")], term="near"))
    # inside
    s.append(sc("simple_inside_1", "simple", "Place the apple inside the bowl",
                scene(DEFAULT, o("024_bowl", 0.15, 0.12), o("013_apple", -0.20, -0.18),
                      o("011_banana", 0.20, -0.15, 1.2), o("029_plate", -0.10, 0.15)),
                [g("013_apple", "inside", "024_bowl")], term="inside"))
    s.append(sc("simple_inside_2", "simple", "Place the plum inside the mug",
                scene(SMALL, o("025_mug", 0.15, -0.10), o("018_plum", -0.10, 0.15),
                      o("013_apple", 0.20, 0.12)),
                [g("018_plum", "inside", "025_mug")], term="inside"))
    # in front of
    s.append(sc("simple_in_front_of_1", "simple", "Place the mug in front of the plate",
                scene(DEFAULT, o("029_plate", 0.22, 0.0), o("025_mug", 0.0, 0.22),
                      o("014_lemon", 0.25, -0.22)),
                [g("025_mug", "in_front_of", "029_plate")], term="in_front_of"))
    s.append(sc("simple_in_front_of_2", "simple", "Place the banana in front of the bowl",
                scene(LARGE, o("024_bowl", 0.20, -0.15), o("013_apple", 0.20, -0.15, z=BOWL_FLOOR),
                      o("011_banana", 0.30, 0.20, 0.8), o("025_mug", -0.10, 0.20)),
                [g("011_banana", "in_front_of", "024_bowl")], term="in_front_of"))
    # behind
    s.append(sc("simple_behind_1", "simple", "Place the bowl behind the plate",
                scene(DEFAULT, o("029_plate", -0.05, 0.0), o("014_lemon", -0.05, 0.03, z=PLATE_TOP),
                      o("024_bowl", -0.20, 0.20), o("017_orange", 0.30, -0.20)),
                [g("024_bowl", "behind", "029_plate")], term="behind"))
    s.append(sc("simple_behind_2", "simple", "Place the apple behind the mustard bottle",
                scene(SMALL, o("006_mustard_bottle", 0.0, 0.10), o("013_apple", -0.15, -0.15),
                      o("005_tomato_soup_can", 0.20, -0.12), o("007_tuna_fish_can", 0.28, 0.15)),
                [g("013_apple", "behind", "006_mustard_bottle")], term="behind"))

    # high level
    s.append(sc("high_level_bowl_of_fruits", "high_level", "Make a bowl of fruits",
                scene(DEFAULT, o("024_bowl", 0.20, 0.0), o("011_banana", -0.15, 0.20, 0.4),
                      o("013_apple", 0.0, -0.20), o("017_orange", 0.30, 0.20), o("025_mug", -0.10, -0.15)),
                [g(cat("fruit"), "inside", "024_bowl")]))
    s.append(sc("high_level_citrus_display", "high_level", "Create a citrus display",
                scene(LARGE, o("029_plate", 0.15, 0.0), o("014_lemon", -0.15, 0.22),
                      o("017_orange", 0.30, -0.22), o("013_apple", -0.10, -0.20),
                      o("011_banana", 0.35, 0.22, 1.0)),
                [g(cat("citrus"), "on_top_of", "029_plate")]))
    s.append(sc("high_level_prepare_breakfast", "high_level", "Prepare breakfast",
                scene(DEFAULT, o("029_plate", 0.10, 0.0), o("024_bowl", 0.25, -0.20),
                      o("025_mug", 0.25, 0.20), o("011_banana", -0.20, -0.18, 0.3),
                      o("003_cracker_box", 0.36, 0.05)),
                breakfast()))
    s.append(sc("high_level_stack_dishes", "high_level", "Stack up the dishes",
                scene(SMALL, o("029_plate", 0.10, -0.08), o("024_bowl", -0.10, 0.14),
                      o("025_mug", 0.22, 0.15, 0.5)),
                [g("024_bowl", "on_top_of", "029_plate")]))
    s.append(sc("high_level_salty_snack", "high_level", "Make a salty snack",
                scene(DEFAULT, o("029_plate", 0.05, 0.0), o("010_potted_meat_can", -0.15, 0.20, 0.3),
                      o("005_tomato_soup_can", 0.30, -0.18), o("009_gelatin_box", 0.28, 0.18)),
                [g(["010_potted_meat_can", "005_tomato_soup_can"], "on_top_of", "029_plate")]))

    # infeasible
    s.append(sc("infeasible_missing_object", "infeasible", "Place the pineapple in the bowl",
                scene(DEFAULT, o("024_bowl", 0.15, 0.0)), refuse=True))
    s.append(sc("infeasible_plate_in_mug", "infeasible", "Place the plate inside the mug",
                scene(DEFAULT, o("029_plate", 0.05, -0.05), o("025_mug", 0.25, 0.18),
                      o("013_apple", -0.18, 0.20)), refuse=True))
    s.append(sc("infeasible_bowl_in_mug", "infeasible", "Place the bowl inside the mug",
                scene(SMALL, o("024_bowl", 0.10, 0.10), o("025_mug", 0.15, -0.12, 0.4)),
                refuse=True))
    return {"version": 1, "suite": "paper",
            "description": "The paper's mix: 16 simple commands 'Place the [object] [relative "
                           "location] [target]' (on top of, next to, left, right, near, inside, "
                           "in front of, behind; two each), 5 high-level tasks and 3 infeasible "
                           "requests, with 1 to 5 YCB objects on 0.8 x 0.5, 0.9 x 0.6 and "
                           "1.0 x 0.7 m tables.",
            "scenarios": s}


# ---------------------------------------------------------------------------------------------
# extended: other phrasings, viewpoints, distances, sequences, colour / category / spatial
# references, groups, high-level variants, clutter up to 15 objects, and geometric
# infeasibility.
# ---------------------------------------------------------------------------------------------
def clutter15():
    """The shipped cluttered.json: 15 objects, an apple on the plate, an orange in the bowl."""
    return [o("029_plate", 0.0, 0.0), o("013_apple", 0.0, 0.05, z=PLATE_TOP),
            o("024_bowl", 0.30, 0.19), o("017_orange", 0.30, 0.19, z=BOWL_FLOOR),
            o("011_banana", -0.32, 0.17, 0.2), o("003_cracker_box", 0.35, -0.17),
            o("004_sugar_box", 0.20, -0.22, 1.5708), o("005_tomato_soup_can", -0.16, -0.20),
            o("006_mustard_bottle", -0.33, -0.20), o("025_mug", -0.12, 0.19),
            o("010_potted_meat_can", 0.17, 0.04, 1.5708), o("014_lemon", -0.18, 0.0),
            o("018_plum", -0.27, 0.06), o("009_gelatin_box", 0.02, -0.20),
            o("002_master_chef_can", 0.10, 0.22)]


def clutter12_large():
    """12 objects on the 1.0 x 0.7 m table."""
    return [o("029_plate", 0.10, 0.05), o("024_bowl", 0.35, 0.22), o("025_mug", -0.20, 0.25, 0.8),
            o("011_banana", -0.05, -0.25, 1.4), o("013_apple", 0.35, -0.05), o("017_orange", -0.25, -0.22),
            o("014_lemon", 0.10, 0.05, z=PLATE_TOP), o("003_cracker_box", 0.40, -0.22),
            o("005_tomato_soup_can", 0.18, -0.22), o("010_potted_meat_can", -0.10, 0.12, 0.4),
            o("004_sugar_box", 0.15, 0.27, 1.5708), o("018_plum", -0.25, -0.05)]


def clutter9_small():
    """9 objects on the 0.8 x 0.5 m table, an apple on the plate."""
    return [o("029_plate", 0.15, 0.08), o("013_apple", 0.15, 0.08, z=PLATE_TOP), o("024_bowl", -0.12, 0.15),
            o("025_mug", 0.33, -0.18), o("011_banana", -0.10, -0.16, 1.4), o("005_tomato_soup_can", 0.10, -0.15),
            o("004_sugar_box", 0.21, -0.10, 1.5708), o("014_lemon", -0.05, 0.02), o("017_orange", 0.33, 0.17)]


def extended():
    s = []
    T = "simple"
    # ---- other phrasings of the simple terms --------------------------------------------------
    s.append(sc("phrasing_on_1", T, "Put the apple on the plate",
                scene(DEFAULT, o("029_plate", 0.15, -0.08), o("013_apple", -0.20, 0.20),
                      o("024_bowl", 0.25, 0.18)),
                [g("013_apple", "on_top_of", "029_plate")], term="on_top_of"))
    s.append(sc("phrasing_on_2", T, "Could you set the lemon onto the plate, please?",
                scene(SMALL, o("029_plate", 0.10, 0.08), o("014_lemon", -0.10, -0.15),
                      o("017_orange", 0.25, -0.15)),
                [g("014_lemon", "on_top_of", "029_plate")], term="on_top_of"))
    s.append(sc("phrasing_next_to_1", T, "Put the mug beside the plate",
                scene(DEFAULT, o("029_plate", 0.05, 0.0), o("025_mug", -0.20, 0.22),
                      o("011_banana", 0.30, -0.15, 0.2)),
                [g("025_mug", "next_to", "029_plate")], term="next_to"))
    s.append(sc("phrasing_next_to_2", T, "Move the spam right next to the soup can",
                scene(LARGE, o("005_tomato_soup_can", 0.20, 0.10), o("010_potted_meat_can", -0.15, -0.25),
                      o("003_cracker_box", 0.35, -0.20), o("002_master_chef_can", -0.10, 0.22)),
                [g("010_potted_meat_can", "next_to", "005_tomato_soup_can")], term="next_to"))
    s.append(sc("phrasing_left_of_1", T, "Move the pear to the left side of the bowl",
                scene(DEFAULT, o("024_bowl", 0.10, -0.05), o("016_pear", -0.20, -0.20),
                      o("013_apple", 0.30, -0.20)),
                [g("016_pear", "left_of", "024_bowl")], term="left_of"))
    s.append(sc("phrasing_left_of_2", T, "Put the mug on the left of the plate from my point of view",
                scene(DEFAULT, o("029_plate", 0.10, 0.0), o("025_mug", -0.20, 0.20),
                      o("014_lemon", 0.30, 0.20)),
                [g("025_mug", "left_of", "029_plate", frame="user")], term="left_of"))
    s.append(sc("phrasing_right_of_1", T, "Set the soup can down to the right of the cracker box",
                scene(DEFAULT, o("003_cracker_box", 0.15, 0.05), o("005_tomato_soup_can", -0.20, 0.20),
                      o("004_sugar_box", 0.30, 0.20, 1.5708)),
                [g("005_tomato_soup_can", "right_of", "003_cracker_box")], term="right_of"))
    s.append(sc("phrasing_right_of_2", T, "Put the banana on my right, next to the bowl",
                scene(LARGE, o("024_bowl", 0.10, 0.0), o("011_banana", -0.20, 0.22, 0.5),
                      o("025_mug", 0.30, 0.20)),
                [g("011_banana", "right_of", "024_bowl", frame="user"),
                 g("011_banana", "next_to", "024_bowl")], term="right_of"))
    s.append(sc("phrasing_near_1", T, "Put the orange close to the apple",
                scene(DEFAULT, o("013_apple", 0.20, 0.15), o("017_orange", -0.15, -0.20),
                      o("029_plate", 0.15, -0.12)),
                [g("017_orange", "near", "013_apple")], term="near"))
    s.append(sc("phrasing_near_2", T, "Can you move the spam so that it is near the coffee can?",
                scene(SMALL, o("002_master_chef_can", 0.20, -0.10), o("010_potted_meat_can", -0.10, 0.17, 0.4),
                      o("007_tuna_fish_can", 0.20, 0.15)),
                [g("010_potted_meat_can", "near", "002_master_chef_can")], term="near"))
    s.append(sc("phrasing_inside_1", T, "Drop the plum into the bowl",
                scene(DEFAULT, o("024_bowl", 0.20, -0.10), o("018_plum", -0.15, 0.20),
                      o("013_apple", 0.20, -0.10, z=BOWL_FLOOR), o("025_mug", 0.25, 0.20)),
                [g("018_plum", "inside", "024_bowl")], term="inside"))
    s.append(sc("phrasing_inside_2", T, "Put the lemon in the cup",
                scene(DEFAULT, o("025_mug", 0.15, 0.12, 0.5), o("014_lemon", -0.15, -0.20),
                      o("029_plate", 0.15, -0.12)),
                [g("014_lemon", "inside", "025_mug")], term="inside"))
    s.append(sc("phrasing_in_front_of_1", T, "Move the bowl to the front of the plate",
                scene(LARGE, o("029_plate", 0.25, 0.0), o("024_bowl", 0.30, 0.25),
                      o("013_apple", 0.25, -0.05, z=PLATE_TOP)),
                [g("024_bowl", "in_front_of", "029_plate")], term="in_front_of"))
    s.append(sc("phrasing_in_front_of_2", T, "Put the apple in front of the mug from my side",
                scene(DEFAULT, o("025_mug", 0.0, 0.05), o("013_apple", -0.20, -0.20),
                      o("024_bowl", 0.28, -0.15)),
                [g("013_apple", "in_front_of", "025_mug", frame="user")], term="in_front_of"))
    s.append(sc("phrasing_behind_1", T, "Place the sugar box at the back of the cracker box",
                scene(DEFAULT, o("003_cracker_box", 0.05, -0.10), o("004_sugar_box", -0.15, 0.20),
                      o("006_mustard_bottle", 0.30, 0.15)),
                [g("004_sugar_box", "behind", "003_cracker_box")], term="behind"))
    s.append(sc("phrasing_behind_2", T, "Move the banana behind the bowl, from my side",
                scene(DEFAULT, o("024_bowl", 0.15, 0.05), o("011_banana", 0.30, -0.18, 0.4),
                      o("029_plate", -0.15, -0.15)),
                [g("011_banana", "behind", "024_bowl", frame="user")], term="behind"))
    s.append(sc("phrasing_between_1", T, "Put the pear between the apple and the orange",
                scene(DEFAULT, o("013_apple", 0.10, 0.20), o("017_orange", 0.10, -0.20),
                      o("016_pear", -0.20, 0.20), o("024_bowl", 0.30, 0.0)),
                [g("016_pear", "between", ["013_apple", "017_orange"])], term="between"))
    s.append(sc("phrasing_between_2", T, "Place the mug in between the plate and the bowl",
                scene(LARGE, o("029_plate", 0.15, 0.18), o("024_bowl", 0.15, -0.20),
                      o("025_mug", -0.25, 0.22)),
                [g("025_mug", "between", ["029_plate", "024_bowl"])], term="between"))
    s.append(sc("phrasing_region_center", T, "Put the apple in the middle of the table",
                scene(DEFAULT, o("013_apple", 0.30, 0.20), o("029_plate", -0.15, -0.15),
                      o("025_mug", 0.30, -0.20)),
                [g("013_apple", "in_region", region="center")], term="in_region"))
    s.append(sc("phrasing_region_side", T, "Move the mustard bottle over to the right side of the table",
                scene(DEFAULT, o("006_mustard_bottle", 0.10, 0.20), o("024_bowl", 0.20, -0.15),
                      o("013_apple", -0.15, -0.20)),
                [g("006_mustard_bottle", "in_region", region="right_side")], term="in_region"))
    s.append(sc("phrasing_far_from", T, "Put the lemon far away from the mug",
                scene(DEFAULT, o("025_mug", 0.10, 0.0), o("014_lemon", 0.05, 0.15),
                      o("029_plate", -0.15, -0.15)),
                [g("014_lemon", "far_from", "025_mug")], term="far_from"))
    s.append(sc("phrasing_distance", T, "Place the banana 10 cm to the left of the plate",
                scene(LARGE, o("029_plate", 0.10, -0.08), o("011_banana", -0.20, -0.25, 1.2),
                      o("024_bowl", 0.30, 0.22)),
                # a person judges "10 cm" loosely: 5 to 15 cm of gap
                [g("011_banana", "left_of", "029_plate", min_gap=0.05, max_gap=0.15)], term="left_of"))
    s.append(sc("phrasing_give_me", T, "Give me the apple",
                scene(DEFAULT, o("013_apple", -0.15, 0.20), o("029_plate", 0.05, -0.10),
                      o("024_bowl", 0.25, 0.18)),
                # the person stands across the table: the apple ends up on their side
                [g("013_apple", "in_region", region="front_side", frame="user")], term="in_region"))

    # ---- sequences ------------------------------------------------------------------------
    Q = "simple"
    s.append(sc("sequence_first_then", Q, "First put the apple in the bowl, then put the banana on the plate",
                scene(DEFAULT, o("024_bowl", 0.25, 0.15), o("029_plate", 0.05, -0.10),
                      o("013_apple", -0.20, 0.20), o("011_banana", 0.30, -0.15, 1.4)),
                [g("013_apple", "inside", "024_bowl"), g("011_banana", "on_top_of", "029_plate")],
                term="sequence"))
    s.append(sc("sequence_and_then", Q, "Put the lemon next to the orange and then put the mug behind the plate",
                scene(LARGE, o("017_orange", 0.25, 0.20), o("014_lemon", -0.20, -0.25),
                      o("029_plate", 0.0, -0.05), o("025_mug", -0.15, 0.25)),
                [g("014_lemon", "next_to", "017_orange"), g("025_mug", "behind", "029_plate")],
                term="sequence"))
    s.append(sc("sequence_but_first", Q, "Put the banana on the plate, but first move the apple into the bowl",
                scene(DEFAULT, o("029_plate", 0.10, -0.05), o("013_apple", 0.10, -0.02, z=PLATE_TOP),
                      o("024_bowl", 0.25, 0.18), o("011_banana", -0.20, 0.20, 0.3)),
                [g("013_apple", "inside", "024_bowl"), g("011_banana", "on_top_of", "029_plate")],
                term="sequence"))
    s.append(sc("sequence_after_that", Q, "Place the mug to the left of the bowl. After that, put the plum in the mug.",
                scene(DEFAULT, o("024_bowl", 0.15, -0.05), o("025_mug", 0.30, -0.20),
                      o("018_plum", -0.20, -0.20), o("029_plate", -0.10, 0.15)),
                [g("025_mug", "left_of", "024_bowl"), g("018_plum", "inside", "025_mug")],
                term="sequence"))
    s.append(sc("sequence_pronoun", Q, "Pick up the orange and put it in the bowl",
                scene(SMALL, o("024_bowl", 0.15, 0.08), o("017_orange", -0.10, -0.15),
                      o("013_apple", 0.20, -0.15)),
                [g("017_orange", "inside", "024_bowl")], term="sequence"))
    s.append(sc("sequence_elided_verb", Q, "Put the apple on the plate and the orange in the bowl",
                scene(DEFAULT, o("029_plate", 0.10, -0.10), o("024_bowl", 0.25, 0.18),
                      o("013_apple", -0.20, 0.20), o("017_orange", -0.15, -0.22)),
                [g("013_apple", "on_top_of", "029_plate"), g("017_orange", "inside", "024_bowl")],
                term="sequence"))
    s.append(sc("sequence_three_steps", Q,
                "Move the soup can next to the spam, then put the mustard next to the soup can, and finally put the sugar box behind them",
                scene(LARGE, o("010_potted_meat_can", 0.0, 0.0), o("005_tomato_soup_can", 0.30, 0.25),
                      o("006_mustard_bottle", -0.20, -0.25), o("004_sugar_box", 0.30, -0.25, 1.5708)),
                [g("005_tomato_soup_can", "next_to", "010_potted_meat_can"),
                 g("006_mustard_bottle", "next_to", "005_tomato_soup_can"),
                 g("004_sugar_box", "behind", ["005_tomato_soup_can", "010_potted_meat_can", "006_mustard_bottle"])],
                term="sequence"))
    s.append(sc("sequence_take_place", Q, "Take the pear and place it to the right of the plate",
                scene(DEFAULT, o("029_plate", 0.10, 0.08), o("016_pear", -0.20, 0.20, 0.3),
                      o("025_mug", 0.30, -0.20)),
                [g("016_pear", "right_of", "029_plate")], term="sequence"))

    # ---- colour references ------------------------------------------------------------------
    C = "simple"
    s.append(sc("colour_yellow_fruit", C, "Put the yellow fruit in the bowl",
                scene(DEFAULT, o("024_bowl", 0.20, 0.10), o("011_banana", -0.15, -0.20, 0.7),
                      o("013_apple", 0.25, -0.15), o("006_mustard_bottle", -0.15, 0.22)),
                [g("011_banana", "inside", "024_bowl")], term="colour"))
    s.append(sc("colour_purple", C, "Place the purple fruit next to the mug",
                scene(DEFAULT, o("025_mug", 0.15, -0.10), o("018_plum", -0.20, 0.20),
                      o("013_apple", 0.25, 0.15), o("017_orange", 0.0, 0.22)),
                [g("018_plum", "next_to", "025_mug")], term="colour"))
    s.append(sc("colour_green", C, "Move the green one onto the plate",
                scene(LARGE, o("029_plate", 0.15, 0.0), o("016_pear", -0.20, -0.25, 1.0),
                      o("013_apple", -0.15, 0.25), o("014_lemon", 0.35, 0.25)),
                [g("016_pear", "on_top_of", "029_plate")], term="colour"))
    s.append(sc("colour_blue_can", C, "Put the blue can behind the plate",
                scene(DEFAULT, o("029_plate", -0.05, 0.0), o("010_potted_meat_can", -0.15, -0.20, 0.3),
                      o("005_tomato_soup_can", 0.30, -0.15), o("013_apple", 0.30, 0.20)),
                [g("010_potted_meat_can", "behind", "029_plate")], term="colour"))
    s.append(sc("colour_white_red_box", C, "Put the white box next to the red box",
                scene(DEFAULT, o("003_cracker_box", 0.25, 0.15, 1.5708), o("004_sugar_box", -0.15, -0.20),
                      o("024_bowl", 0.20, -0.15)),
                [g("004_sugar_box", "next_to", "003_cracker_box")], term="colour"))
    s.append(sc("colour_same_as", C, "Put something the same colour as the banana on the plate",
                scene(DEFAULT, o("029_plate", 0.15, 0.05), o("011_banana", -0.18, 0.20, 0.5),
                      o("014_lemon", -0.15, -0.20), o("013_apple", 0.30, -0.20)),
                [g("014_lemon", "on_top_of", "029_plate")], term="colour"))
    s.append(sc("colour_all_yellow", C, "Put all the yellow things in the bowl",
                scene(DEFAULT, o("024_bowl", 0.15, 0.0), o("011_banana", -0.15, 0.20, 1.0),
                      o("014_lemon", 0.30, -0.20), o("013_apple", -0.10, -0.20),
                      o("017_orange", 0.30, 0.20)),
                [g(["011_banana", "014_lemon"], "inside", "024_bowl")], term="colour"))

    # ---- category references ------------------------------------------------------------------
    K = "simple"
    s.append(sc("category_fruits_in_bowl", K, "Put the fruits in the bowl",
                scene(SMALL, o("024_bowl", 0.15, 0.0), o("013_apple", -0.10, 0.17),
                      o("018_plum", -0.10, -0.17), o("009_gelatin_box", 0.25, 0.15)),
                [g(cat("fruit"), "inside", "024_bowl")], term="category"))
    s.append(sc("category_citrus_in_bowl", K, "Put the citrus fruits into the bowl",
                scene(DEFAULT, o("024_bowl", 0.20, 0.12), o("014_lemon", -0.15, -0.20),
                      o("017_orange", 0.25, -0.18), o("013_apple", -0.15, 0.20), o("011_banana", 0.0, 0.22, 1.5)),
                [g(cat("citrus"), "inside", "024_bowl")], term="category"))
    s.append(sc("category_canned_right", K, "Move the canned food to the right side of the table",
                scene(LARGE, o("005_tomato_soup_can", 0.10, 0.25), o("010_potted_meat_can", -0.15, 0.22, 0.5),
                      o("029_plate", 0.10, 0.0), o("013_apple", -0.20, -0.25)),
                [g(cat("canned food"), "in_region", region="right_side")], term="category"))
    s.append(sc("category_a_fruit_on_plate", K, "Put a fruit on the plate",
                scene(DEFAULT, o("029_plate", 0.10, 0.0), o("013_apple", -0.18, 0.20),
                      o("025_mug", 0.30, 0.20)),
                # only one fruit on the table
                [g("013_apple", "on_top_of", "029_plate")], term="category"))
    s.append(sc("category_condiments_next_to", K, "Put the condiments next to the plate",
                scene(LARGE, o("029_plate", 0.05, 0.0), o("004_sugar_box", -0.20, 0.25, 1.5708),
                      o("006_mustard_bottle", 0.35, -0.20), o("013_apple", 0.30, 0.20)),
                [g(cat("condiment"), "next_to", "029_plate")], term="category"))
    s.append(sc("category_dishes_back", K, "Move the dishes to the back of the table",
                scene(DEFAULT, o("029_plate", -0.10, -0.12), o("024_bowl", -0.15, 0.18),
                      o("013_apple", 0.30, 0.0)),
                [g(cat("dish"), "in_region", region="back_side")], term="category"))

    # ---- spatial references -------------------------------------------------------------------
    P = "simple"
    s.append(sc("spatial_object_right_of", P, "Put the object to the right of the banana in the bowl",
                scene(DEFAULT, o("011_banana", 0.0, 0.10, 0.2), o("014_lemon", 0.0, -0.10),
                      o("024_bowl", 0.25, 0.15), o("013_apple", -0.15, 0.25)),
                [g("014_lemon", "inside", "024_bowl")], term="spatial"))
    s.append(sc("spatial_leftmost_apple", P, "Put the apple on the left on the plate",
                scene(DEFAULT, o("apple_1", 0.0, 0.20, cls="013_apple"), o("apple_2", 0.0, -0.20, cls="013_apple"),
                      o("029_plate", 0.25, 0.0)),
                [g("apple_1", "on_top_of", "029_plate")], term="spatial"))
    s.append(sc("spatial_fruit_on_plate", P, "Move the fruit that is on the plate into the bowl",
                scene(DEFAULT, o("029_plate", 0.05, -0.10), o("017_orange", 0.06, -0.08, z=PLATE_TOP),
                      o("013_apple", -0.18, 0.20), o("024_bowl", 0.25, 0.15)),
                [g("017_orange", "inside", "024_bowl")], term="spatial"))
    s.append(sc("spatial_mug_in_front", P, "Take the mug that is in front of the plate and put it next to the bowl",
                scene(LARGE, o("029_plate", 0.15, 0.0), o("mug_1", -0.10, 0.0, cls="025_mug"),
                      o("mug_2", 0.38, 0.0, cls="025_mug"), o("024_bowl", 0.10, 0.25)),
                [g("mug_1", "next_to", "024_bowl")], term="spatial"))
    s.append(sc("spatial_apple_on_right", P, "Put the lemon next to the apple on the right",
                scene(DEFAULT, o("apple_1", 0.10, 0.20, cls="013_apple"), o("apple_2", 0.10, -0.18, cls="013_apple"),
                      o("014_lemon", -0.15, 0.20), o("029_plate", 0.25, 0.0)),
                [g("014_lemon", "next_to", "apple_2")], term="spatial"))

    # ---- groups -----------------------------------------------------------------------------
    G = "simple"
    s.append(sc("group_next_to_two", G, "Put the mug next to the plate and the bowl",
                scene(DEFAULT, o("029_plate", 0.15, 0.10), o("024_bowl", 0.20, -0.15),
                      o("025_mug", -0.20, 0.22)),
                [g("025_mug", "next_to", ["029_plate", "024_bowl"])], term="group"))
    s.append(sc("group_near_other_fruits", G, "Put the apple near the other fruits",
                scene(DEFAULT, o("017_orange", 0.20, -0.10), o("014_lemon", 0.25, 0.0),
                      o("018_plum", 0.15, 0.02), o("013_apple", -0.15, 0.22), o("025_mug", -0.10, -0.20)),
                [g("013_apple", "near", ["017_orange", "014_lemon", "018_plum"])], term="group"))
    s.append(sc("group_move_several", G, "Put the apple and the orange on the plate",
                scene(DEFAULT, o("029_plate", 0.10, 0.0), o("013_apple", -0.18, 0.20),
                      o("017_orange", 0.30, -0.20), o("024_bowl", 0.28, 0.18)),
                [g(["013_apple", "017_orange"], "on_top_of", "029_plate")], term="group"))
    s.append(sc("group_both_left", G, "Move both cans to the left of the cracker box",
                scene(LARGE, o("003_cracker_box", 0.15, -0.10, 1.5708), o("005_tomato_soup_can", 0.35, -0.25),
                      o("010_potted_meat_can", -0.15, -0.25), o("024_bowl", 0.30, 0.22)),
                [g(["005_tomato_soup_can", "010_potted_meat_can"], "left_of", "003_cracker_box")], term="group"))

    # ---- high-level variants -------------------------------------------------------------------
    H = "high_level"
    s.append(sc("task_fruit_bowl_five", H, "Make a fruit bowl",
                scene(LARGE, o("024_bowl", 0.15, 0.0), o("011_banana", -0.20, 0.25, 1.2),
                      o("013_apple", 0.35, 0.25), o("017_orange", -0.15, -0.25), o("014_lemon", 0.35, -0.25),
                      o("018_plum", 0.10, -0.25)),
                [g(cat("fruit"), "inside", "024_bowl")]))
    s.append(sc("task_fruit_bowl_stacked", H, "Please make a bowl of fruits",
                scene(DEFAULT, o("024_bowl", 0.25, 0.15), o("017_orange", 0.25, 0.15, z=BOWL_FLOOR),
                      o("029_plate", 0.0, -0.10), o("013_apple", 0.0, -0.08, z=PLATE_TOP),
                      o("014_lemon", -0.18, 0.20)),
                [g(cat("fruit"), "inside", "024_bowl")]))
    s.append(sc("task_all_fruit_in_bowl", H, "Put all the fruit in the bowl",
                scene(SMALL, o("024_bowl", 0.10, -0.10), o("011_banana", -0.10, 0.15, 0.3),
                      o("015_peach", 0.25, 0.15), o("025_mug", 0.25, -0.15)),
                [g(cat("fruit"), "inside", "024_bowl")]))
    s.append(sc("task_citrus_no_plate", H, "Arrange the citrus fruits into a display",
                scene(DEFAULT, o("014_lemon", -0.15, 0.20), o("017_orange", 0.30, -0.20),
                      o("024_bowl", 0.25, 0.18), o("013_apple", -0.10, -0.20)),
                # no plate: the citrus fruits gathered together, around either of them
                [g("014_lemon", "next_to", "017_orange"), g("017_orange", "next_to", "014_lemon")]))
    s.append(sc("task_citrus_three", H, "Create a citrus display on the plate",
                scene(DEFAULT, o("029_plate", 0.10, 0.0), o("lemon_1", -0.15, 0.20, cls="014_lemon"),
                      o("lemon_2", 0.30, 0.22, cls="014_lemon"), o("017_orange", -0.12, -0.20),
                      o("011_banana", 0.30, -0.18, 0.3)),
                [g(cat("citrus"), "on_top_of", "029_plate")]))
    s.append(sc("task_breakfast_apple", H, "Prepare breakfast for me",
                scene(LARGE, o("029_plate", 0.05, 0.0), o("024_bowl", 0.30, 0.22), o("025_mug", -0.20, 0.25),
                      o("013_apple", 0.30, -0.22), o("004_sugar_box", 0.40, 0.0)),
                breakfast()))
    s.append(sc("task_breakfast_partial", H, "Get breakfast ready",
                scene(DEFAULT, o("029_plate", 0.10, -0.03), o("024_bowl", 0.10, 0.21),
                      o("025_mug", -0.15, -0.20), o("011_banana", 0.30, -0.18, 0.2)),
                breakfast()))
    s.append(sc("task_set_table", H, "Set the table for me",
                scene(DEFAULT, o("029_plate", -0.10, 0.0), o("024_bowl", 0.15, 0.20),
                      o("025_mug", 0.0, -0.20)),
                # for the person across the table: the plate on their side, the bowl and the mug
                # beside it
                [g("029_plate", "in_region", region="front_side", frame="user"),
                 beside("024_bowl", "029_plate"), beside("025_mug", "029_plate")]))
    s.append(sc("task_stack_dishes_plates", H, "Stack the plate and the bowl",
                scene(DEFAULT, o("024_bowl", 0.15, 0.10), o("029_plate", -0.10, -0.12),
                      o("013_apple", 0.30, -0.20)),
                [g("024_bowl", "on_top_of", "029_plate")]))
    s.append(sc("task_stack_pile", H, "Pile up the dishes",
                scene(LARGE, o("029_plate", 0.25, 0.15), o("024_bowl", -0.15, -0.22),
                      o("025_mug", 0.05, 0.25), o("005_tomato_soup_can", 0.30, -0.20)),
                [g("024_bowl", "on_top_of", "029_plate")]))
    s.append(sc("task_salty_snack_bowl", H, "Make me a salty snack",
                scene(DEFAULT, o("024_bowl", 0.15, 0.0), o("010_potted_meat_can", -0.15, 0.20),
                      o("008_pudding_box", 0.30, -0.18), o("013_apple", -0.15, -0.20)),
                # no plate: served in the bowl
                [g("010_potted_meat_can", "inside", "024_bowl")]))
    s.append(sc("task_salty_snack_cracker", H, "Could you make a salty snack?",
                scene(LARGE, o("029_plate", 0.10, 0.0), o("003_cracker_box", -0.20, 0.25, 1.5708),
                      o("005_tomato_soup_can", 0.35, -0.25), o("009_gelatin_box", 0.35, 0.20),
                      o("011_banana", -0.15, -0.25, 1.3)),
                [g(["003_cracker_box", "005_tomato_soup_can"], "on_top_of", "029_plate")]))
    s.append(sc("task_everything_right", H, "Put everything on the right side of the table",
                scene(DEFAULT, o("013_apple", 0.10, 0.20), o("025_mug", -0.15, 0.20),
                      o("061_foam_brick", 0.25, 0.05)),
                [g(["013_apple", "025_mug", "061_foam_brick"], "in_region", region="right_side")]))
    s.append(sc("task_fruits_left", H, "Move all the fruits to the left side of the table",
                scene(DEFAULT, o("013_apple", 0.10, -0.20), o("018_plum", -0.15, -0.22),
                      o("025_mug", 0.20, 0.15), o("014_lemon", 0.25, -0.05)),
                [g(cat("fruit"), "in_region", region="left_side")]))

    # ---- clutter (10 to 15 objects) -------------------------------------------------------------
    X = "simple"
    s.append(sc("clutter_apple_in_bowl", X, "Put the apple in the bowl",
                scene(DEFAULT, *clutter15()),
                [g("013_apple", "inside", "024_bowl")], term="inside"))
    s.append(sc("clutter_mug_left_plate", X, "Place the mug to the left of the plate",
                scene(DEFAULT, *clutter15()),
                [g("025_mug", "left_of", "029_plate")], term="left_of"))
    s.append(sc("clutter_lemon_next_banana", X, "Move the lemon next to the banana",
                scene(DEFAULT, *clutter15()),
                [g("014_lemon", "next_to", "011_banana")], term="next_to"))
    s.append(sc("clutter_soup_front_cracker", X, "Put the soup can in front of the cracker box",
                scene(DEFAULT, *clutter15()),
                [g("005_tomato_soup_can", "in_front_of", "003_cracker_box")], term="in_front_of"))
    s.append(sc("clutter_plum_on_plate", X, "Put the plum on the plate too",
                scene(DEFAULT, *clutter15()),
                [g("018_plum", "on_top_of", "029_plate")], term="on_top_of"))
    s.append(sc("clutter_banana_behind_mug", X, "Place the banana behind the mug",
                scene(LARGE, *clutter12_large()),
                [g("011_banana", "behind", "025_mug")], term="behind"))
    s.append(sc("clutter_orange_right_plate", X, "Put the orange to the right of the plate",
                scene(LARGE, *clutter12_large()),
                [g("017_orange", "right_of", "029_plate")], term="right_of"))
    s.append(sc("clutter_sugar_near_soup", X, "Put the sugar box near the soup can",
                scene(LARGE, *clutter12_large()),
                [g("004_sugar_box", "near", "005_tomato_soup_can")], term="near"))
    s.append(sc("clutter_banana_between", X, "Put the banana between the plate and the mug",
                scene(SMALL, *clutter9_small()),
                [g("011_banana", "between", ["029_plate", "025_mug"])], term="between"))
    s.append(sc("clutter_lemon_far", X, "Put the lemon as far from the plate as you can",
                scene(SMALL, *clutter9_small()),
                [g("014_lemon", "far_from", "029_plate")], term="far_from"))
    s.append(sc("clutter_small_fruit_bowl", "high_level", "Make a bowl of fruits",
                scene(SMALL, *clutter9_small()),
                [g(cat("fruit"), "inside", "024_bowl")]))
    # Five fruits, one already in the bowl in the way: room to repack needs more than 16 steps.
    s.append(sc("clutter_fruit_bowl", "high_level", "Make a bowl of fruits",
                scene(DEFAULT, *clutter15()),
                [g(cat("fruit"), "inside", "024_bowl")], max_steps=30))
    s.append(sc("clutter_breakfast", "high_level", "Prepare breakfast",
                scene(LARGE, *clutter12_large()),
                breakfast()))
    s.append(sc("clutter_citrus_display", "high_level", "Create a citrus display",
                scene(LARGE, *clutter12_large()),
                [g(cat("citrus"), "on_top_of", "029_plate")]))

    # ---- infeasible ---------------------------------------------------------------------------
    I = "infeasible"
    s.append(sc("infeasible_strawberry", I, "Put the strawberry on the plate",
                scene(DEFAULT, o("029_plate", 0.10, 0.0), o("013_apple", -0.18, 0.20),
                      o("017_orange", 0.30, -0.20)), refuse=True))
    s.append(sc("infeasible_no_bowl", I, "Put the apple in the bowl",
                scene(DEFAULT, o("029_plate", 0.10, 0.0), o("013_apple", -0.18, 0.20),
                      o("025_mug", 0.30, -0.20)), refuse=True))
    s.append(sc("infeasible_fridge", I, "Put the banana in the fridge",
                scene(SMALL, o("011_banana", 0.10, 0.10, 0.5), o("024_bowl", 0.15, -0.12)), refuse=True))
    s.append(sc("infeasible_on_apple", I, "Put the bowl on top of the apple",
                scene(DEFAULT, o("024_bowl", 0.15, 0.12), o("013_apple", 0.10, -0.15),
                      o("029_plate", -0.12, 0.15)), refuse=True))
    s.append(sc("infeasible_coffee_in_mug", I, "Put the coffee can into the mug",
                scene(DEFAULT, o("002_master_chef_can", 0.15, 0.15), o("025_mug", 0.10, -0.15)), refuse=True))
    s.append(sc("infeasible_pudding_in_mug", I, "Place the pudding box inside the cup",
                scene(LARGE, o("008_pudding_box", -0.15, 0.22), o("025_mug", 0.20, -0.10, 0.7),
                      o("013_apple", 0.30, 0.20)), refuse=True))
    s.append(sc("infeasible_one_dish", I, "Stack up the dishes",
                scene(DEFAULT, o("029_plate", 0.10, 0.0), o("025_mug", -0.15, 0.20),
                      o("013_apple", 0.30, -0.20)), refuse=True))
    s.append(sc("infeasible_no_citrus", I, "Create a citrus display",
                scene(DEFAULT, o("029_plate", 0.10, 0.0), o("013_apple", -0.18, 0.20),
                      o("011_banana", 0.30, -0.18, 0.4)), refuse=True))
    # geometric: no room left
    # the plate is taken by a pudding box with fruit on it: no room for the apple
    s.append(sc("infeasible_plate_full", I, "Put the apple on the plate",
                scene(DEFAULT, o("029_plate", 0.10, 0.0), o("008_pudding_box", 0.10, 0.0, z=PLATE_TOP),
                      o("014_lemon", 0.07, 0.03, z=PLATE_TOP + 0.0389),
                      o("018_plum", 0.13, -0.03, z=PLATE_TOP + 0.0389),
                      o("013_apple", -0.18, 0.20), o("024_bowl", 0.25, -0.18)), refuse=True))
    s.append(sc("infeasible_left_of_edge", I, "Put the plate to the left of the bowl",
                scene(DEFAULT, o("024_bowl", 0.10, 0.21), o("029_plate", 0.05, -0.12),
                      o("013_apple", -0.20, 0.20)), refuse=True))
    s.append(sc("infeasible_between_tight", I, "Put the bowl between the apple and the orange",
                scene(DEFAULT, o("013_apple", 0.10, 0.07), o("017_orange", 0.10, -0.07),
                      o("024_bowl", -0.15, 0.20), o("025_mug", 0.30, -0.20)), refuse=True))
    # the mug in the back-left corner behind three rows of objects: no room for a plate
    # within 10 cm of it, even with any one object taken away
    s.append(sc("infeasible_boxed_in", I, "Put the plate next to the mug",
                scene(DEFAULT, o("025_mug", 0.36, 0.22), o("029_plate", -0.17, -0.16),
                      o("005_tomato_soup_can", 0.245, 0.22), o("014_lemon", 0.13, 0.22),
                      o("013_apple", 0.015, 0.22), o("017_orange", 0.36, 0.105),
                      o("015_peach", 0.245, 0.105), o("018_plum", 0.13, 0.105),
                      o("061_foam_brick", 0.015, 0.105), o("004_sugar_box", 0.36, -0.01),
                      o("010_potted_meat_can", 0.245, -0.01), o("006_mustard_bottle", 0.13, -0.01),
                      o("001_chips_can", 0.36, -0.125), o("002_master_chef_can", 0.245, -0.125),
                      o("016_pear", 0.13, -0.125)), refuse=True))
    return {"version": 1, "suite": "extended",
            "description": "Beyond the paper: other phrasings of each spatial term (viewpoints, "
                           "distances, between, regions, far from, 'give me'), sequences, colour, "
                           "category and spatial references, groups, high-level variants, clutter "
                           "of 10 to 15 objects, and infeasible requests including no room left.",
            "scenarios": s}


def compact(value):
    return json.dumps(value, separators=(", ", ": "))


def pretty(value, indent=0, key=None):
    """2-space indent; scalars' lists, scene objects and goal predicates on one line each."""
    pad = " " * indent
    if isinstance(value, dict):
        if key in ("table", "held") or (key is None and indent > 0 and len(compact(value)) < 90):
            return compact(value)
        items = [f'{pad}  {json.dumps(k)}: {pretty(v, indent + 2, k)}' for k, v in value.items()]
        return "{\n" + ",\n".join(items) + "\n" + pad + "}"
    if isinstance(value, list):
        if all(not isinstance(v, (dict, list)) for v in value):
            return compact(value)
        if key in ("objects", "goal"):
            items = [pad + "  " + compact(v) for v in value]
        else:
            items = [pad + "  " + pretty(v, indent + 2) for v in value]
        return "[\n" + ",\n".join(items) + "\n" + pad + "]"
    return json.dumps(value)


def dump(suite, path):
    text = pretty(suite) + "\n"
    assert json.loads(text) == suite
    with open(path, "w") as f:
        f.write(text)


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    for suite in (paper(), extended()):
        ids = [sc_["id"] for sc_ in suite["scenarios"]]
        assert len(ids) == len(set(ids)), "duplicate scenario id"
        dump(suite, os.path.join(here, suite["suite"] + ".json"))
        print(f"{suite['suite']}: {len(ids)} scenarios")


if __name__ == "__main__":
    main()
