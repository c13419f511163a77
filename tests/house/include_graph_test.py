#!/usr/bin/env python3
"""The parts include only downward (docs/design.md): every #include of an evogait header in
include/evogait/<part>/ and src/<part>/ must name a part that this part stands on. Also fails
on a private header of another part reached by a relative path, and on a source file over 700
lines. Usage: include_graph_test.py SOURCE_DIR"""
import pathlib
import re
import sys

# What each part may include, itself included.
BELOW = {
    "core": {"core"},
    "space": {"core", "space"},
    "optim": {"core", "space", "optim"},
    "sim": {"core", "sim"},
    "gait": {"core", "space", "sim", "gait"},
    "fitness": {"core", "sim", "fitness"},
    "eval": {"core", "space", "optim", "sim", "gait", "fitness", "eval"},
    "store": {"core", "store"},
    "servo": {"core", "servo"},
}
BELOW["run"] = set().union(*BELOW.values()) | {"run"}
BELOW["report"] = BELOW["run"] | {"report"}
BELOW["cli"] = BELOW["report"] | {"cli"}
BELOW["python"] = BELOW["report"] | {"python"}

MAX_LINES = 700
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"')


def main(root):
    root = pathlib.Path(root)
    problems = []
    files = []
    for part in BELOW:
        for base in (root / "include" / "evogait" / part, root / "src" / part):
            if base.is_dir():
                files += [(part, f) for f in sorted(base.rglob("*")) if f.suffix in (".hpp", ".cpp", ".h")]
    for folder in sorted((root / "include" / "evogait").iterdir()):
        if folder.is_dir() and folder.name not in BELOW:
            problems.append(f"include/evogait/{folder.name}: not a part ({', '.join(BELOW)})")
    for part, path in files:
        rel = path.relative_to(root)
        lines = path.read_text().splitlines()
        if len(lines) > MAX_LINES:
            problems.append(f"{rel}: {len(lines)} lines, more than {MAX_LINES}")
        for n, line in enumerate(lines, 1):
            m = INCLUDE.match(line)
            if not m:
                continue
            target = m.group(1)
            if target.startswith("evogait/"):
                pieces = target.split("/")
                if len(pieces) != 3:
                    problems.append(f"{rel}:{n}: '{target}' is not under a part's folder")
                    continue
                other = pieces[1]
                if other not in BELOW[part]:
                    problems.append(f"{rel}:{n}: {part} includes {other} ('{target}'); {part} "
                                    f"stands on {', '.join(sorted(BELOW[part]))}")
            elif "/" in target and not target.startswith(part + "/"):
                problems.append(f"{rel}:{n}: '{target}' reaches into another folder")
    for p in problems:
        print(p)
    print(f"{len(files)} files checked, {len(problems)} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else "."))
