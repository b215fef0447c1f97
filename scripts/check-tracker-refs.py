#!/usr/bin/env python3
"""Fails when a tracked file cites an item of a tracker (the word issue and a number).

A reader of the repository has no such tracker: a comment says what the
code guards instead. Scans every tracked source, script and document.
"""
import re
import subprocess
import sys

PATTERN = re.compile(r"\bissues?\s+#?\d+\b", re.IGNORECASE)
SUFFIXES = (".rs", ".py", ".pyi", ".sh", ".c", ".cpp", ".h", ".hpp", ".toml", ".md", ".xml")


def main() -> int:
    files = subprocess.run(["git", "ls-files"], capture_output=True, text=True, check=True).stdout.split()
    hits = []
    for path in files:
        if not path.endswith(SUFFIXES) and path != ".ci/run":
            continue
        try:
            with open(path, encoding="utf-8") as f:
                for n, line in enumerate(f, 1):
                    if PATTERN.search(line):
                        hits.append(f"{path}:{n}: {line.strip()}")
        except (OSError, UnicodeDecodeError):
            continue
    if hits:
        print("tracker references (say what the code guards instead):", *hits, sep="\n  ")
        return 1
    print(f"no tracker references in {len(files)} tracked files")
    return 0


if __name__ == "__main__":
    sys.exit(main())
