#!/usr/bin/env python3
"""Writes docs/results.md from a `lodlab bench` output folder, and the README's table from it.

Usage: write-results.py BENCH_OUT REPO COMMAND
docs/results.md is the bench's report.md under a header that names the command, the machine
and the date; the plots it made are copied to docs/images/results/. README.md's table (between
<!-- results:begin --> and <!-- results:end -->) is taken from results.md: each method's row of
the quality table at 90 % on the Stanford bunny with its holes (the paper's bunny) and the cow.
"""
import datetime
import os
import platform
import re
import shutil
import subprocess
import sys

out, repo, command = sys.argv[1], sys.argv[2], sys.argv[3]
report = open(os.path.join(out, "report.md"), encoding="utf-8").read()
images = os.path.join(repo, "docs", "images", "results")
os.makedirs(images, exist_ok=True)
for f in sorted(os.listdir(out)):
    if f.endswith(".png"):
        shutil.copy(os.path.join(out, f), os.path.join(images, f))
        report = report.replace("(" + f + ")", "(images/results/" + f + ")")
        report = report.replace(out + "/" + f, "images/results/" + f)


def cpu():
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown processor"


version = subprocess.run([os.path.join(repo, "build", "lodlab"), "--version"], capture_output=True,
                         text=True).stdout.strip() or "lodlab"
header = f"""# Results

Written by `scripts/results.sh` from one run of `{command}` ({version}, {datetime.date.today()},
{os.cpu_count()} cores, {cpu()}); do not edit by hand, run `bash scripts/results.sh` again. Each
section says what it measured and how; times are medians, and each ratio is to a peer measured in
the same run. docs/evaluation.md explains the measurements.

"""
plots = sorted(f for f in os.listdir(images) if f.endswith(".png"))
if plots:
    report += "\n## Plots\n\n" + "".join("![%s](images/results/%s)\n\n" % (f, f) for f in plots)
open(os.path.join(repo, "docs", "results.md"), "w", encoding="utf-8").write(header + report)

# README's table: the quality table's 90 % rows.
rows = []
table = re.search(r"## Quality and time at 90 % and 95 %\n\n(\|.*\|\n)+", report)
if table:
    lines = [l for l in table.group(0).splitlines() if l.startswith("|")]
    head = [c.strip() for c in lines[0].strip("|").split("|")]
    for line in lines[2:]:
        cells = dict(zip(head, [c.strip() for c in line.strip("|").split("|")]))
        if cells.get("%") == "90" and cells.get("mesh") in ("stanford_bunny", "cow"):
            rows.append(cells)
if not rows:
    sys.exit("write-results: no 90 % rows for the cow or the Stanford bunny in report.md")
cols = ["mesh", "method", "faces", "Metro mean", "mean vs meshopt", "folded", "time vs meshopt"]
md = "| " + " | ".join(cols) + " |\n|" + "---|" * len(cols) + "\n"
for r in rows:
    md += "| " + " | ".join(r.get(c, "") for c in cols) + " |\n"
readme_path = os.path.join(repo, "README.md")
readme = open(readme_path, encoding="utf-8").read()
begin, end = "<!-- results:begin -->\n", "<!-- results:end -->"
if begin not in readme or end not in readme:
    sys.exit("write-results: README.md has no results markers")
i, j = readme.index(begin) + len(begin), readme.index(end)
readme = readme[:i] + md + readme[j:]
open(readme_path, "w", encoding="utf-8").write(readme)
print("wrote docs/results.md and README.md's table (%d rows)" % len(rows))
