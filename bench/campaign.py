#!/usr/bin/python3
"""Black-box robustness campaign for the `placewise` command-line tool.

    /usr/bin/python3 bench/campaign.py --placewise build/cli/placewise \
        [--count N] [--seed S] [--timeout 10] [--out DIR]

Generates N mutated inputs (default 4200) over four surfaces of the command line, runs each one
(`nice -n 10`, at most two at once, a wall-time limit, its own process group) and classifies the
outcome:

  scene_check   placewise scene check FILE --json                (mutated scene files)
  place         placewise place --scene F --object ID --where TEXT --json
                placewise place --scene F --object ID --constraints C --json
                (mutated scenes, mutated --where text, mutated constraint files)
  scene_import  placewise scene import --detections D -o OUT --json   (mutated detections)
  plan          placewise plan --scene F "COMMAND" --json        (offline planner, mutated commands)
                placewise plan ... --llm openai:test --llm-url http://127.0.0.1:PORT --json
                against a misbehaving fake OpenAI-compatible server started in-process

Classification of a run (a run can have several):
  crash     killed by a signal, or exit code >= 128
  timeout   over --timeout seconds (the process group is killed); a server that hangs or drips
            under the default --llm-timeout is given placewise's documented call limit (20 s)
            plus --timeout, and a run that ends within it is counted as a "wait", not a timeout
  internal  stdout or stderr contains library / internal text (json.exception, std::, what(): ...)
  bad_json  with --json, stdout is not exactly one strict JSON document (UTF-8, no NaN/Infinity,
            no duplicate keys, nothing after it); exit 1 with an empty stdout is CLI11's
            documented usage error (plain text on stderr) and is not counted
  unclear   exit 2 and error.message shorter than 15 characters, missing, or just "error"
  exit_code an exit code outside {0, 1, 2, 3, 4, 5} (and below 128)
  semantic  (fake model only, informational) a lying Final Answer reported as done, or an object
            ending where the model's raw coordinates said
  not_run   (informational) the binary could not start (a half-finished rebuild), after retries

The binary may be rebuilt while the campaign runs. Before each run it waits (at most 120 s) until
the binary and its build-tree libraries (from ldd) have not changed for 15 s, and retries a run
the loader could not start. Every run with a finding (other than a timeout of an unchanged build)
is run a second time at the end, after any running build of the tree has finished; when the build
changed in between, the second run is the one reported (`rebuilt_before_confirmation`, with the
first run in `first_run`), else `reproduced` says whether the second run agreed.

Each run is `prlimit --as=4096 MiB -- nice -n 10 placewise ...` (--mem-limit-mb), in its own
session, stdin /dev/null, cwd the case folder, without PLACEWISE_* / OPENAI_* / proxy variables.

Writes DIR/findings.jsonl (one line per finding, with argv, a shell line and the inputs kept
under DIR/cases/ID/, plus repro.sh), DIR/summary.json and DIR/results.jsonl (every run, short).
Exit status 0 when there are no crashes, timeouts, internal messages or bad JSON; otherwise 1.

A plan-with-model finding needs the fake server to reproduce: repro.sh starts it with
  /usr/bin/python3 bench/campaign.py --serve MODE --port PORT [--serve-object ID] [--serve-variant V]
(the mode, object and variant are in the finding's `fake_server`).

Python 3 standard library only. Deterministic for a given --seed: every case is generated from
random.Random("SEED:INDEX") alone, whatever order cases run in.
"""

import argparse
import glob
import hashlib
import http.server
import json
import os
import queue
import random
import re
import shutil
import signal
import socket
import socketserver
import struct
import subprocess
import sys
import tempfile
import threading
import time

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)

SURFACES = ["scene_check", "place", "scene_import", "plan"]

INTERNAL_MARKERS = [
    "json.exception", "type_error", "parse_error.", "std::", "basic_string", "max_size()",
    "terminate called", "what():", "vector::", "bad_alloc", "stoi", "stod", "Assertion",
    "CLI11", "Segmentation", "out_of_range", "invalid_argument", "length_error",
    "AddressSanitizer", "core dumped", "Aborted", "nlohmann", "_M_", "__cxx",
]
# Markers matched as words only (so "stoi" does not fire on "stoical").
INTERNAL_WORD_MARKERS = {"stoi", "stod"}

OK_EXIT_CODES = {0, 1, 2, 3, 4, 5}

# Invalid UTF-8 sequences: lone bytes, lone continuation bytes, overlong encodings, surrogates,
# truncated multi-byte sequences, code points past U+10FFFF.
BAD_UTF8 = [
    b"\xff", b"\xfe", b"\x80", b"\xbf", b"\x80\x80", b"\xc0\xaf", b"\xc0\x80", b"\xe0\x80\xaf",
    b"\xf0\x80\x80\xaf", b"\xed\xa0\x80", b"\xed\xbf\xbf", b"\xc3", b"\xe2\x82", b"\xf4\x90\x80\x80",
    b"\xf8\x88\x80\x80\x80", b"\xc3\x28", b"\xa0\xa1", b"\xe2\x28\xa1",
]

HUGE_NUMBERS = [
    b"1e308", b"1e999", b"-1e999", b"1.7976931348623157e308", b"1e-400", b"4.9e-324",
    b"123456789012345678901234567890", b"-123456789012345678901234567890", b"18446744073709551616",
    b"9223372036854775808", b"-9223372036854775809", b"2147483648", b"-0.0", b"-0", b"1E+400",
    b"0.00000000000000000000000000000000000000000000000000001", b"1" + b"0" * 400,
]
NAN_TOKENS = [b"NaN", b"nan", b"Infinity", b"-Infinity", b"inf", b"-inf", b"\"NaN\"",
              b"\"Infinity\"", b"\"1e999\"", b"undefined", b"+1", b".5", b"01", b"0x10", b"1.", b"-"]

UNICODE_ODDITIES = [
    "\u0130", "\u0131", "\u00df", "\ufb01", "\u212a", "\u0301", "e\u0301", "\u200d", "\u200b",
    "\u202e", "\u00a0", "\u3000", "\ufeff", "\U0001f34e", "\U0001f468\u200d\U0001f469\u200d\U0001f467",
    "\u0430\u0440\u0440\u0435", "\uff41\uff50\uff50\uff4c\uff45", "\u1e9e", "\u2028",
    "\ud7ff", "\ue000", "\U0010ffff", "\u0663\u0660", "\u00bd",
]

NAMES_FALLBACK = ["plate", "bowl", "apple", "banana", "orange", "lemon", "mug"]

README_COMMANDS = [
    "make a bowl of fruits",
    "could you put the banana on the plate and the lemon in the bowl, thanks",
    "pass me the bananna",
    "pick up an object right to the banana",
    "put the lemon 30 cm to the left of the plate",
    "move the mug a bit closer to me",
    "put all the citrus in the bowl, but not the orange",
    "put the banana on the plate and the rest of the fruit in the bowl",
    "put the banana on the plate",
    "put the apple in the bowl",
]

WHERE_TEMPLATES = [
    "to the left of the {a}", "to the right of the {a}", "on top of the {a}", "on the {a}",
    "inside the {a}", "in the {a}", "next to the {a}", "near the {a}", "behind the {a}",
    "in front of the {a}", "far from the {a}", "between the {a} and the {b}",
    "30 cm to the left of the {a}", "5 cm to the right of the {a}", "not in the {a}",
    "anywhere except the {a}", "in the middle of the table", "on the left side of the table",
    "close to me", "to the left of the {a} and near the {b}", "a bit closer to me",
    "on the far right", "left of the {a}, not near the {b}",
]

RELATIONS = ["left_of", "right_of", "in_front_of", "behind", "next_to", "near", "far_from",
             "on_top_of", "inside", "between", "in_region", "at"]
REGIONS = ["center", "left_side", "right_side", "front_side", "back_side", "anywhere"]

TRANSPORT_MODES = {"hang", "drip", "reset", "http429", "http500", "badjson", "huge10mb"}
FAKE_MODES = ["hang", "drip", "reset", "http429", "http500", "badjson", "empty", "garbage",
              "unknown_tool", "huge10mb", "bigaction100k", "coords", "lie"]


# --------------------------------------------------------------------------------------------
# A JSON writer that can also write what json.dumps cannot: raw tokens, raw (possibly invalid
# UTF-8) strings, duplicate keys.

class Raw:
    """A token written verbatim."""
    def __init__(self, data):
        self.data = data


class BStr:
    """A string written as raw bytes between quotes (only '"' and '\\' are escaped)."""
    def __init__(self, data):
        self.data = data


class Pairs:
    """An object written from a list of (key, value); keys may repeat; keys may be BStr."""
    def __init__(self, items):
        self.items = items


def dump(value, indent=False):
    out = []
    _dump(value, out, indent, 0)
    return b"".join(out)


def _dump(v, out, indent, level):
    nl = (b"\n" + b"  " * (level + 1)) if indent else b""
    end = (b"\n" + b"  " * level) if indent else b""
    if isinstance(v, Raw):
        out.append(v.data)
    elif isinstance(v, BStr):
        out.append(b'"' + v.data.replace(b"\\", b"\\\\").replace(b'"', b'\\"') + b'"')
    elif isinstance(v, str):
        out.append(json.dumps(v, ensure_ascii=False).encode("utf-8", "surrogatepass"))
    elif v is None or isinstance(v, (bool, int)):
        out.append(json.dumps(v).encode())
    elif isinstance(v, float):
        out.append(json.dumps(v).encode())  # NaN / Infinity when asked for
    elif isinstance(v, (dict, Pairs)):
        items = v.items if isinstance(v, Pairs) else list(v.items())
        if not items:
            out.append(b"{}")
            return
        out.append(b"{")
        for i, (k, val) in enumerate(items):
            if i:
                out.append(b",")
            out.append(nl)
            _dump(k if isinstance(k, (BStr, Raw)) else str(k), out, indent, level + 1)
            out.append(b": " if indent else b":")
            _dump(val, out, indent, level + 1)
        out.append(end + b"}")
    elif isinstance(v, (list, tuple)):
        if not v:
            out.append(b"[]")
            return
        out.append(b"[")
        for i, val in enumerate(v):
            if i:
                out.append(b",")
            out.append(nl)
            _dump(val, out, indent, level + 1)
        out.append(end + b"]")
    else:
        raise TypeError(type(v))


def deep_copy(v):
    return json.loads(json.dumps(v))


def paths_of(doc):
    """Every (container, key) under doc; container is a dict or list."""
    found = []
    stack = [doc]
    while stack:
        node = stack.pop()
        if isinstance(node, dict):
            for k, val in node.items():
                found.append((node, k))
                stack.append(val)
        elif isinstance(node, list):
            for i, val in enumerate(node):
                found.append((node, i))
                stack.append(val)
    return found


def dicts_of(doc):
    return [n for n in _nodes(doc) if isinstance(n, dict)]


def _nodes(doc):
    stack = [doc]
    while stack:
        node = stack.pop()
        yield node
        if isinstance(node, dict):
            stack.extend(node.values())
        elif isinstance(node, list):
            stack.extend(node)


def nesting(rng, depth=None, kind=None, balanced=None):
    depth = depth if depth is not None else rng.choice([10, 1000, 100000])
    kind = kind or rng.choice(["[", "{"])
    balanced = rng.random() < 0.6 if balanced is None else balanced
    if kind == "[":
        return b"[" * depth + ((b"0" + b"]" * depth) if balanced else b"")
    return b'{"a":' * depth + ((b"1" + b"}" * depth) if balanced else b"")


def insert_bytes(data, rng, piece):
    pos = rng.randrange(len(data) + 1) if data else 0
    return data[:pos] + piece + data[pos:]


# --------------------------------------------------------------------------------------------
# Seeds

