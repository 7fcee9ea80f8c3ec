#!/usr/bin/env python3
"""Every reference a source comment or a component's manifest makes to the physics pages,
"docs/physics/<page>.md <section>", names a page of the checkout and a section heading on
it; every "docs/physics/verify/<file>" exists; and no comment cites a PHYSICS.md outside
the repository."""
import re
import subprocess
import sys
from pathlib import Path

root = Path(sys.argv[1])
dirs = ["core", "plugins", "apps", "examples", "tests", "tools"]
try:
    files = subprocess.check_output(["git", "-C", str(root), "ls-files", *dirs],
                                    stderr=subprocess.DEVNULL).decode().split()
except (OSError, subprocess.CalledProcessError):  # not a git checkout: every file
    files = [str(p.relative_to(root)) for d in dirs for p in (root / d).rglob("*") if p.is_file()]
ref = re.compile(r"docs/physics/([a-z_]+)\.md,? (\d+[a-z]?(?:\.\d+)*)")
verify = re.compile(r"docs/physics/verify/([A-Za-z0-9_]+\.py)")
bad = []
headings = {}
for page in (root / "docs/physics").glob("*.md"):
    nums = set()
    for line in page.read_text().splitlines():
        m = re.match(r"#+ (\d+[a-z]?(?:\.\d+)*)\.? ", line)
        if m:
            nums.add(m.group(1))
    headings[page.stem] = nums
# The seed's equations, slides and sections that docs/physics/README.md maps to sections.
mapped = {"eq": set(), "slide": set(), "section": set()}
for line in (root / "docs/physics/README.md").read_text().splitlines():
    if not line.startswith("| ") or "](" not in line:
        continue
    cell = line.split("|")[1]
    for kind, pattern in (("eq", r"eqs?\. ([\d\-, ]+)"), ("slide", r"slides? ([\d\-, ]+)")):
        for m in re.finditer(pattern, cell):
            for part in m.group(1).replace(" ", "").strip(",").split(","):
                a, _, b = part.partition("-")
                if a:
                    mapped[kind].update(range(int(a), int(b or a) + 1))
    for m in re.finditer(r"section (\d+\.\d+)", cell):
        mapped["section"].add(m.group(1))
seed = re.compile(r"seed(?:'s)? (eqs?\.|slides?|section) \(?(\d+(?:\.\d+)?)(?:\s*-\s*(\d+))?")
count = 0
for f in files:
    if f == "tests/docs/check_references.py" or not f.endswith((".cpp", ".hpp", ".cmake", ".txt", ".py", ".sh")):
        continue
    text = (root / f).read_text(errors="replace")
    for n, line in enumerate(text.splitlines(), 1):
        if re.search(r"(docs/physics/[a-z_]+\.md,?|seed(?:'s)?|seed(?:'s)? (?:eqs?\.|slides?|section)) ?\"?$", line.rstrip()):
            bad.append(f"{f}:{n}: a reference split across lines; keep it on one line")
        if "PHYSICS.md" in line:
            bad.append(f"{f}:{n}: cites PHYSICS.md, which is not in the repository")
        for m in ref.finditer(line):
            count += 1
            page, section = m.group(1), m.group(2)
            if page not in headings:
                bad.append(f"{f}:{n}: docs/physics/{page}.md does not exist")
            elif section not in headings[page]:
                bad.append(f"{f}:{n}: docs/physics/{page}.md has no section {section}")
        for m in seed.finditer(line):
            count += 1
            kind = "eq" if m.group(1).startswith("eq") else "slide" if m.group(1).startswith("slide") else "section"
            first = m.group(2)
            numbers = [first] if kind == "section" else range(int(first), int(m.group(3) or first) + 1)
            for x in numbers:
                if x not in mapped[kind]:
                    bad.append(f"{f}:{n}: seed {kind} {x} is not in the map of docs/physics/README.md")
        for m in verify.finditer(line):
            if not (root / "docs/physics/verify" / m.group(1)).exists():
                bad.append(f"{f}:{n}: docs/physics/verify/{m.group(1)} does not exist")
for b in bad:
    print(b)
print(f"{count} references to docs/physics and the seed checked, {len(bad)} broken")
sys.exit(1 if bad or count == 0 else 0)
