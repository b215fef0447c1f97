#!/usr/bin/env bash
# Runs every `omnicap ...` command line of README.md's shell blocks, in
# README order, on a small grid, in a temporary directory; fails if any
# exits non-zero or if a `--json` line prints something that is not JSON.
#
#   scripts/run-readme.sh                 # builds target/debug/omnicap first
#   OMNICAP_BIN=target/release/omnicap scripts/run-readme.sh
#   README_GRID=8 KEEP=1 scripts/run-readme.sh   # another grid; keep the directory
#
# The lines are those the README test checks, printed by the one extractor
# (crates/omnicap-cli/src/readme_lines.rs, through
# `cargo run -p omnicap-cli --example readme_lines -- README.md`: logical
# lines, `\` continues a line, `#` starting a word begins a comment; those
# running `omnicap` or `cargo run --release -- ...`, run as `omnicap`).
# Each is run by bash in the directory (redirections and all), with
# `omnicap` on PATH and OMNICAP_CACHE_DIR in the directory, after these
# changes for the small grid (README_GRID, default 6):
#   - `--grid N` becomes `--grid G`, `--grids ...` becomes `--grids 4,G`;
#   - a command that takes `--grid` (its --help says so) and has neither
#     `--grid` nor `--db` gets `--grid G` after its subcommand;
#   - file names with the preset's grid, `-m20-`, get `-mG-` (the files
#     `compute` writes at grid G).
# scenarios/ is copied into the directory for `simulate --scenario FILE`.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
grid="${README_GRID:-6}"
readme="$root/README.md"

if [ -n "${OMNICAP_BIN:-}" ]; then
  bin="$(cd "$(dirname "$OMNICAP_BIN")" && pwd)/$(basename "$OMNICAP_BIN")"
else
  (cd "$root" && cargo build -p omnicap-cli --locked --quiet)
  bin="$(cd "$root/${CARGO_TARGET_DIR:-target}" && pwd)/debug/omnicap"
fi
[ -x "$bin" ] || { echo "run-readme: no omnicap binary at $bin" >&2; exit 2; }

work="$(mktemp -d "${TMPDIR:-/tmp}/omnicap-readme.XXXXXX")"
if [ -n "${KEEP:-}" ]; then
  echo "run-readme: keeping $work"
else
  trap 'rm -rf "$work"' EXIT
fi
mkdir "$work/bin" "$work/.logs"
ln -s "$bin" "$work/bin/omnicap"
cp -r "$root/scenarios" "$work/scenarios"
export PATH="$work/bin:$PATH" OMNICAP_CACHE_DIR="$work/cache"

# the command lines, one per line (the README test's extractor), then
# rewritten for the small grid
(cd "$root" && cargo run -p omnicap-cli --locked --quiet --example readme_lines -- "$readme") \
  > "$work/.logs/commands"
python3 - "$work/.logs/commands" "$grid" > "$work/.logs/lines" <<'PY'
import re
import subprocess
import sys

commands, grid = sys.argv[1], sys.argv[2]
help_cache = {}


def help_text(sub):
    key = tuple(sub)
    if key not in help_cache:
        r = subprocess.run(["omnicap", *sub, "--help"], capture_output=True, text=True)
        help_cache[key] = r.stdout
    return help_cache[key]


def subcommand(words):
    """The subcommand words of `omnicap WORDS...` (`plot region`, `compute`)."""
    sub = []
    for w in words:
        if w.startswith("-") or w in (">", "|", "&&", ";"):
            break
        if sub and "Commands:" not in help_text(sub):
            break
        sub.append(w)
    return sub


for line in open(commands, encoding="utf-8").read().splitlines():
    line = re.sub(r"--grid(=|\s+)\d+", "--grid " + grid, line)
    line = re.sub(r"--grids(=|\s+)[\d,]+", "--grids 4," + grid, line)
    line = line.replace("-m20-", "-m%s-" % grid)
    words = line.split()[1:]
    sub = subcommand(words)
    if "--grid <M>" in help_text(sub) and "--grid" not in words and "--db" not in words:
        head = "omnicap " + " ".join(sub)
        line = head + " --grid " + grid + line[len(head):]
    print(line)
PY

n=0
failed=0
total_start=$(date +%s.%N)
while IFS= read -r line; do
  n=$((n + 1))
  start=$(date +%s.%N)
  status=ok
  if ! (cd "$work" && bash -c "$line" < /dev/null > "$work/.logs/$n.out" 2> "$work/.logs/$n.err"); then
    status=FAILED
  elif [[ " $line " == *" --json "* && " $line " != *" > "* ]] \
      && ! python3 -c 'import json, sys; json.load(open(sys.argv[1]))' "$work/.logs/$n.out" 2>/dev/null; then
    status="FAILED (stdout is not JSON)"
  fi
  secs=$(python3 -c "import sys; print('%.1f' % (float(sys.argv[2]) - float(sys.argv[1])))" "$start" "$(date +%s.%N)")
  printf '%-6s %6s s  %s\n' "${status%% *}" "$secs" "$line"
  if [ "$status" != ok ]; then
    failed=$((failed + 1))
    echo "  $status; stderr:" >&2
    sed 's/^/    /' "$work/.logs/$n.err" | tail -20 >&2
  fi
done < "$work/.logs/lines"
total=$(python3 -c "import sys; print('%.0f' % (float(sys.argv[2]) - float(sys.argv[1])))" "$total_start" "$(date +%s.%N)")
echo "run-readme: $n command lines of README.md at grid $grid, $failed failed, ${total} s"
[ "$n" -gt 0 ] && [ "$failed" -eq 0 ]
