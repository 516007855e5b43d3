#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""The command outputs printed in the docs, rerun by their commands.

A block of a Markdown file is a command's output when the line right before its fence is

    <!-- output: ARGS -->            the whole of `amlfc ARGS`'s standard output
    <!-- output: ARGS | lines A-B --> lines A to B of it (1-based, inclusive)

`doc_outputs.py BINARY --check` exits 1 naming each block that differs from what BINARY prints now
(tests/python/test_doc_outputs.py runs it); `--write` rewrites those blocks in place. Run `--write`
after a change that moves results on purpose, together with the golden files (CONTRIBUTING.md)."""

import argparse
import difflib
import glob
import os
import re
import shlex
import subprocess
import sys

TOP = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
MARK = re.compile(r"^<!-- output: (?P<args>.+?)(?: \| lines (?P<a>\d+)-(?P<b>\d+))? -->$")


def documents():
    return sorted(glob.glob(os.path.join(TOP, "docs", "*.md"))) + [os.path.join(TOP, "README.md")]


def blocks(lines):
    """(marker line index, fence start, fence end, match) of every marked block of a file."""
    for i, line in enumerate(lines):
        m = MARK.match(line.strip())
        if not m:
            continue
        if i + 1 >= len(lines) or lines[i + 1].strip() != "```":
            raise SystemExit(f"line {i + 1}: an output marker must come right before a ``` fence")
        end = i + 2
        while end < len(lines) and lines[end].strip() != "```":
            end += 1
        if end == len(lines):
            raise SystemExit(f"line {i + 2}: the fence after the output marker is never closed")
        yield i, i + 1, end, m


def output_of(binary, m):
    run = subprocess.run([binary, *shlex.split(m.group("args"))], cwd=TOP, capture_output=True, text=True)
    if run.returncode != 0:
        raise SystemExit(f"amlfc {m.group('args')}: exit {run.returncode}: {run.stderr.strip()}")
    out = run.stdout.rstrip("\n").split("\n")
    if m.group("a"):
        out = out[int(m.group("a")) - 1:int(m.group("b"))]
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("binary", help="the amlfc binary, e.g. build/amlfc")
    mode = ap.add_mutually_exclusive_group(required=True)
    mode.add_argument("--check", action="store_true", help="exit 1 if a block differs")
    mode.add_argument("--write", action="store_true", help="rewrite the blocks that differ")
    args = ap.parse_args()
    binary = os.path.abspath(args.binary)
    stale, count = [], 0
    for path in documents():
        lines = open(path, encoding="utf-8").read().split("\n")
        new, last = [], 0
        for mark, start, end, m in blocks(lines):
            count += 1
            want = output_of(binary, m)
            have = lines[start + 1:end]
            if have != want:
                where = f"{os.path.relpath(path, TOP)}:{mark + 1}"
                stale.append(where)
                if args.check:
                    diff = difflib.unified_diff(have, want, "the doc", "amlfc " + m.group("args"), lineterm="", n=1)
                    print(f"{where}: amlfc {m.group('args')} prints otherwise:\n" + "\n".join(list(diff)[:40]))
            new += lines[last:start + 1] + want
            last = end
        new += lines[last:]
        if args.write and new != lines:
            open(path, "w", encoding="utf-8").write("\n".join(new))
    verb = "rewritten" if args.write else "differ"
    print(f"{count} command outputs in the docs, {len(stale)} {verb}" + (": " + ", ".join(stale) if stale else ""))
    return 1 if args.check and stale else 0


if __name__ == "__main__":
    sys.exit(main())
