#!/usr/bin/env bash
# Builds the `slosh` command of another commit (default: the first parent of HEAD) into
# build/baseline-<commit>/, from a temporary git worktree, for `bench_paper --baseline`.
# Prints the path of the binary.
set -euo pipefail
cd "$(dirname "$0")/.."
commit=$(git rev-parse --short "${1:-HEAD~1}")
out="build/baseline-$commit"
if [ ! -x "$out/cli/slosh" ]; then
  tree=$(mktemp -d)
  git worktree add --detach "$tree" "$commit" > /dev/null
  cmake -S "$tree" -B "$out" -DCMAKE_BUILD_TYPE=Release -DSLOSH_BUILD_TESTS=OFF > "$out.log" 2>&1
  cmake --build "$out" -j"$(nproc)" --target slosh >> "$out.log" 2>&1
  git worktree remove --force "$tree"
fi
echo "$PWD/$out/cli/slosh"
