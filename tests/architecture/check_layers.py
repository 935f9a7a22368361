#!/usr/bin/env python3
"""The layers of docs/architecture.md against the includes of the tree.

The drawing in docs/architecture.md (the block between `<!-- layers -->` and
`<!-- /layers -->`) lists the library's folders from the highest layer to the lowest, one
layer per line; folders on one line are siblings. An include may go to the file's own folder or
to a lower layer, never up and never sideways to a sibling. Checked for every header in
include/underact/ and every source in src/ (a source belongs to the folder it mirrors); the
front ends drawn on top (apps/underact/, python/) stand above every layer and are not checked.
Exit 1 with each offending include.
"""
import os
import re
import sys

ROOT = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(
    os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def layers():
    text = open(os.path.join(ROOT, "docs", "architecture.md")).read()
    m = re.search(r"<!-- layers -->(.*?)<!-- /layers -->", text, re.S)
    if not m:
        sys.exit("docs/architecture.md has no <!-- layers --> drawing")
    rank = {}
    front_ends = {"apps", "underact", "python"}
    lines = [l for l in m.group(1).splitlines() if re.search(r"\b[a-z]+/", l)]
    for i, line in enumerate(reversed(lines)):
        for folder in re.findall(r"\b([a-z]+)/", line):
            if folder not in front_ends:
                rank[folder] = i
    return rank


def main():
    rank = layers()
    include = re.compile(r'#include\s+"(?:underact/)?([a-z_]+)/[a-z_/]+\.hpp"')
    bad, checked, folders = [], 0, set()
    for top in ("include/underact", "src"):
        base = os.path.join(ROOT, top)
        for folder in sorted(os.listdir(base)):
            path = os.path.join(base, folder)
            if not os.path.isdir(path):
                bad.append(f"{top}/{folder}: a file outside the layer folders")
                continue
            folders.add(folder)
            if folder not in rank:
                bad.append(f"{top}/{folder}/: a folder the drawing does not show")
                continue
            for name in sorted(os.listdir(path)):
                f = os.path.join(path, name)
                for n, line in enumerate(open(f), 1):
                    m = include.search(line)
                    if not m:
                        continue
                    checked += 1
                    to = m.group(1)
                    if to == folder:
                        continue
                    if to not in rank:
                        bad.append(f"{top}/{folder}/{name}:{n}: includes {to}/, not a layer")
                    elif rank[to] >= rank[folder]:
                        way = "sideways to" if rank[to] == rank[folder] else "up to"
                        bad.append(f"{top}/{folder}/{name}:{n}: {folder}/ includes {way} {to}/")
    for folder in sorted(set(rank) - folders):
        bad.append(f"docs/architecture.md draws {folder}/, which the tree does not have")
    for b in bad:
        print(b)
    print(f"{checked} includes checked against {len(rank)} layers: "
          f"{'ok' if not bad else str(len(bad)) + ' problems'}")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
