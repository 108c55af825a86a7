#!/usr/bin/python3
"""The README's layout table and docs/architecture.md against the CMake targets.

Every library made by bimanual_module() must have a row in the README's "Layout" table in its
folder, listing exactly its direct dependencies (P: public, p: private), and must be named in
docs/architecture.md; every bimanual_* library the table names must exist.
usage: layout_check.py SOURCE_DIR MODULE_LIST
"""
import re
import sys


def readme_rows(path):
    rows = {}
    in_layout = False
    for line in open(path, encoding="utf-8"):
        if line.startswith("## "):
            in_layout = line.strip() == "## Layout"
            continue
        if not in_layout or not line.startswith("| `"):
            continue
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        folder = cells[0].strip("`")
        for target in re.findall(r"`(bimanual_[a-z_0-9]+)`", cells[1]):
            rows[target] = (folder, cells[2])
    return rows


def deps_of(cell, target):
    # "P: a, b; p: c" (an extra "(`x`: ...)" part describes another target of the row).
    cell = re.sub(r"\(`[^`]+`:[^)]*\)", "", cell)
    public, private = set(), set()
    for part in cell.split(";"):
        part = part.strip()
        if part.startswith("P:"):
            public |= {d.strip() for d in part[2:].split(",") if d.strip()}
        elif part.startswith("p:"):
            private |= {d.strip() for d in part[2:].split(",") if d.strip()}
    return public, private


def main():
    source, module_list = sys.argv[1], sys.argv[2]
    rows = readme_rows(source + "/README.md")
    architecture = open(source + "/docs/architecture.md", encoding="utf-8").read()
    errors = []
    modules = {}
    for line in open(module_list, encoding="utf-8"):
        if not line.strip():
            continue
        folder, target, public, private = line.rstrip("\n").split("|")
        modules[target] = folder
        want = ({d for d in public.split(",") if d}, {d for d in private.split(",") if d})
        if target not in rows:
            errors.append(f"README: no row for {target} ({folder})")
            continue
        row_folder, cell = rows[target]
        if row_folder != folder:
            errors.append(f"README: {target} is in {folder}, the table says {row_folder}")
        got = deps_of(cell, target)
        if got != want:
            errors.append(f"README: {target} depends on P: {sorted(want[0])}; p: {sorted(want[1])}, "
                          f"the table says P: {sorted(got[0])}; p: {sorted(got[1])}")
        if f"`{target}`" not in architecture and target not in architecture:
            errors.append(f"docs/architecture.md: {target} is not named")
    for target, (folder, _) in rows.items():
        if target not in modules and not target.startswith(("bimanual_fw", "bimanual_msgs")) \
                and folder.endswith("/") and not folder.startswith(("host_tools/", "tests/")):
            errors.append(f"README: {target} ({folder}) is not a CMake module")
    for e in errors:
        print("layout_check:", e)
    print(f"layout_check: {len(modules)} modules, {len(errors)} problems")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
