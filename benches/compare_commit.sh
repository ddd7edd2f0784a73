#!/usr/bin/env bash
# Same-run comparison of the per-pose criterion benches of this checkout and another commit
# (e.g. the baseline an issue quotes), alternating the two binaries ROUNDS times so that
# both see the same machine load. Prints one line per run: which build, then the medians
# (µs) of the selected bench IDs in criterion's order.
#
#   bash benches/compare_commit.sh fce522d 'stiffness_per_pose/(vjm|msa-chain)/' 3
#
# The other commit is built in a temporary git worktree (its own target dir, seeded from
# ours to reuse the compiled dependencies); nothing in this checkout changes.
set -euo pipefail
commit=${1:?usage: compare_commit.sh COMMIT [FILTER] [ROUNDS]}
filter=${2:-'stiffness_per_pose/(vjm|msa-chain)/'}
rounds=${3:-3}
root=$(cd "$(dirname "$0")/.." && pwd)
other=$(mktemp -d /tmp/parastiff-compare.XXXXXX)
trap 'git -C "$root" worktree remove --force "$other" >/dev/null 2>&1 || true' EXIT
git -C "$root" worktree add --detach "$other" "$commit" >/dev/null
[ -d "$root/target" ] && cp -r "$root/target" "$other/"
build() { (cd "$1" && cargo build --quiet --profile bench -p parastiff-benches --bench stiffness_per_pose); }
bench_binary() { ls -t "$1"/target/release/deps/stiffness_per_pose-* | grep -v '\.d$' | head -1; }
build "$root"; build "$other"
new=$(bench_binary "$root"); old=$(bench_binary "$other")
for _ in $(seq "$rounds"); do
  for pair in "this:$new" "$commit:$old"; do
    printf '%s ' "${pair%%:*}"
    "${pair#*:}" --bench "$filter" --noplot 2>&1 | awk '/time:/ {printf "%s ", $4} END {print ""}'
  done
done
