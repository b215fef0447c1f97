#!/usr/bin/env bash
# Mutation testing of the pruning and decision code. Not run in CI:
# it is CPU-heavy (one build and test run per mutant, about 30-40 s each on
# two cores). Install once with: cargo install cargo-mutants --locked
#
#   scripts/mutants.sh            # the scoped set below (~180 mutants)
#   scripts/mutants.sh --list     # only list them
#   MUTANTS_JOBS=4 scripts/mutants.sh
#
# Each mutant is tested with the tests of its own crate (cargo-mutants'
# default). Results go to mutants.out/ (caught.txt, missed.txt,
# unviable.txt, timeout.txt). Missed mutants in the pruning paths that are
# equivalent (a `<` that becomes `<=` where equality cannot occur or decides
# alike, a performance-only branch) are explained beside the code they
# mutate; any other missed mutant is a missing test.
set -euo pipefail
cd "$(dirname "$0")/.."
FUNCTIONS='hopeless_radii|Controller::choose|Sweeper.*::successor|Sweeper.*::candidates|Sweeper.*::new|Candidate::new|classify_reset|r2_certainly'
exec cargo mutants \
    -j "${MUTANTS_JOBS:-1}" \
    --timeout 90 --build-timeout 400 \
    --file crates/omnicap-control/src/selection.rs \
    --file crates/omnicap-control/src/pruning.rs \
    --file crates/omnicap-core/src/solver.rs \
    --file crates/omnicap-core/src/candidates.rs \
    --file crates/omnicap-core/src/problem.rs \
    --re "$FUNCTIONS" \
    "$@"
