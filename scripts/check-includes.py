#!/usr/bin/env python3
"""The include graph of lodlab's own sources: no cycle between modules, no back edge in core.

A module is a header and its source of the same name (core/simplify/legality.h and .cpp; a
public header core/include/lodlab/NAME.h belongs to the stage named for it in PUBLIC_STAGE).
core/ is layered by stage, in the order of STAGES: a file may include headers of its own stage
and of earlier ones, never of a later one (a back edge). Across app/ and core/ the module graph
must have no cycle. System and package headers (<...>, and "..." names that resolve to no file
of the tree) are not part of the graph.

Usage: scripts/check-includes.py [REPO]   (exit 0: clean; 1: each problem on a line of its own)
"""
import os
import re
import sys

STAGES = ["util", "io", "spatial", "simplify", "eval", "sequence", "umbrella"]
# The stage of each public header (core/include/lodlab/NAME.h): the stage its code lives in.
PUBLIC_STAGE = {
    "version": "util",
    "parallel": "util",
    "mesh": "io",
    "io": "io",
    "scene": "io",
    "animation": "io",
    "closest_point": "spatial",
    "metro": "eval",
    "normal_map": "eval",
    "measures": "simplify",
    "classify": "simplify",
    "simplify": "simplify",
    "sequence": "sequence",
    "lodseq": "sequence",
    "level_error": "sequence",
    "lod_select": "sequence",
    "lodlab": "umbrella",
}
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.M)
SOURCE_EXT = (".h", ".hpp", ".cpp", ".cc")


def sources(repo, top):
    for root, _, files in os.walk(os.path.join(repo, top)):
        for f in sorted(files):
            if f.endswith(SOURCE_EXT):
                yield os.path.relpath(os.path.join(root, f), repo)


def resolve(repo, including, name, generated):
    """The tree path an #include "name" in `including` reads, or None (outside the tree)."""
    candidates = [os.path.join(os.path.dirname(including), name), os.path.join("core", name),
                  os.path.join("core", "include", name)]
    if including.startswith("app/"):
        candidates.append(os.path.join("app", name))
    for c in candidates:
        c = os.path.normpath(c)
        if os.path.isfile(os.path.join(repo, c)):
            return c
    base = os.path.basename(name)
    if base in generated:
        return generated[base]
    return None


def module_of(path):
    """(module name, stage or None) of a tree path."""
    stem = path.split(".")[0]  # version.h.in is version.h's template
    parts = stem.split(os.sep)
    if parts[:3] == ["core", "include", "lodlab"]:
        name = parts[3]
        stage = PUBLIC_STAGE.get(name)
        if stage is None:
            raise SystemExit("check-includes: %s has no stage in PUBLIC_STAGE (scripts/check-includes.py)" % path)
        return "core/%s/%s" % (stage, name), stage
    if parts[0] == "core":
        if len(parts) < 3 or parts[1] not in STAGES:
            raise SystemExit("check-includes: %s is not in a stage folder of core/ (%s)" % (path, ", ".join(STAGES)))
        return stem, parts[1]
    return stem, None


def main():
    repo = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), ".."))
    # Headers generated at build time stand for their template in the tree.
    generated = {"version.h": "core/include/lodlab/version.h.in"}
    problems = []
    edges = {}
    files = list(sources(repo, "core")) + list(sources(repo, "app"))
    for path in files:
        with open(os.path.join(repo, path), encoding="utf-8") as f:
            text = f.read()
        mod, stage = module_of(path)
        edges.setdefault(mod, set())
        for name in INCLUDE.findall(text):
            target = resolve(repo, path, name, generated)
            if target is None:
                continue
            tmod, tstage = module_of(target)
            if path.startswith("core/") and not target.startswith("core/"):
                problems.append("%s includes %s: core/ must not depend on app/" % (path, target))
            if stage and tstage and STAGES.index(tstage) > STAGES.index(stage):
                problems.append("%s (stage %s) includes %s (stage %s): a back edge in core/" %
                                (path, stage, name, tstage))
            if tmod != mod:
                edges[mod].add(tmod)
                edges.setdefault(tmod, set())
    # Cycles in the module graph (iterative DFS, colours: 0 new, 1 on the stack, 2 done).
    colour = {m: 0 for m in edges}
    for start in sorted(edges):
        if colour[start]:
            continue
        stack = [(start, iter(sorted(edges[start])))]
        path = [start]
        colour[start] = 1
        while stack:
            node, it = stack[-1]
            nxt = next(it, None)
            if nxt is None:
                colour[node] = 2
                stack.pop()
                path.pop()
            elif colour[nxt] == 1:
                cycle = path[path.index(nxt):] + [nxt]
                problems.append("include cycle: " + " -> ".join(cycle))
            elif colour[nxt] == 0:
                colour[nxt] = 1
                stack.append((nxt, iter(sorted(edges[nxt]))))
                path.append(nxt)
    for p in problems:
        print(p)
    edge_count = sum(len(v) for v in edges.values())
    print("check-includes: %d files, %d modules, %d edges, %s" %
          (len(files), len(edges), edge_count, "%d problems" % len(problems) if problems else "no cycle, no back edge"))
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
