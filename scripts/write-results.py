#!/usr/bin/env python3
"""Writes docs/results.md from a `lodlab bench` output folder, and the README's table from it.

Usage: write-results.py BENCH_OUT REPO COMMAND
docs/results.md is the bench's report.md under a header that names the command, the machine
and the date; the plots it made are copied to docs/images/results/. A run that skipped the
quality table (a partial one, e.g. --no-sweep ... for the textured table alone) replaces only its
own sections in the docs/results.md there is, each marked with the command and date it is from. README.md's table (between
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
results_path = os.path.join(repo, "docs", "results.md")
partial = "## Quality and time at 90 % and 95 %" not in report and os.path.exists(results_path)
for f in sorted(os.listdir(out)):
    if f.endswith(".png") and not partial:  # a partial run's folder holds no plot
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
if partial:
    # a partial run: each of its sections takes the place of the same section, or goes before
    # the plots, with a line that names the run
    current = open(results_path, encoding="utf-8").read()
    stamp = f"*From a later run of `{command}` ({version}, {datetime.date.today()}, {os.cpu_count()} cores, {cpu()}).*\n\n"
    sections = re.split(r"(?m)^(?=## )", report)
    done = []
    for sec in sections:
        if not sec.startswith("## "):
            continue
        title = sec.splitlines()[0]
        body = title + "\n\n" + stamp + sec[len(title):].lstrip("\n")
        if not body.endswith("\n\n"):
            body = body.rstrip("\n") + "\n\n"
        m = re.search(r"(?m)^" + re.escape(title) + r"\n(.*?)(?=^## |\Z)", current, re.S)
        if m:
            current = current[:m.start()] + body + current[m.end():]
        elif "\n## Plots\n" in current:
            k = current.index("\n## Plots\n") + 1
            current = current[:k] + body + current[k:]
        else:
            current = current.rstrip("\n") + "\n\n" + body
        done.append(title[3:])
    open(results_path, "w", encoding="utf-8").write(current)
    print("wrote %d section%s of docs/results.md: %s" % (len(done), "" if len(done) == 1 else "s", "; ".join(done)))
    sys.exit(0)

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