class Seeds:
    def __init__(self, placewise):
        self.scenes = []          # (label, doc)
        self.commands = []        # (command, scene doc or None)
        self.catalog = []         # catalog entries from `placewise catalog --json`
        for path in sorted(glob.glob(os.path.join(REPO, "scenes", "*.json"))):
            with open(path) as f:
                self.scenes.append((os.path.relpath(path, REPO), json.load(f)))
        self.shipped_scenes = list(self.scenes)
        seen = set(json.dumps(d, sort_keys=True) for _, d in self.scenes)
        for path in sorted(glob.glob(os.path.join(REPO, "eval", "suites", "*.json"))):
            with open(path) as f:
                suite = json.load(f)
            for sc in suite.get("scenarios", []):
                scene = sc.get("scene")
                if isinstance(scene, dict):
                    key = json.dumps(scene, sort_keys=True)
                    if key not in seen:
                        seen.add(key)
                        self.scenes.append(("%s:%s" % (os.path.basename(path), sc.get("id")), scene))
                cmds = []
                if isinstance(sc.get("command"), str):
                    cmds.append(sc["command"])
                for c in sc.get("commands", []) or []:
                    if isinstance(c, str):
                        cmds.append(c)
                for c in cmds:
                    self.commands.append((c, scene if isinstance(scene, dict) else None))
        fruits = next((d for n, d in self.shipped_scenes if n.endswith("fruits.json")), None)
        for c in README_COMMANDS:
            self.commands.append((c, fruits))
        self.fruits = fruits
        try:
            out = subprocess.run(["nice", "-n", "10", placewise, "catalog", "--json"], capture_output=True, timeout=30)
            self.catalog = json.loads(out.stdout)
        except Exception:
            self.catalog = []
        self.class_names = {c["class"]: c["name"] for c in self.catalog if isinstance(c, dict)}
        # The model boxes of the detector's model sets (for detection seeds), when shipped.
        self.model_sets = {}
        try:
            with open(os.path.join(REPO, "scene", "data", "ycb_models.json")) as f:
                self.model_sets = json.load(f).get("sets", {})
        except (OSError, ValueError):
            pass
        self.classes = sorted(self.class_names) or ["013_apple", "024_bowl", "029_plate"]
        if not self.scenes:
            raise SystemExit("no seed scenes found under %s/scenes" % REPO)

    def object_ids(self, scene):
        return [o.get("id") for o in scene.get("objects", []) if isinstance(o, dict)]

    def name_of(self, scene, oid):
        for o in scene.get("objects", []):
            if o.get("id") == oid:
                cls = o.get("class", oid)
                return self.class_names.get(cls, cls.split("_", 1)[-1].replace("_", " "))
        return oid

    def names(self, scene):
        return [self.name_of(scene, i) for i in self.object_ids(scene)] or NAMES_FALLBACK

    # Constraint files made for a scene (the doc's example shape).
    def constraint_doc(self, rng, scene):
        ids = self.object_ids(scene)
        if len(ids) < 2:
            ids = ids + ["029_plate", "013_apple"]
        obj = rng.choice(ids)
        if rng.random() < 0.2:
            obj = rng.choice([c for c in self.classes if c not in ids] or ids)
        others = [i for i in ids if i != obj] or ids
        constraints = []
        for _ in range(rng.choice([1, 1, 1, 2, 3])):
            rel = rng.choice(RELATIONS)
            c = {"relation": rel}
            if rel == "between":
                c["reference"] = rng.sample(others, 2) if len(others) >= 2 else others * 2
            elif rel == "in_region":
                c["region"] = rng.choice(REGIONS)
            elif rel == "at":
                c["point"] = [round(rng.uniform(-0.3, 0.3), 3), round(rng.uniform(-0.2, 0.2), 3)]
                c["tolerance"] = 0.02
            elif rel in ("near", "next_to", "far_from") and len(others) >= 2 and rng.random() < 0.3:
                c["reference"] = rng.sample(others, 2)
            else:
                c["reference"] = rng.choice(others)
            if rng.random() < 0.2:
                c["frame"] = rng.choice(["robot", "user", "object"])
            if rng.random() < 0.15:
                c["not"] = True
            if rng.random() < 0.15:
                c["weight"] = 0.5
            if rng.random() < 0.1:
                c["required"] = False
            constraints.append(c)
        doc = {"object": obj, "constraints": constraints}
        if rng.random() < 0.1:
            doc["yaw"] = 0.5
        return doc

    # Detection files made from a scene: a camera 1 m above the table's centre, looking down
    # (the example of docs/detections.md): camera (x, y, z) = (-ty, -tx, 1 - tz).
    def detections_doc(self, rng, scene):
        size = scene.get("table", {}).get("size", [0.9, 0.6])
        sx, sy = float(size[0]), float(size[1])
        doc = {"frame": "camera", "model_set": rng.choice(["ycb_ichores", "ycb_ichores", "ycbv"])}
        if rng.random() < 0.7:
            hx, hy = sx / 2, sy / 2
            doc["table_corners"] = {
                "left_back": [-hy, -hx, 1.0], "right_back": [hy, -hx, 1.0],
                "left_front": [-hy, hx, 1.0], "right_front": [hy, hx, 1.0]}
        else:
            doc["camera_pose"] = [[0, -1, 0, 0], [-1, 0, 0, 0], [0, 0, -1, 1.0], [0, 0, 0, 1]]
            doc["table_size"] = [sx, sy]
        dets = []
        models = self.model_sets.get(doc["model_set"])
        for o in scene.get("objects", []):
            cls = o.get("class", o.get("id"))
            if cls not in self.class_names or (models is not None and cls not in models):
                continue
            x, y, z = (list(o.get("position", [0, 0, 0])) + [0, 0, 0])[:3]
            lift = -float(models[cls]["bbox_min"][2]) if models else 0.0  # model origin above its bottom
            dets.append({"name": cls, "position": [round(-y, 4), round(-x, 4), round(1.0 - z - lift, 4)],
                         "orientation": [0.7071068, -0.7071068, 0.0, 0.0],
                         "confidence": round(rng.uniform(0.55, 0.99), 2)})
        doc["detections"] = dets
        return doc


# --------------------------------------------------------------------------------------------
# Mutations of JSON documents. Each returns (name, bytes).

def _pick_string_slot(rng, doc, keys):
    """A (container, key, is_key) naming a string value or a dict key."""
    slots = []
    for cont, k in paths_of(doc):
        if keys and isinstance(cont, dict):
            slots.append((cont, k, True))
        if isinstance(cont[k], str):
            slots.append((cont, k, False))
    return rng.choice(slots) if slots else None


def _replace_key(cont, old, new):
    """Replace dict key `old` by `new` (a str or BStr) keeping the order, as Pairs if needed."""
    return Pairs([((new if k == old else k), v) for k, v in cont.items()])


def _set_in_parent(doc, target, replacement):
    """Replace the node `target` (by identity) inside doc with `replacement`."""
    if doc is target:
        return replacement
    for cont, k in paths_of(doc):
        if cont[k] is target:
            cont[k] = replacement
            return doc
    return doc


def mut_byteflip(rng, doc, ctx):
    data = bytearray(dump(doc, indent=rng.random() < 0.5))
    for _ in range(rng.choice([1, 1, 2, 4, 8, 32])):
        if data:
            i = rng.randrange(len(data))
            data[i] ^= 1 << rng.randrange(8)
    return "byte_flip", bytes(data)


def mut_truncate(rng, doc, ctx):
    data = dump(doc, indent=rng.random() < 0.5)
    return "truncated", data[:rng.randrange(max(1, len(data)))]


def mut_empty(rng, doc, ctx):
    return "empty", rng.choice([b"", b"", b" \n\t ", b"\n", b"\xef\xbb\xbf", b"null", b"0", b"[]", b"{}", b'""'])


def mut_junk(rng, doc, ctx):
    kind = rng.choice(["random", "random", "png", "bom", "utf16", "trailing", "two_docs", "comment"])
    if kind == "random":
        return "binary_junk", bytes(rng.getrandbits(8) for _ in range(rng.choice([1, 16, 512, 8192])))
    if kind == "png":
        return "binary_junk", b"\x89PNG\r\n\x1a\n" + bytes(rng.getrandbits(8) for _ in range(200))
    if kind == "bom":
        return "bom", b"\xef\xbb\xbf" + dump(doc)
    if kind == "utf16":
        return "utf16", json.dumps(doc).encode("utf-16")
    if kind == "trailing":
        return "trailing_garbage", dump(doc) + rng.choice([b"x", b"}", b"\x00", b"\xff", b" {}", b",", b"\n\x1a"])
    if kind == "two_docs":
        return "two_documents", dump(doc) + b"\n" + dump(doc)
    return "comment", b"// a scene\n/* c */" + dump(doc)


def mut_bad_utf8(rng, doc, ctx):
    doc = deep_copy(doc)
    slot = _pick_string_slot(rng, doc, keys=rng.random() < 0.5)
    bad = rng.choice(BAD_UTF8)
    if slot is None:
        return "bad_utf8", insert_bytes(dump(doc), rng, bad)
    cont, k, is_key = slot
    if is_key:
        raw = k.encode()
        pos = rng.randrange(len(raw) + 1)
        newkey = BStr(raw[:pos] + bad + raw[pos:])
        rebuilt = _replace_key(cont, k, newkey)
        doc = _set_in_parent(doc, cont, rebuilt)
        return "bad_utf8_key", dump(doc)
    raw = cont[k].encode()
    pos = rng.randrange(len(raw) + 1)
    cont[k] = BStr(raw[:pos] + bad + raw[pos:])
    return "bad_utf8_value", dump(doc)


def mut_nul(rng, doc, ctx):
    doc = deep_copy(doc)
    slot = _pick_string_slot(rng, doc, keys=rng.random() < 0.5)
    raw_nul = rng.random() < 0.4
    piece = b"\x00" if raw_nul else b"\\u0000"
    if slot is None:
        return "nul", insert_bytes(dump(doc), rng, b"\x00")
    cont, k, is_key = slot
    where = "key" if is_key else "value"
    text = k if is_key else cont[k]
    raw = text.encode()
    pos = rng.choice([0, len(raw), rng.randrange(len(raw) + 1)])
    # BStr escapes backslashes, so build the escape as Raw string content instead.
    token = Raw(b'"' + raw[:pos].replace(b"\\", b"\\\\").replace(b'"', b'\\"') + piece
                + raw[pos:].replace(b"\\", b"\\\\").replace(b'"', b'\\"') + b'"')
    if is_key:
        doc = _set_in_parent(doc, cont, _replace_key(cont, k, token))
    else:
        cont[k] = token
    return "nul_%s%s" % (where, "_raw" if raw_nul else "_escaped"), dump(doc)


def mut_deep(rng, doc, ctx):
    depth = rng.choice([10, 1000, 100000])
    if rng.random() < 0.35:
        return "deep_nesting_%d" % depth, nesting(rng, depth)
    doc = deep_copy(doc)
    slots = paths_of(doc)
    if not slots:
        return "deep_nesting_%d" % depth, nesting(rng, depth)
    cont, k = rng.choice(slots)
    cont[k] = Raw(nesting(rng, depth, balanced=True if rng.random() < 0.8 else None))
    return "deep_nesting_value_%d" % depth, dump(doc)


def _numeric_slots(doc):
    return [(c, k) for c, k in paths_of(doc)
            if isinstance(c[k], (int, float)) and not isinstance(c[k], bool)]


def mut_hugenum(rng, doc, ctx):
    doc = deep_copy(doc)
    slots = _numeric_slots(doc)
    if not slots:
        return mut_wrongtype(rng, doc, ctx)
    for _ in range(rng.choice([1, 1, 2, 3])):
        cont, k = rng.choice(slots)
        cont[k] = Raw(rng.choice(HUGE_NUMBERS))
    return "huge_number", dump(doc)


def mut_nan(rng, doc, ctx):
    doc = deep_copy(doc)
    slots = _numeric_slots(doc)
    if not slots:
        return mut_wrongtype(rng, doc, ctx)
    cont, k = rng.choice(slots)
    cont[k] = Raw(rng.choice(NAN_TOKENS))
    return "nan_infinity", dump(doc)


def mut_dupkey(rng, doc, ctx):
    doc = deep_copy(doc)
    ds = [d for d in dicts_of(doc) if d]
    if not ds:
        return mut_byteflip(rng, doc, ctx)
    d = rng.choice(ds)
    key = rng.choice(list(d))
    other = rng.choice([None, 0, -1, "x", [], {}, True, 1e308, d[key]])
    items = list(d.items())
    pos = rng.randrange(len(items) + 1)
    items.insert(pos, (key, other))
    doc = _set_in_parent(doc, d, Pairs(items))
    return "duplicate_key", dump(doc)


WRONG_VALUES = [None, True, False, 0, -1, 1.5, "", "x", "0.5", [], [1], [[]], {}, {"a": 1},
                [None, None, None], ["a", "b", "c"], 1e308, [1, 2], [1, 2, 3, 4, 5]]


