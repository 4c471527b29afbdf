#!/usr/bin/env bash
# Make validation runs of many hours from a frozen copy of the code and the engine, so that a run kept as it goes
# (vtap_validate.kept_run) goes on over several sittings while this checkout changes. A kept run resumes only with
# the run code and engine build that started it; the copy keeps both. Its records go to the checkout's run cache
# (runs/validate-cache) and say which code made them.
#
#   scripts/frozen_run.sh freeze                                   # HEAD and its engine -> runs/frozen/<commit>
#   scripts/frozen_run.sh run <commit> <scenario.yaml> [threads]   # vtap validate --run from that copy (nice 19)
#   scripts/frozen_run.sh full <commit> <check> [threads]          # vtap validate --full --check <check> from it
#
# The runs go at nice 19: they take the cores only when nothing else wants them, so tests and CI beside a run of
# many hours see an idle machine (at nice 5 a starved test client lost ROS feedback).
# freeze needs a clean tree: it runs `make setup` first, so the engine it copies is the one HEAD's sources build.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
SITE_PACKAGES=$(echo "$ROOT"/.venv/lib/python3*/site-packages)

freeze() {
    if ! git diff --quiet HEAD; then
        echo "frozen_run.sh: the tree has uncommitted changes: commit them first (the copy is of a commit)" >&2
        exit 2
    fi
    make setup > /dev/null
    local commit dir
    commit=$(git rev-parse --short=7 HEAD)
    dir=$ROOT/runs/frozen/$commit
    if [ ! -d "$dir" ]; then
        git worktree add --detach "$dir" "$commit" > /dev/null
        mkdir -p "$dir-site"
        cp -a "$SITE_PACKAGES/vtap_engine" "$dir-site/"
    fi
    echo "$commit"
}

environment() {
    local dir=$ROOT/runs/frozen/$1
    if [ ! -d "$dir" ] || [ ! -d "$dir-site/vtap_engine" ]; then
        echo "frozen_run.sh: no frozen copy $1 in runs/frozen (scripts/frozen_run.sh freeze makes one)" >&2
        exit 2
    fi
    local p=$dir/packages
    export PYTHONPATH=$dir-site:$p/vtap_scenario:$p/vtap_sim:$p/vtap_bringup:$p/vtap_validate:$p/vtap_tapper:$p/vtap_report:$p/vtap_hourglass
    FROZEN_DIR=$dir
}

case "${1:-}" in
    freeze) freeze ;;
    run)
        [ $# -ge 3 ] || { echo "usage: scripts/frozen_run.sh run <commit> <scenario.yaml> [threads]" >&2; exit 2; }
        environment "$2"
        exec nice -n 19 "$ROOT/.venv/bin/python" -m vtap_bringup.cli validate --cache runs/validate-cache \
            --run "$FROZEN_DIR/$3" --threads "${4:-2}" ;;
    full)
        [ $# -ge 3 ] || { echo "usage: scripts/frozen_run.sh full <commit> <check> [threads]" >&2; exit 2; }
        environment "$2"
        exec nice -n 19 "$ROOT/.venv/bin/python" -m vtap_bringup.cli validate --full --check "$3" \
            --scenarios "$FROZEN_DIR/scenarios" --cache runs/validate-cache --threads "${4:-2}" \
            -o "runs/validate-full-$3" ;;
    *) sed -n '2,13p' "$0" | sed 's/^# \{0,1\}//'; exit 2 ;;
esac
