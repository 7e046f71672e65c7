#!/usr/bin/env python3
"""Runs the examples of a guide in docs/ and checks the output it shows.

Every fenced block whose info string starts with `sh` or `python` (and does not say `no-run`)
runs, in order, in one scratch folder holding the repository's scenes/ and eval/ (bash with -e
-o pipefail, or python3; stdout and stderr together). A first line `# exit N` says the block must end with exit code N
(else 0). A `text` block right after it is the output it must print: each line, in order, must
appear in a line of the output; `...` alone skips lines, and inside a line it stands for any
text.

  run_guide.py docs/sessions.md --bin-dir build/cli --source-dir . [--python-path build/python]
"""
import argparse
import os
import re
import subprocess
import sys
import tempfile


def blocks_of(markdown):
    """(info, text, line) of every fenced block, and whether a block directly follows another."""
    blocks = []
    lines = markdown.split("\n")
    i = 0
    last_end = -10
    while i < len(lines):
        fence = re.match(r"^```(.*)$", lines[i])
        if not fence:
            i += 1
            continue
        info = fence.group(1).strip()
        start = i + 1
        j = start
        while j < len(lines) and not lines[j].startswith("```"):
            j += 1
        adjacent = all(not lines[k].strip() for k in range(last_end + 1, i)) and last_end >= 0
        blocks.append({"info": info.split(), "text": "\n".join(lines[start:j]), "line": i + 1,
                       "follows": adjacent})
        last_end = j
        i = j + 1
    return blocks


def line_matches(expected, actual):
    parts = expected.split("...")
    position = 0
    for part in parts:
        found = actual.find(part, position)
        if found < 0:
            return False
        position = found + len(part)
    return True


def check_output(expected, output):
    """The first expected line not found (in order), or None."""
    actual = output.split("\n")
    cursor = 0
    for line in expected.split("\n"):
        line = line.rstrip()
        if not line or line.strip() == "...":
            continue
        while cursor < len(actual) and not line_matches(line, actual[cursor]):
            cursor += 1
        if cursor == len(actual):
            return line
        cursor += 1
    return None


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("guide")
    parser.add_argument("--bin-dir", required=True)
    parser.add_argument("--source-dir", required=True)
    parser.add_argument("--python-path", default="")
    parser.add_argument("--no-python", action="store_true",
                        help="skip the python blocks (a build without the Python module)")
    args = parser.parse_args()
    with open(args.guide, encoding="utf-8") as f:
        blocks = blocks_of(f.read())
    env = dict(os.environ)
    env["PATH"] = os.path.abspath(args.bin_dir) + os.pathsep + env.get("PATH", "")
    if args.python_path:
        env["PYTHONPATH"] = os.path.abspath(args.python_path)
    for key in ("PLACEWISE_LLM", "PLACEWISE_MODELS", "PLACEWISE_MODEL_SET"):
        env.pop(key, None)
    failures = 0
    ran = 0
    with tempfile.TemporaryDirectory(prefix="placewise_guide_") as work:
        for name in ("scenes", "eval", "prompts"):
            os.symlink(os.path.join(os.path.abspath(args.source_dir), name),
                       os.path.join(work, name))
        for index, block in enumerate(blocks):
            info = block["info"]
            if not info or info[0] not in ("sh", "python") or "no-run" in info:
                continue
            if info[0] == "python" and args.no_python:
                continue
            ran += 1
            script = block["text"]
            wanted = 0
            first = script.split("\n", 1)[0]
            exit_line = re.match(r"^# exit (\d+)$", first)
            if exit_line:
                wanted = int(exit_line.group(1))
            command = (["bash", "-e", "-o", "pipefail", "-c", script] if info[0] == "sh"
                       else [sys.executable, "-c", script])
            run = subprocess.run(command, cwd=work,
                                 env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                 text=True, timeout=600)
            where = f"{args.guide}:{block['line']}"
            if run.returncode != wanted:
                print(f"FAIL {where}: exit {run.returncode}, the guide says {wanted}\n"
                      f"{script}\n--- output ---\n{run.stdout}")
                failures += 1
                continue
            following = blocks[index + 1] if index + 1 < len(blocks) else None
            if following and following["follows"] and following["info"][:1] == ["text"]:
                missing = check_output(following["text"], run.stdout)
                if missing is not None:
                    print(f"FAIL {where}: the output lacks the line\n  {missing}\n"
                          f"--- output ---\n{run.stdout}")
                    failures += 1
                    continue
            print(f"ok   {where}")
    print(f"{args.guide}: {ran} examples, {failures} failed")
    if ran == 0:
        print("no example ran: a guide without runnable examples is a broken test")
        return 1
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