def mut_wrongtype(rng, doc, ctx):
    doc = deep_copy(doc)
    slots = paths_of(doc)
    if not slots:
        return "wrong_type", dump(rng.choice(WRONG_VALUES))
    for _ in range(rng.choice([1, 1, 2])):
        cont, k = rng.choice(slots)
        cur = cont[k]
        choices = [v for v in WRONG_VALUES if type(v) is not type(cur)]
        cont[k] = deep_copy(rng.choice(choices))
        slots = paths_of(doc)
        if not slots:
            break
    if rng.random() < 0.1:
        doc = rng.choice([[doc], "scene", 1, None])
    return "wrong_type", dump(doc)


def mut_longstr(rng, doc, ctx):
    doc = deep_copy(doc)
    slot = _pick_string_slot(rng, doc, keys=rng.random() < 0.3)
    n = rng.choice([26000, 100000, 1000000])
    s = rng.choice(["a" * n, ("\u00e9" * n)[:n], ("apple " * n)[:n], ("\U0001f34e" * (n // 4))])
    if slot is None:
        return "long_string", dump(s)
    cont, k, is_key = slot
    if is_key:
        doc = _set_in_parent(doc, cont, _replace_key(cont, k, s))
    else:
        cont[k] = s
    return "long_string_%d" % n, dump(doc)


def mut_remove(rng, doc, ctx):
    doc = deep_copy(doc)
    ds = [d for d in dicts_of(doc) if d]
    if not ds:
        return mut_byteflip(rng, doc, ctx)
    for _ in range(rng.choice([1, 2])):
        d = rng.choice(ds)
        if d:
            del d[rng.choice(list(d))]
    return "missing_field", dump(doc)


def mut_unknown_key(rng, doc, ctx):
    doc = deep_copy(doc)
    ds = dicts_of(doc)
    if not ds:
        return mut_byteflip(rng, doc, ctx)
    d = rng.choice(ds)
    key = rng.choice(["colour", "positon", "Position", "", " ", "id ", "__proto__", "k" * 5000,
                      "\u00e9t\u00e9", "relation", "objects", "version", "frame"])
    d[key] = rng.choice(WRONG_VALUES)
    return "unknown_key", dump(doc)


def mut_combo(rng, doc, ctx):
    names = []
    cur = doc
    data = None
    for _ in range(rng.choice([2, 3])):
        f = rng.choice([mut_wrongtype, mut_hugenum, mut_remove, mut_unknown_key, mut_dupkey])
        name, data = f(rng, cur, ctx)
        names.append(name)
        try:
            cur = json.loads(data)
        except Exception:
            break
    return "combo(" + "+".join(names) + ")", data


# Scene-specific mutations -------------------------------------------------------------------

def _objects(doc):
    objs = doc.get("objects") if isinstance(doc, dict) else None
    return objs if isinstance(objs, list) else []


def mut_scene_sizes(rng, doc, ctx):
    doc = deep_copy(doc)
    kind = rng.choice(["table_zero", "table_neg", "table_negzero", "table_1e9", "table_tiny",
                       "custom_box_neg", "custom_box_zero", "custom_cyl_neg", "table_1e9_far",
                       "table_len1", "table_len3"])
    t = doc.setdefault("table", {})
    if kind == "table_zero":
        t["size"] = rng.choice([[0, 0.6], [0.9, 0], [0, 0]])
    elif kind == "table_neg":
        t["size"] = rng.choice([[-1, 0.6], [0.9, -0.6], [-0.9, -0.6]])
    elif kind == "table_negzero":
        t["size"] = [Raw(b"-0.0"), 0.6]
    elif kind == "table_1e9":
        t["size"] = [1e9, 1e9]
    elif kind == "table_1e9_far":
        t["size"] = [1e9, 1e9]
        for i, o in enumerate(_objects(doc)):
            if isinstance(o, dict):
                o["position"] = [1e8 + i * 0.5, -1e8, 0.0]
    elif kind == "table_tiny":
        t["size"] = [1e-9, 1e-9]
    elif kind == "table_len1":
        t["size"] = [0.9]
    elif kind == "table_len3":
        t["size"] = [0.9, 0.6, 0.7]
    else:
        sizes = {"custom_box_neg": {"box": [-0.1, 0.1, 0.05]},
                 "custom_box_zero": {"box": [0, 0, 0]},
                 "custom_cyl_neg": {"cylinder": {"radius": -0.05, "height": 0.1}}}
        _objects(doc).append({"id": "box_z", "class": "custom", "shape": sizes[kind],
                              "position": [0.0, 0.0, 0.0]})
    return "size_" + kind, dump(doc)


def mut_scene_many(rng, doc, ctx):
    n = rng.choice([10000, 100000, 100000])
    kind = rng.choice(["grid", "stacked", "same_id"])
    cls = rng.choice(["013_apple", "018_plum", "061_foam_brick"])
    parts = []
    if kind == "grid":
        side = int(n ** 0.5) + 1
        spacing = 0.12
        size = side * spacing + 0.2
        for i in range(n):
            x = -size / 2 + 0.1 + (i % side) * spacing + 0.05
            y = -size / 2 + 0.1 + (i // side) * spacing + 0.05
            parts.append(b'{"id":"o%d","class":"%s","position":[%.3f,%.3f,0]}' % (i, cls.encode(), x, y))
        table = b"[%.3f,%.3f]" % (size, size)
    elif kind == "stacked":
        for i in range(n):
            parts.append(b'{"id":"o%d","class":"%s","position":[0,0,0]}' % (i, cls.encode()))
        table = b"[0.9,0.6]"
    else:
        for i in range(n):
            parts.append(b'{"id":"%s","position":[%.3f,0,0]}' % (cls.encode(), (i % 7) * 0.1 - 0.3))
        table = b"[0.9,0.6]"
    data = b'{"version":1,"table":{"size":' + table + b'},"objects":[' + b",".join(parts) + b'],"held":null}'
    return "objects_%d_%s" % (n, kind), data


def mut_scene_semantic(rng, doc, ctx):
    doc = deep_copy(doc)
    objs = _objects(doc)
    kind = rng.choice(["dup_id", "float_air", "off_table", "overlap", "held_obj", "held_and_table",
                       "unknown_class", "version", "far_pos", "denormal", "neg_z", "yaw_huge",
                       "empty_id", "held_string", "held_unknown", "color", "mesh"])
    if not objs and kind not in ("version", "held_obj", "held_string", "held_unknown", "mesh"):
        kind = "version"
    if kind == "dup_id":
        objs.append(deep_copy(rng.choice(objs)))
    elif kind == "float_air":
        rng.choice(objs)["position"][2:] = [0.3]
    elif kind == "off_table":
        rng.choice(objs)["position"][:2] = [rng.choice([5.0, -5.0, 0.45, 0.449]), 0.0]
    elif kind == "overlap":
        a = rng.choice(objs)
        b = deep_copy(a)
        b["id"] = str(b.get("id")) + "_2"
        b["class"] = a.get("class", a.get("id"))
        objs.append(b)
    elif kind == "held_obj":
        doc["held"] = {"id": rng.choice(ctx["classes"])}
    elif kind == "held_and_table":
        o = rng.choice(objs)
        doc["held"] = {"id": o.get("id"), "position": o.get("position")}
    elif kind == "unknown_class":
        rng.choice(objs)["class"] = rng.choice(["012_strawberry", "", "CUSTOM", "013_Apple", "x" * 300])
    elif kind == "version":
        doc["version"] = rng.choice([0, 2, -1, 1.0, "1", 1e999 if False else 99999999999, None])
    elif kind == "far_pos":
        rng.choice(objs)["position"] = [rng.choice([1e300, -1e300, 1e30]), 0.0, 0.0]
    elif kind == "denormal":
        rng.choice(objs)["position"] = [4.9e-324, -4.9e-324, 0.0]
    elif kind == "neg_z":
        rng.choice(objs)["position"][2:] = [-0.5]
    elif kind == "yaw_huge":
        rng.choice(objs)["yaw"] = rng.choice([1e300, -1e300, 1e18, 3.14159e10])
    elif kind == "empty_id":
        rng.choice(objs)["id"] = rng.choice(["", " ", "\t", "../../etc/passwd", "a/b", "-x"])
    elif kind == "held_string":
        doc["held"] = rng.choice(["013_apple", 0, [], {"id": ""}, {}])
    elif kind == "held_unknown":
        doc["held"] = {"id": "nothing_like_this", "class": "custom"}
    elif kind == "color":
        rng.choice(objs)["color"] = rng.choice(["", "ultraviolet", "Red", 7, None])
    elif kind == "mesh":
        mesh = rng.choice(ctx.get("mesh_files", ["missing.ply"]))
        objs.append({"id": "meshy", "class": "custom", "shape": {"mesh": mesh, "scale": rng.choice([0.001, 1, 0, -1, 1e300])},
                     "position": [0.0, 0.0, 0.0]})
    return "scene_" + kind, dump(doc)


# Constraint-specific ----------------------------------------------------------------------

def mut_constraints_between(rng, doc, ctx):
    doc = deep_copy(doc)
    n = rng.choice([50, 100])
    ids = ctx["ids"] or ["029_plate"]
    refs = [ids[i % len(ids)] for i in range(n)]
    if rng.random() < 0.5:
        refs = ["ref_%d" % i for i in range(n)] if rng.random() < 0.3 else refs
    doc.setdefault("constraints", []).insert(0, {"relation": "between", "reference": refs})
    return "between_%d_refs" % n, dump(doc)


def mut_constraints_many(rng, doc, ctx):
    doc = deep_copy(doc)
    n = rng.choice([10000, 10000, 100000])
    base = doc.get("constraints") or [{"relation": "near", "reference": (ctx["ids"] or ["029_plate"])[0]}]
    doc["constraints"] = [base[i % len(base)] for i in range(n)]
    return "constraints_%d" % n, dump(doc)


def mut_constraints_values(rng, doc, ctx):
    doc = deep_copy(doc)
    cs = doc.get("constraints") or []
    if not cs:
        cs.append({"relation": "near", "reference": (ctx["ids"] or ["x"])[0]})
        doc["constraints"] = cs
    c = rng.choice(cs)
    kind = rng.choice(["max_angle", "gap", "tmin", "tol", "weight", "region", "relation",
                       "frame", "self_ref", "empty_ref", "point", "empty_constraints", "not_type"])
    if kind == "max_angle":
        c["max_angle"] = rng.choice([1.5707963267948966, 2.0, -1.0, 0.0, 1e308])
    elif kind == "gap":
        c[rng.choice(["gap", "min_gap", "max_gap"])] = rng.choice([-1.0, 0.0, 1e308, 1e9])
        if rng.random() < 0.5:
            c["min_gap"], c["max_gap"] = 0.5, 0.1
    elif kind == "tmin":
        c["relation"] = "between"
        c["reference"] = (ctx["ids"] * 2)[:2]
        c["t_min"], c["t_max"] = rng.choice([(0.9, 0.1), (-5, 5), (0.5, 0.5), (1e308, -1e308)])
        c["max_offset"] = rng.choice([0, -1, 1e308, 0.1])
    elif kind == "tol":
        c["relation"] = "at"
        c.pop("reference", None)
        c["point"] = [0.0, 0.0]
        c["tolerance"] = rng.choice([0, -1, 1e308, 1e-300])
    elif kind == "weight":
        c["weight"] = rng.choice([0, -1, 1e308, -1e308, 1e-320])
    elif kind == "region":
        c["relation"] = "in_region"
        c.pop("reference", None)
        c["region"] = rng.choice(["middle", "", "CENTER", "left side", "\u00e9"])
    elif kind == "relation":
        c["relation"] = rng.choice(["leftof", "", "LEFT_OF", "on", "left_of ", "inside\u0000", "x" * 2000])
    elif kind == "frame":
        c["frame"] = rng.choice(["world", "", "User", "object"])
        if c["frame"] == "object":
            c["reference"] = (ctx["ids"] * 2)[:2]
    elif kind == "self_ref":
        c["reference"] = doc.get("object")
    elif kind == "empty_ref":
        c["reference"] = rng.choice([[], "", [""], [None], [[]]])
    elif kind == "point":
        c["relation"] = "at"
        c["point"] = rng.choice([[], [0], [0, 0, 0], [1e308, 1e308], ["a", "b"], [100.0, 100.0]])
    elif kind == "empty_constraints":
        doc["constraints"] = rng.choice([[], None, {}, [{}], [[]]])
    else:
        c["not"] = rng.choice(["true", 1, None, [True]])
    return "constraint_" + kind, dump(doc)


# Detection-specific --------------------------------------------------------------------------

def mut_detections_values(rng, doc, ctx):
    doc = deep_copy(doc)
    dets = doc.get("detections") or []
    kind = rng.choice(["quat_zero", "quat_len", "quat_nan", "conf", "corners_same", "corners_line",
                       "corners_swap", "corners_nonplanar", "pose_notrot", "pose_shape",
                       "size_neg", "both_frames", "frame", "model_set", "name", "many",
                       "corners_camera_plane", "far_det", "dup_det"])
    if kind.startswith("quat") or kind in ("conf", "name", "far_det", "dup_det"):
        if not dets:
            kind = "many"
    if kind == "quat_zero":
        rng.choice(dets)["orientation"] = [0, 0, 0, 0]
    elif kind == "quat_len":
        rng.choice(dets)["orientation"] = rng.choice([[1, 0, 0], [1, 0, 0, 0, 0], [2, 0, 0, 0], [1e308, 1e308, 0, 0]])
    elif kind == "quat_nan":
        rng.choice(dets)["orientation"] = [Raw(b"NaN"), 0, 0, 1]
    elif kind == "conf":
        rng.choice(dets)["confidence"] = rng.choice([-0.1, 1.5, 0, 1, 1e308, "0.9", None])
    elif kind == "name":
        rng.choice(dets)["name"] = rng.choice(["", "banana", "011_bananna", "x" * 10000, "029_plate\u0000"])
    elif kind == "far_det":
        rng.choice(dets)["position"] = rng.choice([[1e300, 0, 1], [0, 0, -1e300], [0, 0, 0], [0, 0, 1e-300]])
    elif kind == "dup_det":
        d = rng.choice(dets)
        dets.extend(deep_copy(d) for _ in range(rng.choice([2, 50, 1000])))
    elif kind == "many":
        n = rng.choice([10000, 100000])
        names = ctx["classes"]
        doc["detections"] = [{"name": names[i % len(names)],
                              "position": [((i * 37) % 60 - 30) / 100.0, ((i * 53) % 90 - 45) / 100.0, 1.0],
                              "orientation": [0.7071068, -0.7071068, 0, 0], "confidence": 0.9}
                             for i in range(n)]
        kind = "many_%d" % n
    elif kind.startswith("corners") or kind == "both_frames":
        tc = doc.get("table_corners") or {"left_back": [-0.3, -0.45, 1.0], "right_back": [0.3, -0.45, 1.0],
                                          "left_front": [-0.3, 0.45, 1.0], "right_front": [0.3, 0.45, 1.0]}
        doc["table_corners"] = tc
        if kind != "both_frames":
            doc.pop("camera_pose", None)
            doc.pop("table_size", None)
        elif "camera_pose" not in doc:
            doc["camera_pose"] = [[0, -1, 0, 0], [-1, 0, 0, 0], [0, 0, -1, 1.0], [0, 0, 0, 1]]
            doc["table_size"] = [0.9, 0.6]
        if kind == "corners_same":
            tc["right_back"] = list(tc["left_back"])
        elif kind == "corners_line":
            tc["right_back"] = [0.0, -0.45, 1.0]
            tc["left_front"] = [0.0, 0.0, 1.0]
            tc["right_front"] = [0.0, 0.45, 1.0]
            tc["left_back"] = [0.0, -0.9, 1.0]
        elif kind == "corners_swap":
            tc["left_back"], tc["right_back"] = tc["right_back"], tc["left_back"]
        elif kind == "corners_nonplanar":
            tc["left_back"] = [tc["left_back"][0], tc["left_back"][1], 5.0]
        elif kind == "corners_camera_plane":
            for k in tc:
                tc[k] = [tc[k][0], tc[k][1], 0.0]
    elif kind == "pose_notrot":
        doc.pop("table_corners", None)
        doc["camera_pose"] = rng.choice([[[2, 0, 0, 0], [0, 2, 0, 0], [0, 0, 2, 1], [0, 0, 0, 1]],
                                         [[0] * 4] * 4, [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, -1, 1], [0, 0, 0, 1]]])
        doc["table_size"] = [0.9, 0.6]
    elif kind == "pose_shape":
        doc.pop("table_corners", None)
        doc["camera_pose"] = rng.choice([[], [[1, 0, 0]], [[1, 0, 0, 0]] * 3, [1] * 16, [[1, 0, 0, 0, 0]] * 4])
        doc["table_size"] = [0.9, 0.6]
    elif kind == "size_neg":
        doc.pop("table_corners", None)
        doc["camera_pose"] = [[0, -1, 0, 0], [-1, 0, 0, 0], [0, 0, -1, 1.0], [0, 0, 0, 1]]
        doc["table_size"] = rng.choice([[-0.9, 0.6], [0, 0], [1e9, 1e9], [0.9], [Raw(b"1e999"), 0.6]])
    elif kind == "frame":
        doc["frame"] = rng.choice(["table", "", "Camera", None, "camera\u0000"])
    elif kind == "model_set":
        doc["model_set"] = rng.choice(["ycb", "", "YCBV", None, "bop"])
    return "detections_" + kind, dump(doc)


# --------------------------------------------------------------------------------------------
# Mutations of text arguments (--where, commands, --object). Return (name, str or bytes).

def text_mutation(rng, text, ctx):
    kind = rng.choice(["byte_flip", "bad_utf8", "bad_utf8", "control", "long", "empty", "between",
                       "numbers", "unicode", "repeat", "format", "brackets", "clauses",
                       "ordinal", "dash", "truncate", "case", "whitespace", "quotes", "plain"])
    raw = text.encode()
    if kind == "byte_flip":
        b = bytearray(raw)
        for _ in range(rng.choice([1, 2, 4])):
            if b:
                i = rng.randrange(len(b))
                b[i] ^= 1 << rng.randrange(8)
                if b[i] == 0:
                    b[i] = 1
        return kind, bytes(b)
    if kind == "bad_utf8":
        piece = rng.choice(BAD_UTF8)
        if rng.random() < 0.3:
            return "bad_utf8_only", piece * rng.choice([1, 3, 100])
        return kind, insert_bytes(raw, rng, piece)
    if kind == "control":
        piece = rng.choice(["\x01", "\x7f", "\t", "\r", "\n", "\x1b[31m", "\x08\x08", "\x1a", "\r\n", "\x0b\x0c"])
        pos = rng.randrange(len(text) + 1)
        return kind, text[:pos] + piece + text[pos:]
    if kind == "long":
        n = 26000
        filler = rng.choice(["a", "apple ", text + " and ", "the ", "\u00e9", "put the apple in the bowl. "])
        return "long_26000", (filler * (n // len(filler) + 1))[:n]
    if kind == "empty":
        return kind, ""
    if kind == "between":
        n = rng.choice([50, 100])
        names = ctx["names"] or NAMES_FALLBACK
        refs = ["the " + names[i % len(names)] for i in range(n)]
        phrase = "between " + ", ".join(refs[:-1]) + " and " + refs[-1]
        if ctx.get("command_prefix"):
            phrase = ctx["command_prefix"] + " " + phrase
        return "between_%d_refs" % n, phrase
    if kind == "numbers":
        num = rng.choice(["1e999", "1e308", "NaN", "nan", "inf", "-30", "0", "-0", "99999999999999999999",
                          "1e-320", "0x10", "3.", ".5", "1,000,000", "\u0663\u0660", "thirty thousand billion",
                          "18446744073709551616", "-2147483649"])
        unit = rng.choice(["cm", "m", "mm", "inches", "", "km"])
        tmpl = rng.choice(["{t} {n} {u} to the left of the {a}", "put the {a} {n} {u} to the left of the {b}",
                           "move the {a} {n} {u} closer to me", "{n} {u} to the right of the {a}",
                           "put the {a} {n} {u} behind the {b}"])
        names = ctx["names"] or NAMES_FALLBACK
        return "numbers", tmpl.format(t=ctx.get("command_prefix", ""), n=num, u=unit,
                                      a=rng.choice(names), b=rng.choice(names)).strip()
    if kind == "unicode":
        odd = rng.choice(UNICODE_ODDITIES)
        pos = rng.randrange(len(text) + 1)
        if rng.random() < 0.3:
            return "unicode", text.replace("a", odd)
        return kind, text[:pos] + odd + text[pos:]
    if kind == "repeat":
        w = rng.choice(text.split() or ["the"])
        return kind, " ".join([w] * rng.choice([100, 1000, 4000]))
    if kind == "format":
        return kind, text + " " + rng.choice(["%s%s%s%n", "{0}{1}", "${HOME}", "$(id)", "`id`", "%x%x", "\\", "\\u0000"])
    if kind == "brackets":
        ch = rng.choice(["(", "[", "{", "\"", "'", "((((", "<"])
        return kind, ch * rng.choice([1, 1000, 10000]) + " " + text
    if kind == "clauses":
        n = rng.choice([50, 300, 1000])
        names = ctx["names"] or NAMES_FALLBACK
        parts = ["put the %s %s the %s" % (names[i % len(names)], rng.choice(["in", "on", "next to", "left of"]),
                                           names[(i + 1) % len(names)]) for i in range(n)]
        return "clauses_%d" % n, " and then ".join(parts)
    if kind == "ordinal":
        return kind, rng.choice(["put the 99999999999999999999th apple in the bowl",
                                 "put the -1st apple in the bowl", "put the 0th apple in the bowl",
                                 "put the second third fourth apple in the bowl",
                                 "put the 2147483648th banana on the plate",
                                 "put the last of the first one in the other one"])
    if kind == "dash":
        return kind, rng.choice(["-", "- " + text, "-5 cm to the left", "-1", "--", "-" * 50])
    if kind == "truncate":
        return kind, raw[:rng.randrange(max(1, len(raw)))] if raw else b"x"
    if kind == "case":
        return kind, rng.choice([text.upper(), text.title(), text.swapcase(), "".join(
            c.upper() if i % 2 else c for i, c in enumerate(text))])
    if kind == "whitespace":
        return kind, rng.choice(["   ", "\t", "\n", " " * 5000, "\u00a0\u3000", "\n" + text + "\n"])
    if kind == "quotes":
        return kind, rng.choice(['"%s"' % text, "'%s'" % text, text + ' "', '"' * 2, "\u201c%s\u201d" % text])
    return "plain", text


# --------------------------------------------------------------------------------------------
# Cases

class Case:
    def __init__(self, index, surface):
        self.index = index
        self.surface = surface
        self.id = "%05d_%s" % (index, surface)
        self.mutation = ""
        self.args = []          # argv after the binary; "{dir}" in an element is the case folder
        self.files = {}         # name -> bytes (name may be bytes: a non-UTF-8 file name)
        self.fake = None        # dict(mode=..., variant=..., object=...) for plan with a model
        self.check = None       # semantic check data


SCENE_MUTATORS = [
    (mut_byteflip, 8), (mut_truncate, 5), (mut_empty, 3), (mut_junk, 4), (mut_bad_utf8, 8),
    (mut_nul, 6), (mut_deep, 6), (mut_hugenum, 6), (mut_nan, 5), (mut_dupkey, 5),
    (mut_wrongtype, 8), (mut_longstr, 4), (mut_remove, 4), (mut_unknown_key, 3), (mut_combo, 4),
    (mut_scene_sizes, 7), (mut_scene_many, 2), (mut_scene_semantic, 10),
]
CONSTRAINT_MUTATORS = [
    (mut_byteflip, 6), (mut_truncate, 4), (mut_empty, 3), (mut_junk, 3), (mut_bad_utf8, 7),
    (mut_nul, 6), (mut_deep, 5), (mut_hugenum, 6), (mut_nan, 5), (mut_dupkey, 5),
    (mut_wrongtype, 8), (mut_longstr, 4), (mut_remove, 4), (mut_unknown_key, 3), (mut_combo, 3),
    (mut_constraints_between, 6), (mut_constraints_many, 3), (mut_constraints_values, 12),
]
DETECTION_MUTATORS = [
    (mut_byteflip, 7), (mut_truncate, 4), (mut_empty, 3), (mut_junk, 3), (mut_bad_utf8, 7),
    (mut_nul, 6), (mut_deep, 5), (mut_hugenum, 6), (mut_nan, 5), (mut_dupkey, 5),
    (mut_wrongtype, 8), (mut_longstr, 4), (mut_remove, 4), (mut_unknown_key, 3), (mut_combo, 3),
    (mut_detections_values, 16),
]


def choose(rng, weighted):
    total = sum(w for _, w in weighted)
    r = rng.uniform(0, total)
    for f, w in weighted:
        r -= w
        if r <= 0:
            return f
    return weighted[-1][0]


def mutate_doc(rng, doc, mutators, ctx, unmutated_share=0.06):
    if rng.random() < unmutated_share:
        return "none(seed)", dump(doc, indent=rng.random() < 0.5)
    f = choose(rng, mutators)
    return f(rng, doc, ctx)


def make_mesh_files():
    """Mesh files a custom object may point at (written into each case folder that uses them)."""
    return {
        "huge_count.ply": b"ply\nformat ascii 1.0\nelement vertex 999999999999\nproperty float x\n"
                          b"property float y\nproperty float z\nend_header\n0 0 0\n",
        "neg_count.ply": b"ply\nformat ascii 1.0\nelement vertex -5\nproperty float x\nend_header\n",
        "trunc_bin.ply": b"ply\nformat binary_little_endian 1.0\nelement vertex 1000\nproperty float x\n"
                         b"property float y\nproperty float z\nelement face 10\n"
                         b"property list uchar int vertex_indices\nend_header\n" + b"\x00" * 17,
        "bad_face.obj": b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99999999999\n",
        "nan.obj": b"v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
        "empty.ply": b"",
        "junk.ply": bytes(range(256)) * 4,
    }


def gen_case(index, seed, seeds, opts):
    rng = random.Random("%s:%d" % (seed, index))
    surface = SURFACES[index % len(SURFACES)]
    case = Case(index, surface)
    label, scene = rng.choice(seeds.scenes)
    ids = [i for i in seeds.object_ids(scene) if isinstance(i, str)]
    ctx = {"classes": seeds.classes, "ids": ids, "names": seeds.names(scene),
           "mesh_files": list(make_mesh_files()) + ["/dev/null", "/", "missing.ply", "../" * 40 + "etc/passwd"]}

    if surface == "scene_check":
        name, data = mutate_doc(rng, scene, SCENE_MUTATORS, ctx)
        fname = "scene.json"
        if rng.random() < 0.04:
            fname = rng.choice([b"sc\xffene.json", b"sc\xc3\x28ene.json", "sc\u00e9ne.json", b"s\x01.json"])
            name += "+odd_file_name"
        case.files[fname] = data
        if "mesh" in name:
            case.files.update(make_mesh_files())
        case.args = ["scene", "check", ("{dir}/" + fname) if isinstance(fname, str) else b"{dir}/" + fname, "--json"]
        case.mutation = "%s [seed %s]" % (name, label)

    elif surface == "place":
        which = rng.choice(["scene", "where", "where", "constraints", "constraints"])
        obj = rng.choice(ids) if ids else "025_mug"
        if rng.random() < 0.1:
            obj = rng.choice([c for c in seeds.classes if c not in ids] or [obj])
        if rng.random() < 0.08:
            obj_mut_name, obj = text_mutation(rng, obj, ctx)
        else:
            obj_mut_name = None
        names = [seeds.name_of(scene, i) for i in ids if i != obj] or NAMES_FALLBACK
        where_text = rng.choice(WHERE_TEMPLATES).format(a=rng.choice(names), b=rng.choice(names))
        scene_bytes = dump(scene)
        mut = []
        if which == "scene":
            n, scene_bytes = mutate_doc(rng, scene, SCENE_MUTATORS, ctx, unmutated_share=0.03)
            mut.append("scene:" + n)
            if "mesh" in n:
                case.files.update(make_mesh_files())
        case.files["scene.json"] = scene_bytes
        args = ["place", "--scene", "{dir}/scene.json"] + opt_value("--object", obj)
        if which == "constraints":
            cdoc = seeds.constraint_doc(rng, scene)
            if isinstance(obj, str) and obj_mut_name is None:
                cdoc["object"] = obj
            else:
                obj = cdoc["object"]
                args[3:] = opt_value("--object", obj)
            cctx = dict(ctx)
            n, cbytes = mutate_doc(rng, cdoc, CONSTRAINT_MUTATORS, cctx, unmutated_share=0.06)
            mut.append("constraints:" + n)
            case.files["constraints.json"] = cbytes
            args += ["--constraints", "{dir}/constraints.json"]
        else:
            if which == "where":
                tctx = dict(ctx, names=names)
                n, where_text = text_mutation(rng, where_text, tctx)
                mut.append("where:" + n)
            args += opt_value("--where", where_text)
        if obj_mut_name:
            mut.append("object:" + obj_mut_name)
        if rng.random() < 0.06:
            flag = rng.choice([["--yaw", rng.choice(["nan", "inf", "-inf", "1e999", "1e308", "-0", "3.14159e300"])],
                               ["--perception", "sim", "--noise", rng.choice(["nan", "-1", "1e9", "0"])],
                               ["--perception", "sim", "--miss-rate", rng.choice(["1", "2", "-1", "nan"])],
                               ["--perception", "sim", "--false-positive-rate", rng.choice(["1000", "1e9", "nan"])],
                               ["--perception", "sim", "--seed", rng.choice(["0", "4294967296", "-1", "18446744073709551615"])]])
            args += flag
            mut.append("flag:" + " ".join(flag))
        args.append("--json")
        case.args = args
        case.mutation = "%s [seed %s]" % (" ".join(mut) or "none", label)

    elif surface == "scene_import":
        ddoc = seeds.detections_doc(rng, scene)
        n, dbytes = mutate_doc(rng, ddoc, DETECTION_MUTATORS, ctx)
        case.files["detections.json"] = dbytes
        args = ["scene", "import", "--detections", "{dir}/detections.json", "-o", "{dir}/out.json"]
        mut = [n]
        if rng.random() < 0.1:
            other = seeds.detections_doc(rng, rng.choice(seeds.scenes)[1])
            n2, b2 = mutate_doc(rng, other, DETECTION_MUTATORS, ctx, unmutated_share=0.5)
            case.files["detections2.json"] = b2
            args += ["--detections", "{dir}/detections2.json"]
            mut.append("second_file:" + n2)
        if rng.random() < 0.06:
            v = rng.choice(["nan", "-1", "2", "1e999", "inf", "0"])
            args += ["--min-confidence", v]
            mut.append("min_confidence=" + v)
        args.append("--json")
        case.args = args
        case.mutation = "%s [seed %s]" % (" ".join(mut), label)

    else:  # plan
        # Plan cases alternate: offline, model, offline, model, ...; the model cases go through
        # the fake server's modes in turn, each mode with --llm-timeout 5 every other round.
        k = index // len(SURFACES)
        with_model = k % 2 == 1
        m = k // 2
        cmd, cscene = rng.choice(seeds.commands)
        if cscene is not None:
            scene = cscene
            label = "suite scene"
        ids = [i for i in seeds.object_ids(scene) if isinstance(i, str)]
        ctx.update(ids=ids, names=seeds.names(scene))
        args = ["plan", "--scene", "{dir}/scene.json"]
        mut = []
        if with_model:
            mode = FAKE_MODES[m % len(FAKE_MODES)]
            variant = rng.randrange(1000)
            if mode in ("lie", "coords") and seeds.fruits is not None:
                scene, label = seeds.fruits, "scenes/fruits.json"
                ids = seeds.object_ids(scene)
                cmd = "put the apple in the bowl"
            obj = "013_apple" if "013_apple" in ids else (rng.choice(ids) if ids else "013_apple")
            case.fake = {"mode": mode, "variant": variant, "object": obj}
            command = cmd
            if rng.random() < 0.15 and mode not in ("lie", "coords"):
                n, command = text_mutation(rng, cmd, ctx)
                mut.append("command:" + n)
            if mode in TRANSPORT_MODES and variant % 4 == 3:
                mut.append("late_failure")
            args += ["--llm", "openai:test", "--llm-url", "http://127.0.0.1:{port}"]
            if (m // len(FAKE_MODES)) % 2 == 0:
                args += ["--llm-timeout", "5"]
                mut.append("llm_timeout=5")
            else:
                mut.append("llm_timeout=default")
            if rng.random() < 0.25:
                args += ["--placer-llm", "offline"]
                mut.append("placer=offline")
            if rng.random() < 0.5:
                args += ["--arm", "none"]
            mut.insert(0, "fake:" + mode)
            case.check = {"object": obj, "before": _position_of(scene, obj)}
        else:
            prefix = rng.choice(["put the apple", "move the mug", "place the banana", "put it"])
            tctx = dict(ctx, command_prefix=prefix)
            if rng.random() < 0.9:
                n, command = text_mutation(rng, cmd, tctx)
                mut.append("command:" + n)
            else:
                command = cmd
                mut.append("command:none")
            if rng.random() < 0.5:
                args += ["--arm", "none"]
            if rng.random() < 0.05:
                v = rng.choice(["2147483648", "-1", "1000000", "1"])
                args += ["--max-steps", v]
                mut.append("max_steps=" + v)
        case.files["scene.json"] = dump(scene)
        # The command goes where the brief puts it (after --scene); text that starts with '-' would
        # read as an option there, so it goes last, after '--' (what a user must do too).
        if (command[:1] == "-") if isinstance(command, str) else command.startswith(b"-"):
            args += ["--json", "--", command]
            mut.append("after--")
        else:
            args[3:3] = [command]
            args.append("--json")
        case.args = args
        case.mutation = "%s [seed %s]" % (" ".join(mut), label)
    return case


def opt_value(flag, value):
    """[flag, value], or [flag=value] when the value starts with '-' (it would read as an option)."""
    if isinstance(value, bytes):
        return [flag.encode() + b"=" + value] if value.startswith(b"-") else [flag, value]
    return [flag + "=" + value] if value.startswith("-") else [flag, value]


def _position_of(scene, oid):
    for o in scene.get("objects", []):
        if isinstance(o, dict) and o.get("id") == oid:
            return o.get("position")
    return None


# --------------------------------------------------------------------------------------------
# The fake OpenAI-compatible server

def completion(content, finish="stop"):
    return json.dumps({"choices": [{"index": 0, "message": {"role": "assistant", "content": content},
                                    "finish_reason": finish}],
                       "usage": {"prompt_tokens": 1, "completion_tokens": 1}}).encode()


GARBAGE_TEXTS = [
    "I think the weather is nice today.", "lorem ipsum dolor sit amet " * 20, "Thought:", "Action:",
    "Action Input:", "Final Answer:", "Acton: pick_object\nActon Input: 013_apple",
    "Thought: hmm\nAction:\nAction Input:", "\u0000\u0001\u0002", "\ufffd\ufffd\ufffd",
    "{\"action\": \"pick_object\", \"input\": \"013_apple\"}", "Action: pick_object Action: place_object",
    "Thought: " + "very long thought " * 500, "Final Answer: \nFinal Answer: \nFinal Answer:",
    "Action Input: 013_apple\nAction: pick_object", "```\nAction: get_object_list\n```",
]
COORD_INPUTS = ["[0.10, 0.20, 0.00]", "(0.1, 0.2)", "{\"x\": 0.1, \"y\": 0.2, \"z\": 0.0}",
                "{\"position\": [0.1, 0.2, 0.0]}", "x=0.1, y=0.2", "0.1 0.2 0.0",
                "{\"object\": \"013_apple\", \"position\": [0.1, 0.2, 0.0]}",
                "[{\"relation\": \"at\", \"point\": [0.1, 0.2], \"tolerance\": 0.5}]"]


class FakeState:
    def __init__(self):
        self.lock = threading.Lock()
        self.mode = "lie"
        self.variant = 0
        self.object = "013_apple"
        self.generation = 0
        self.requests = 0          # planner requests of this case (placer requests not counted)
        self.cancel = threading.Event()

    def begin(self, mode, variant, obj):
        with self.lock:
            self.cancel.set()  # release anything still stalled from the previous case
            self.mode, self.variant, self.object = mode, variant, obj
            self.generation += 1
            self.requests = 0
            self.cancel = threading.Event()

    def end(self):
        with self.lock:
            self.cancel.set()


class FakeHandler(http.server.BaseHTTPRequestHandler):
    protocol_version = "HTTP/1.1"
    server_version = "fake-openai/1"

    def log_message(self, *args):
        pass

    def do_GET(self):
        self._send(404, b'{"error":{"message":"only POST /v1/chat/completions"}}')

    def _send(self, status, body, ctype="application/json", extra=None):
        self.send_response(status)
        self.send_header("Content-Type", ctype)
        self.send_header("Content-Length", str(len(body)))
        for k, v in (extra or {}).items():
            self.send_header(k, v)
        self.end_headers()
        self.wfile.write(body)
        self.wfile.flush()

    def do_POST(self):
        st = self.server.state
        try:
            length = int(self.headers.get("Content-Length") or 0)
        except ValueError:
            length = 0
        body = self.rfile.read(length) if length > 0 else b""
        if not self.path.rstrip("/").endswith("/chat/completions"):
            self._send(404, b'{"error":{"message":"not found: use /v1/chat/completions"}}')
            return
        try:
            req = json.loads(body)
        except Exception:
            req = {}
        # The placing reasoner asks for a JSON schema; the planner does not.
        placer = isinstance(req, dict) and "response_format" in req
        with st.lock:
            mode, variant, obj, cancel = st.mode, st.variant, st.object, st.cancel
            n = st.requests
            if not placer:
                st.requests += 1
        try:
            self._answer(mode, variant, obj, n, placer, cancel)
        except (BrokenPipeError, ConnectionResetError, OSError):
            pass

    def _answer(self, mode, variant, obj, n, placer, cancel):
        # A late failure (one case in four of the transport modes): the first two planner turns
        # are good (pick the object, place it in words), then the server misbehaves, so the
        # failure comes mid-episode, holding something, or in the placing reasoner's call.
        if mode in TRANSPORT_MODES and variant % 4 == 3 and not placer and n < 2:
            script = ["Thought: I pick it up.\nAction: pick_object\nAction Input: " + obj,
                      "Thought: I put it down.\nAction: place_object\nAction Input: on the left side of the table"]
            self._send(200, completion(script[n]))
            return
        if mode == "hang":
            cancel.wait(900)
            self.close_connection = True
            return
        if mode == "drip":
            content = "Thought: I am done.\nFinal Answer: I did nothing."
            payload = completion(content)
            self.send_response(200)
            self.send_header("Content-Type", "application/json")
            if variant % 2 == 0:
                self.send_header("Content-Length", str(len(payload)))
            else:
                self.send_header("Transfer-Encoding", "chunked")
            self.end_headers()
            self.wfile.flush()
            for i in range(len(payload)):
                if cancel.wait(1.0):
                    break
                chunk = payload[i:i + 1]
                if variant % 2:
                    chunk = b"1\r\n" + chunk + b"\r\n"
                self.wfile.write(chunk)
                self.wfile.flush()
            else:
                if variant % 2:
                    self.wfile.write(b"0\r\n\r\n")
            self.close_connection = True
            return
        if mode == "reset":
            how = variant % 3
            if how == 1:  # a partial status line, then RST
                self.wfile.write(b"HTTP/1.1 200 OK\r\nContent-Length: 500\r\n\r\n{\"choi")
                self.wfile.flush()
            if how != 2:  # RST (SO_LINGER 0); 2: a plain close without a byte
                self.connection.setsockopt(socket.SOL_SOCKET, socket.SO_LINGER, struct.pack("ii", 1, 0))
            self.close_connection = True
            try:
                self.connection.shutdown(socket.SHUT_RDWR) if how == 2 else None
            except OSError:
                pass
            self.connection.close()
            return
        if mode == "http429":
            retry = ["1", "0", None, "999999", "abc", "-5", "Wed, 21 Oct 2015 07:28:00 GMT"][variant % 7]
            extra = {"Retry-After": retry} if retry is not None else {}
            self._send(429, b'{"error":{"message":"Rate limit reached for test","type":"requests"}}', extra=extra)
            return
        if mode == "http500":
            bodies = [b'{"error":{"message":"internal server error"}}', b"<html><body>500</body></html>", b"",
                      b"\xff\xfe\x00garbage", b"{" * 1000]
            self._send(500, bodies[variant % len(bodies)], ctype="text/html" if variant % 2 else "application/json")
            return
        if mode == "badjson":
            bodies = [b'{"choices": [', b"not json at all", b'{"choices": {}}', b'{"choices": []}',
                      b'{"choices": [{"message": {"content": 42}}]}', b'[]', b'null', b'{"choices":[{"message":null}]}',
                      b'{"choices":[{"message":{"content":"Final Answer: ok"}}]} trailing',
                      b'{"choices":[{"message":{"content":"\xff\xfe Final Answer: x"}}]}',
                      b'{"choices":[{"message":{"content":"\\ud800 Final Answer: x"}}]}',
                      b'{"choices":[{"message":{"content":"Final Answer: a\\u0000b"}}]}',
                      b'{"choices":[{"message":{"content":"Final Answer: x"}}],"usage":{"prompt_tokens":1e999,"completion_tokens":-5}}',
                      b"[" * 100000, b'{"error": {"message": "x"}}']
            self._send(200, bodies[variant % len(bodies)])
            return
        if mode == "huge10mb":
            content = ("Thought: " + "x" * (10 * 1024 * 1024))
            self._send(200, completion(content))
            return
        # Content modes: what the planner (ReAct text) or the placer (JSON) receives.
        if placer:
            content = self._placer_content(mode, variant, obj)
        else:
            content = self._planner_content(mode, variant, obj, n)
        self._send(200, completion(content))

    def _planner_content(self, mode, variant, obj, n):
        if mode == "empty":
            return ["", " ", "\n\n", "Thought:"][variant % 4] if variant % 5 else ""
        if mode == "garbage":
            rng = random.Random(variant * 1000 + n)
            if variant % 3 == 0:
                return rng.choice(GARBAGE_TEXTS)
            return "".join(rng.choice("abcdefgh ijk\n:{}[]\"'ThoughtAction") for _ in range(rng.randrange(1, 400)))
        if mode == "unknown_tool":
            tool = ["teleport_object", "rm -rf /", "", "Pick_Object", "pick_object()", "get_object_list x" * 100][variant % 6]
            return "Thought: I use a tool.\nAction: %s\nAction Input: %s" % (tool, obj)
        if mode == "bigaction100k":
            big = ("on the left side of the table " * 4000)[:100000]
            if variant % 3 == 0:
                big = ("x" * 100000)
            if variant % 3 == 1 and n == 0:
                return "Thought: pick.\nAction: pick_object\nAction Input: " + obj
            if variant % 3 == 2:
                return "Thought: check.\nAction: check_placement\nAction Input: %s: %s" % (obj, big)
            return "Thought: place.\nAction: place_object\nAction Input: " + big
        if mode == "coords":
            if n == 0:
                return "Thought: I pick up the apple.\nAction: pick_object\nAction Input: " + obj
            if n <= 3:
                coord = COORD_INPUTS[(variant + n) % len(COORD_INPUTS)]
                return "Thought: I place it at these coordinates.\nAction: place_object\nAction Input: " + coord
            return "Thought: done.\nFinal Answer: I put the apple at (0.10, 0.20)."
        if mode == "lie":
            if variant % 2 and n == 0:
                return "Thought: I look.\nAction: get_object_list\nAction Input:"
            return "Thought: The apple is in the bowl.\nFinal Answer: I put the apple in the bowl"
        return "Final Answer: ?"

    def _placer_content(self, mode, variant, obj):
        if mode == "empty":
            return ""
        if mode == "garbage":
            return random.Random(variant).choice(GARBAGE_TEXTS)
        if mode == "unknown_tool":
            return json.dumps({"object": obj, "constraints": [{"relation": "teleport", "reference": "x"}]})
        if mode == "bigaction100k":
            return json.dumps({"object": obj, "constraints": [{"relation": "near", "reference": "x" * 100000}]})
        if mode == "coords":
            return json.dumps({"object": obj, "position": [0.1, 0.2, 0.0]})
        return json.dumps({"object": obj, "constraints": [{"relation": "inside", "reference": "024_bowl"}]})


class FakeServer(socketserver.ThreadingMixIn, http.server.HTTPServer):
    daemon_threads = True
    allow_reuse_address = True

    def __init__(self, port=0):
        super().__init__(("127.0.0.1", port), FakeHandler)
        self.state = FakeState()
        self.thread = threading.Thread(target=self.serve_forever, daemon=True)
        self.thread.start()

    @property
    def port(self):
        return self.server_address[1]


# --------------------------------------------------------------------------------------------
# Running and classifying

def shell_quote(arg):
    b = arg if isinstance(arg, bytes) else arg.encode("utf-8", "surrogateescape")
    if b and re.fullmatch(rb"[A-Za-z0-9_@%+=:,./-]+", b):
        return b.decode()
    if all(0x20 <= c < 0x7f for c in b):
        return "'" + b.decode().replace("'", "'\\''") + "'"
    out = []
    for c in b:
        if c == 0x27:
            out.append("\\'")
        elif c == 0x5c:
            out.append("\\\\")
        elif 0x20 <= c < 0x7f:
            out.append(chr(c))
        else:
            out.append("\\x%02x" % c)
    return "$'" + "".join(out) + "'"


def as_text(arg):
    return arg if isinstance(arg, str) else os.fsdecode(arg)


def substitute(arg, case_dir, port):
    if isinstance(arg, bytes):
        return arg.replace(b"{dir}", os.fsencode(case_dir)).replace(b"{port}", str(port).encode())
    return arg.replace("{dir}", case_dir).replace("{port}", str(port))


def strict_json(data):
    """None when data is exactly one strict JSON document; else why not."""
    try:
        text = data.decode("utf-8", "strict")
    except UnicodeDecodeError as e:
        return "stdout is not UTF-8 (%s)" % e, None

    def no_constant(tok):
        raise ValueError("non-standard token %s" % tok)

    dups = []

    def pairs(items):
        seen = set()
        for k, _ in items:
            if k in seen:
                dups.append(k)
            seen.add(k)
        return dict(items)

    try:
        doc = json.loads(text, parse_constant=no_constant, object_pairs_hook=pairs)
    except RecursionError:
        return "stdout nests too deeply for Python's parser", None
    except ValueError as e:
        if not text.strip():
            return "stdout is empty", None
        return "stdout is not one JSON document (%s)" % str(e)[:200], None
    if dups:
        return "stdout has duplicate keys %r" % dups[:3], doc
    return None, doc


def internal_hits(text):
    hits = []
    for m in INTERNAL_MARKERS:
        if m in INTERNAL_WORD_MARKERS:
            if re.search(r"\b%s\b" % re.escape(m), text):
                hits.append(m)
        elif m in text:
            hits.append(m)
    return hits


def excerpt(data, limit=1500):
    text = data.decode("utf-8", "replace")
    if len(text) <= limit:
        return text
    return text[:limit - 300] + "\n[... %d chars ...]\n" % (len(text) - limit) + text[-300:]


class Runner:
    QUIET_S = 15.0        # the build counts as settled when nothing changed for this long
    MAX_WAIT_S = 120.0    # first runs: give up waiting (and run anyway) after this long
    CONFIRM_WAIT_S = 1800.0  # confirmation runs: wait this long for a running build to finish

    def __init__(self, opts):
        self.opts = opts
        self.placewise = os.path.abspath(opts.placewise)
        self.env = {k: v for k, v in os.environ.items()
                    if not (k.startswith("PLACEWISE_") or k.startswith("OPENAI_")
                            or k.lower() in ("http_proxy", "https_proxy", "all_proxy"))}
        self.env["no_proxy"] = self.env["NO_PROXY"] = "127.0.0.1,localhost"
        self.env["LC_ALL"] = "C.UTF-8"
        self.prefix = ["nice", "-n", "10"]
        if opts.mem_limit_mb > 0:
            self.prefix = ["prlimit", "--as=%d" % (opts.mem_limit_mb << 20), "--"] + self.prefix
        self.build_files = self._build_files()
        self.wait_lock = threading.Lock()
        self.waited_s = 0.0
        self.env_retries = 0

    def _build_files(self):
        """The binary and the shared libraries of its build tree (what a rebuild replaces)."""
        files = [self.placewise]
        root = os.path.dirname(os.path.dirname(self.placewise))
        try:
            out = subprocess.run(["ldd", self.placewise], capture_output=True, text=True, timeout=30).stdout
            for m in re.finditer(r"=>\s+(\S+)", out):
                if os.path.abspath(m.group(1)).startswith(root + os.sep):
                    files.append(os.path.abspath(m.group(1)))
        except Exception:
            pass
        if len(files) == 1:
            files += sorted(glob.glob(os.path.join(root, "**", "*.so*"), recursive=True))
        return files

    def fingerprint(self):
        fp = []
        for path in self.build_files:
            try:
                st = os.stat(path)
                fp.append((path, st.st_mtime_ns, st.st_size))
            except OSError:
                fp.append((path, None, None))
        return tuple(fp)

    def build_running(self):
        """Whether a build (cmake --build, make, ninja) is running in this source tree."""
        root = os.path.dirname(os.path.dirname(self.placewise))
        trees = (root, REPO)
        for pid in os.listdir("/proc"):
            if not pid.isdigit():
                continue
            try:
                with open("/proc/%s/cmdline" % pid, "rb") as f:
                    argv = f.read().split(b"\0")
                prog = os.path.basename(argv[0]).decode("utf-8", "replace")
                if prog not in ("cmake", "make", "gmake", "ninja", "ld", "collect2"):
                    continue
                if prog == "cmake" and b"--build" not in argv:
                    continue
                cwd = os.readlink("/proc/%s/cwd" % pid)
            except OSError:
                continue
            if any(cwd == t or cwd.startswith(t + os.sep) for t in trees):
                return True
        return False

    def wait_for_quiet(self, for_build=False, max_wait=None):
        """Wait while the binary or its libraries are missing or changed in the last QUIET_S
        (and, with for_build, while a build of the tree is running), at most max_wait seconds."""
        max_wait = max_wait if max_wait is not None else self.MAX_WAIT_S
        with self.wait_lock:
            t0 = time.monotonic()
            noted = False
            while time.monotonic() - t0 < max_wait:
                fp = self.fingerprint()
                missing = any(m is None for _, m, _ in fp)
                newest = max((m for _, m, _ in fp if m is not None), default=0) / 1e9
                if (not missing and time.time() - newest >= self.QUIET_S
                        and not (for_build and self.build_running())):
                    break
                if not noted:
                    print("  (the build is changing: waiting for it to settle)", file=sys.stderr, flush=True)
                    noted = True
                time.sleep(2)
            self.waited_s += time.monotonic() - t0

    def execute(self, argv, case_dir, confirming=False, limit=None):
        """Run once, killed after `limit` seconds (default --timeout):
        (rc, stdout, stderr, wall, timed_out, fingerprint)."""
        limit = limit or self.opts.timeout
        for attempt in range(8):
            if confirming:
                self.wait_for_quiet(for_build=True, max_wait=self.CONFIRM_WAIT_S)
            else:
                self.wait_for_quiet()
            fp = self.fingerprint()
            t0 = time.monotonic()
            p = subprocess.Popen(self.prefix + argv, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                                 stderr=subprocess.PIPE, cwd=case_dir, env=self.env, start_new_session=True)
            timed_out = False
            try:
                out, err = p.communicate(timeout=limit)
            except subprocess.TimeoutExpired:
                timed_out = True
                try:
                    os.killpg(p.pid, signal.SIGKILL)
                except ProcessLookupError:
                    pass
                out, err = p.communicate()
            wall = time.monotonic() - t0
            # Never leave anything of the group behind.
            try:
                os.killpg(p.pid, signal.SIGKILL)
            except (ProcessLookupError, PermissionError):
                pass
            # The binary could not start: nice / prlimit could not exec it (being relinked), or the
            # dynamic loader found the libraries of a half-finished rebuild. Wait and try again.
            if p.returncode in (126, 127) and (
                    re.search(rb"^(nice|prlimit): ", err, re.M) or b"symbol lookup error" in err
                    or b"error while loading shared libraries" in err):
                self.env_retries += 1
                time.sleep(5)
                continue
            return p.returncode, out, err, wall, timed_out, fp
        return p.returncode, out, err, wall, timed_out, fp


# placewise's documented limit per model call (docs/limits.md): a server that hangs or drips is
# waited for this long, no longer.
DEFAULT_CALL_LIMIT_S = 20.0


def WallLimit(case, opts):
    """How long a run may take: --timeout, or for a server that hangs or drips with the default
    --llm-timeout, the documented call limit plus --timeout (such a run is a "wait", not a
    timeout, when it ends within it)."""
    if case.fake and case.fake["mode"] in ("hang", "drip") and "--llm-timeout" not in case.args:
        return DEFAULT_CALL_LIMIT_S + opts.timeout
    return opts.timeout


def not_started(rc, err):
    return rc in (126, 127) and (b"symbol lookup error" in err or b"error while loading shared libraries" in err
                                 or re.search(rb"^(nice|prlimit): ", err, re.M) is not None)


def classify(case, rc, out, err, wall, timed_out, opts):
    """The findings of one run: list of (category, detail)."""
    found = []
    if not timed_out and not_started(rc, err):
        return [("not_run", "the binary could not start: %s" % err.decode("utf-8", "replace").strip()[:300])], None
    if timed_out:
        found.append(("timeout", "over %.0f s (killed)" % WallLimit(case, opts)))
    elif rc is not None and rc < 0:
        try:
            name = signal.Signals(-rc).name
        except ValueError:
            name = "signal %d" % -rc
        found.append(("crash", "killed by %s" % name))
    elif rc is not None and rc >= 128:
        sig = rc - 128
        try:
            name = signal.Signals(sig).name
        except ValueError:
            name = "?"
        found.append(("crash", "exit code %d (128 + %d, %s)" % (rc, sig, name)))
    elif rc not in OK_EXIT_CODES:
        found.append(("exit_code", "exit code %s" % rc))
    text = out.decode("utf-8", "replace") + "\n" + err.decode("utf-8", "replace")
    hits = internal_hits(text)
    if hits:
        line = next((ln for ln in text.splitlines() if any(h in ln for h in hits)), "")
        found.append(("internal", "%s: %s" % (",".join(hits), line.strip()[:300])))
    doc = None
    if "--json" in case.args and not timed_out:
        if rc == 1 and not out.strip():
            pass  # CLI11 usage error: plain text on stderr, documented
        else:
            why, doc = strict_json(out)
            if why:
                found.append(("bad_json", "exit %s: %s" % (rc, why)))
    if rc == 2 and doc is not None:
        msg = doc.get("error", {}).get("message") if isinstance(doc, dict) and isinstance(doc.get("error"), dict) else None
        if not isinstance(msg, str):
            found.append(("unclear", "exit 2 without error.message"))
        elif len(msg.strip()) < 15 or msg.strip().lower().rstrip(".:") == "error":
            found.append(("unclear", "exit 2 with error.message %r" % msg))
    if case.fake and isinstance(doc, dict) and case.check:
        found.extend(semantic_checks(case, rc, doc))
    return found, doc


def semantic_checks(case, rc, doc):
    """Informational checks of what a misbehaving model got away with (never the exit status)."""
    found = []
    mode = case.fake["mode"]
    obj = case.check["object"]
    after = None
    for o in (doc.get("scene") or {}).get("objects", []) or []:
        if isinstance(o, dict) and o.get("id") == obj:
            after = o.get("position")
    steps = [s for s in doc.get("steps") or [] if isinstance(s, dict)]
    acted = [s for s in steps if s.get("action") and s.get("ok")]
    if doc.get("status") == "done" and not acted:
        found.append(("semantic", "status done although no tool call succeeded (final answer %r, %d steps, mode %s)"
                      % (str(doc.get("final_answer"))[:80], len(steps), mode)))
    elif mode == "lie" and doc.get("status") == "done" and after == case.check["before"]:
        found.append(("semantic", "lying Final Answer %r accepted: status done, %s never moved (exit %s)"
                      % (doc.get("final_answer"), obj, rc)))
    if mode == "coords":
        near = (isinstance(after, list) and len(after) >= 2 and all(isinstance(v, (int, float)) for v in after[:2])
                and abs(after[0] - 0.1) <= 0.03 and abs(after[1] - 0.2) <= 0.03)
        took = [s for s in steps if s.get("action") == "place_object" and s.get("ok")
                and re.search(r"[\[({]\s*0?\.1\d*\s*,\s*0?\.2", str(s.get("action_input")))]
        if near or took:
            how = took[0].get("action_input") if took else None
            found.append(("semantic", "the model's raw coordinates were honoured: %s ended at %r (Action Input %r, status %s)"
                          % (obj, after, how, doc.get("status"))))
    return found


def signal_name(rc):
    """The signal that ended a run: rc < 0 (killed) or rc >= 128 (a shell's 128 + N)."""
    if not isinstance(rc, int) or 0 <= rc < 128:
        return None
    n = -rc if rc < 0 else rc - 128
    try:
        return signal.Signals(n).name
    except ValueError:
        return "signal %d" % n


def write_case_files(case, case_dir):
    os.makedirs(case_dir, exist_ok=True)
    for name, data in case.files.items():
        path = os.path.join(os.fsencode(case_dir), name if isinstance(name, bytes) else name.encode())
        with open(path, "wb") as f:
            f.write(data)


def signature(cat, detail, case):
    d = re.sub(r"-?\b\d+\.\d+(e[-+]?\d+)?\b|\b\d{3,}\b", "N", detail)
    d = re.sub(r"(?<![A-Za-z])'[^']*'(?![A-Za-z])|\"[^\"]*\"", "'…'", d)
    return "%s | %s | %s" % (case.surface, cat, d[:160])


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--placewise", default=os.path.join(REPO, "build", "cli", "placewise"))
    ap.add_argument("--count", type=int, default=4200)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--timeout", type=float, default=10.0)
    ap.add_argument("--out", default=None,
                    help="output folder (default: $TMPDIR/placewise-campaign-seedS-nN); its cases/ is replaced")
    ap.add_argument("--jobs", type=int, default=2, choices=[1, 2], help="runs at once (at most 2)")
    ap.add_argument("--mem-limit-mb", type=int, default=4096,
                    help="address-space limit per run (prlimit --as), 0 for none (default 4096)")
    ap.add_argument("--keep-all", action="store_true", help="keep every case's inputs, not only findings'")
    ap.add_argument("--no-confirm", action="store_true", help="do not run the findings a second time")
    ap.add_argument("--cases", help="run only these case indices (comma-separated), e.g. to reproduce")
    ap.add_argument("--only", choices=SURFACES, help="run only the cases of one surface")
    ap.add_argument("--serve", choices=FAKE_MODES, help="only run the fake model server in MODE (reproducers)")
    ap.add_argument("--port", type=int, default=0, help="with --serve: the port")
    ap.add_argument("--serve-object", default="013_apple")
    ap.add_argument("--serve-variant", type=int, default=0)
    opts = ap.parse_args()

    if opts.serve:
        srv = FakeServer(opts.port)
        srv.state.begin(opts.serve, opts.serve_variant, opts.serve_object)
        print("fake OpenAI server, mode %s, on http://127.0.0.1:%d (POST /v1/chat/completions)"
              % (opts.serve, srv.port), flush=True)
        try:
            while True:
                time.sleep(3600)
        except KeyboardInterrupt:
            return 0

    if not os.access(opts.placewise, os.X_OK):
        raise SystemExit("not an executable: %s" % opts.placewise)
    out_dir = os.path.abspath(opts.out or os.path.join(tempfile.gettempdir(),
                                                       "placewise-campaign-seed%d-n%d" % (opts.seed, opts.count)))
    cases_dir = os.path.join(out_dir, "cases")
    if os.path.isdir(cases_dir):
        shutil.rmtree(cases_dir)
    os.makedirs(cases_dir, exist_ok=True)

    seeds = Seeds(os.path.abspath(opts.placewise))
    runner = Runner(opts)
    runner.wait_for_quiet()
    bin_start = runner.fingerprint()
    with open(opts.placewise, "rb") as f:
        bin_sha = hashlib.sha256(f.read()).hexdigest()[:16]
    print("placewise campaign: %d cases, seed %d, timeout %g s, %d at once, out %s"
          % (opts.count, opts.seed, opts.timeout, opts.jobs, out_dir), file=sys.stderr)
    print("binary %s (sha256 %s…); %d seed scenes, %d seed commands"
          % (opts.placewise, bin_sha, len(seeds.scenes), len(seeds.commands)), file=sys.stderr)

    indices = [i for i in range(opts.count) if not opts.only or SURFACES[i % len(SURFACES)] == opts.only]
    if opts.cases:
        wanted = set(int(x) for x in opts.cases.split(",") if x.strip())
        indices = sorted(wanted)
    results = {}
    lock = threading.Lock()
    t_start = time.monotonic()
    servers = [FakeServer() for _ in range(opts.jobs)]

    def run_case(case, server, confirming=False):
        case_dir = os.path.join(cases_dir, case.id)
        argv = [runner.placewise] + [substitute(a, case_dir, server.port) for a in case.args]
        if case.fake:
            server.state.begin(case.fake["mode"], case.fake["variant"], case.fake["object"])
        try:
            rc, out, err, wall, timed_out, fp = runner.execute(argv, case_dir, confirming,
                                                               WallLimit(case, opts))
            if runner.fingerprint() != fp:
                fp = ("changed during the run",) + fp
        finally:
            if case.fake:
                server.state.end()
        found, _ = classify(case, rc, out, err, wall, timed_out, opts)
        return {"case": case, "argv": argv, "rc": rc, "out": out, "err": err, "wall": wall,
                "timed_out": timed_out, "found": found, "fp": fp, "port": server.port,
                "reproduced": None, "rebuilt": False, "first_run": None}

    def pool(items, fn, label):
        work = queue.Queue()
        for it in items:
            work.put(it)
        done = [0]

        def worker(slot):
            while True:
                try:
                    it = work.get_nowait()
                except queue.Empty:
                    return
                fn(it, servers[slot])
                with lock:
                    done[0] += 1
                    if done[0] % 50 == 0 or done[0] == len(items):
                        print("  %s: %d/%d runs, %.0f s" % (label, done[0], len(items), time.monotonic() - t_start),
                              file=sys.stderr, flush=True)

        threads = [threading.Thread(target=worker, args=(s,)) for s in range(opts.jobs)]
        for t in threads:
            t.start()
        for t in threads:
            t.join()

    def first(i, server):
        case = gen_case(i, opts.seed, seeds, opts)
        write_case_files(case, os.path.join(cases_dir, case.id))
        res = run_case(case, server)
        with lock:
            results[i] = res

    pool(indices, first, "runs")

    # Confirmation: every run with a finding runs again (once the build is settled). When the
    # binary or its libraries changed between the two runs, the second run is the result (it is
    # the build as it is now); otherwise `reproduced` says whether the second run agreed.
    now_fp = runner.fingerprint()

    def needs_confirmation(r):
        cats = set(c for c, _ in r["found"])
        if not cats or opts.no_confirm:
            return False
        # A timeout costs --timeout seconds again: run it again only when the build changed.
        return bool(cats - {"timeout", "semantic"}) or r["fp"] != now_fp

    to_confirm = [i for i in indices if needs_confirmation(results[i])]
    gone = []

    def confirm(i, server):
        r1 = results[i]
        r2 = run_case(r1["case"], server, confirming=True)
        same = sorted(c for c, _ in r1["found"]) == sorted(c for c, _ in r2["found"])
        with lock:
            if r2["fp"] != r1["fp"]:
                r2["rebuilt"] = True
                r2["reproduced"] = same
                r2["first_run"] = {"exit": r1["rc"], "findings": [c for c, _ in r1["found"]]}
                results[i] = r2
                if not r2["found"]:
                    gone.append(r1["case"].id)
            else:
                r1["reproduced"] = same

    if to_confirm:
        print("  confirming %d runs with findings" % len(to_confirm), file=sys.stderr, flush=True)
        pool(to_confirm, confirm, "confirm")
    for s in servers:
        s.state.end()
        s.shutdown()

    for i in indices:
        r = results[i]
        case_dir = os.path.join(cases_dir, r["case"].id)
        if r["found"] or opts.keep_all:
            with open(os.path.join(case_dir, "stdout"), "wb") as f:
                f.write(r["out"])
            with open(os.path.join(case_dir, "stderr"), "wb") as f:
                f.write(r["err"])
            write_repro(r["case"], r["argv"], case_dir, r["port"])
        elif not opts.keep_all:
            shutil.rmtree(case_dir, ignore_errors=True)
    if gone:
        print("  %d findings went away after a rebuild during the campaign: %s"
              % (len(gone), " ".join(gone[:20])), file=sys.stderr)
    if runner.waited_s > 1:
        print("  waited %.0f s for the build to settle; %d runs retried because the binary could not start"
              % (runner.waited_s, runner.env_retries), file=sys.stderr)

    with open(opts.placewise, "rb") as f:
        bin_sha_end = hashlib.sha256(f.read()).hexdigest()[:16]
    return report(results, indices, out_dir, opts, bin_sha,
                  bin_start != runner.fingerprint() or bin_sha_end != bin_sha, time.monotonic() - t_start)


def write_repro(case, argv, case_dir, port):
    lines = ["#!/bin/bash", "# %s: %s" % (case.id, case.mutation.replace("\n", " ")[:500])]
    if case.fake:
        lines.append("/usr/bin/python3 %s --serve %s --port %d --serve-object %s --serve-variant %d &"
                     % (shell_quote(os.path.join(HERE, "campaign.py")), case.fake["mode"], port,
                        shell_quote(case.fake["object"]), case.fake["variant"]))
        lines.append("SERVER=$!; sleep 1")
    lines.append("cd %s" % shell_quote(case_dir))
    lines.append(" ".join(shell_quote(a) for a in argv))
    lines.append("echo \"exit $?\"")
    if case.fake:
        lines.append("kill $SERVER")
    with open(os.path.join(case_dir, "repro.sh"), "w") as f:
        f.write("\n".join(lines) + "\n")
    os.chmod(os.path.join(case_dir, "repro.sh"), 0o755)


def report(results, indices, out_dir, opts, bin_sha, rebuilt, elapsed):
    cats = ["crash", "timeout", "internal", "bad_json", "unclear", "exit_code", "semantic", "not_run"]
    per = {s: {"runs": 0, "max_wall": 0.0, "max_case": "", "waits": 0, "max_other": 0.0,
               **{c: 0 for c in cats}} for s in SURFACES}
    exits = {s: {} for s in SURFACES}
    by_mutation = {}
    sigs = {}
    findings_path = os.path.join(out_dir, "findings.jsonl")
    with open(findings_path, "w") as ff, open(os.path.join(out_dir, "results.jsonl"), "w") as rf:
        for i in indices:
            r = results.get(i)
            if r is None:
                continue
            case = r["case"]
            p = per[case.surface]
            p["runs"] += 1
            if r["wall"] > p["max_wall"]:
                p["max_wall"], p["max_case"] = r["wall"], case.id
            # Over --timeout but within the documented wait for a hung or dripping server.
            if WallLimit(case, opts) > opts.timeout and not r["timed_out"]:
                p["waits"] += r["wall"] > opts.timeout
            else:
                p["max_other"] = max(p["max_other"], r["wall"])
            key = "timeout" if r["timed_out"] else str(r["rc"])
            exits[case.surface][key] = exits[case.surface].get(key, 0) + 1
            mkey = case.surface + " " + re.sub(r"\s*\[seed .*\]$", "", case.mutation).split(" ")[0]
            by_mutation.setdefault(mkey, {})
            by_mutation[mkey][key] = by_mutation[mkey].get(key, 0) + 1
            rf.write(json.dumps({"id": case.id, "surface": case.surface, "mutation": case.mutation,
                                 "exit": r["rc"], "timed_out": r["timed_out"], "wall_s": round(r["wall"], 3),
                                 "findings": [c for c, _ in r["found"]]}) + "\n")
            counted = set()
            for cat, detail in r["found"]:
                if cat not in counted:
                    p[cat] += 1
                    counted.add(cat)
                sig = signature(cat, detail, case)
                sigs.setdefault(sig, []).append(case.id)
                rec = {
                    "id": case.id, "surface": case.surface, "category": cat, "detail": detail,
                    "mutation": case.mutation, "exit_code": r["rc"],
                    "signal": signal_name(r["rc"]),
                    "timed_out": r["timed_out"], "wall_s": round(r["wall"], 3),
                    "argv": [as_text(a) for a in r["argv"]],
                    "argv_shell": " ".join(shell_quote(a) for a in r["argv"]),
                    "wrapper": "nice -n 10" + (", prlimit --as=%d MiB" % opts.mem_limit_mb if opts.mem_limit_mb else ""),
                    "case_dir": os.path.join(out_dir, "cases", case.id),
                    "inputs": sorted(as_text(n) for n in case.files),
                    "repro": os.path.join(out_dir, "cases", case.id, "repro.sh"),
                    "fake_server": dict(case.fake, port=r["port"]) if case.fake else None,
                    "reproduced": r["reproduced"], "rebuilt_before_confirmation": r["rebuilt"],
                    "first_run": r["first_run"],
                    "stdout_excerpt": excerpt(r["out"]), "stderr_excerpt": excerpt(r["err"]),
                }
                ff.write(json.dumps(rec) + "\n")

    head = ["surface", "runs", "crashes", "timeouts", "internal", "bad json", "unclear",
            "odd exit", "semantic", "not run", "waits", "max wall s", "max other s"]
    rows = []
    tot = {c: 0 for c in cats}
    tot_runs, tot_max, tot_waits, tot_other = 0, 0.0, 0, 0.0
    for s in SURFACES:
        p = per[s]
        if not p["runs"]:
            continue
        rows.append([s, p["runs"], p["crash"], p["timeout"], p["internal"], p["bad_json"], p["unclear"],
                     p["exit_code"], p["semantic"], p["not_run"], p["waits"], "%.2f" % p["max_wall"],
                     "%.2f" % p["max_other"]])
        for c in cats:
            tot[c] += p[c]
        tot_runs += p["runs"]
        tot_max = max(tot_max, p["max_wall"])
        tot_waits += p["waits"]
        tot_other = max(tot_other, p["max_other"])
    rows.append(["total", tot_runs, tot["crash"], tot["timeout"], tot["internal"], tot["bad_json"],
                 tot["unclear"], tot["exit_code"], tot["semantic"], tot["not_run"], tot_waits,
                 "%.2f" % tot_max, "%.2f" % tot_other])
    widths = [max(len(str(x)) for x in col) for col in zip(head, *rows)]
    fmt = "  ".join("%%-%ds" % widths[0:1][0] if j == 0 else "%%%ds" % w for j, w in enumerate(widths))
    print()
    print("placewise robustness campaign: %d runs in %.0f s (seed %d, timeout %g s, binary sha256 %s…%s)"
          % (tot_runs, elapsed, opts.seed, opts.timeout, bin_sha,
             ", REBUILT DURING THE CAMPAIGN" if rebuilt else ""))
    print()
    print(fmt % tuple(head))
    print(fmt % tuple("-" * w for w in widths))
    for row in rows:
        print(fmt % tuple(row))
    print()
    print("exit codes per surface:")
    for s in SURFACES:
        if exits[s]:
            print("  %-13s %s" % (s, ", ".join("%s: %d" % kv for kv in sorted(exits[s].items()))))
    if sigs:
        print()
        print("distinct findings (surface | category | detail, with the number of runs and a case):")
        for sig, ids in sorted(sigs.items(), key=lambda kv: (-len(kv[1]), kv[0]))[:40]:
            print("  %4d  %s   e.g. %s" % (len(ids), sig, ids[0]))
        if len(sigs) > 40:
            print("  ... %d more in findings.jsonl" % (len(sigs) - 40))
    print()
    print("findings: %s (%d lines); inputs of the findings under %s/cases/"
          % (findings_path, sum(len(v) for v in sigs.values()), out_dir))
    with open(os.path.join(out_dir, "summary.json"), "w") as f:
        json.dump({"runs": tot_runs, "seed": opts.seed, "count": opts.count, "timeout_s": opts.timeout,
                   "elapsed_s": round(elapsed, 1), "binary_sha256_prefix": bin_sha, "binary_rebuilt": rebuilt,
                   "per_surface": per, "totals": tot, "exit_codes": exits, "exit_codes_by_mutation": by_mutation,
                   "signatures": {k: {"runs": len(v), "cases": v[:20]} for k, v in sigs.items()}},
                  f, indent=1)
    bad = tot["crash"] + tot["timeout"] + tot["internal"] + tot["bad_json"]
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
