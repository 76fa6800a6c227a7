#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-2.0-or-later
# vgcm — the pages whose runs predate the current physics.  A page that shows results carries one line
#   Runs: code <git describe>, physics <id>.
# (the code its runs came from, and tools/physics-id.sh of that code; "physics unknown": runs older than the pins,
# always stale), one per section whose runs came from another code: the page is current when each is.  Lists every page of docs/studies/,
# docs/validation.md and every other stamped page of docs/ as current, stale or unstamped (runs of unknown code).  Stale: a pinned result
# (tests/reference/) changed or removed between that code and the working tree (named; a pin added since covers
# new behaviour and changes no result; when the code is no commit of this repository, its physics id differs
# from today's).
#   tools/stale-pages.sh [--check] [REPO]     --check: exit status 1 when a page is stale or unstamped
set -euo pipefail
check=0
if [ "${1:-}" = "--check" ]; then check=1; shift; fi
root=${1:-$(cd "$(dirname "$0")/.." && pwd)}
now=$("$(dirname "$0")/physics-id.sh" "$root")
bad=0
for f in "$root"/docs/studies/*.md "$root"/docs/*.md; do
  [ -e "$f" ] || continue
  rel=${f#"$root"/}
  stamps=$(grep -E '^Runs: code [^,]+, physics ([0-9a-f]{12}|unknown)\.' "$f" || true)
  if [ -z "$stamps" ]; then
    case $rel in docs/studies/* | docs/validation.md) echo "unstamped  $rel"; bad=1 ;; esac
    continue
  fi
  codes="" why=""   # a page with several stamps (runs of several codes, one per section) is current if each is
  while IFS= read -r stamp; do
    id=$(printf '%s' "$stamp" | sed -E 's/.*physics ([0-9a-f]{12}|unknown).*/\1/')
    code=$(printf '%s' "$stamp" | sed -E 's/^Runs: code ([^,]+),.*/\1/')
    codes=${codes:+$codes + }$code
    commit=${code%-dirty}
    if [ "$id" = unknown ]; then changed="(runs older than the pins)"
    elif git -C "$root" cat-file -e "$commit^{commit}" 2>/dev/null; then   # which pins changed since that code
      changed=$(git -C "$root" diff --name-only --diff-filter=a "$commit" -- tests/reference | sed 's#.*/##; s#\.json$##' | paste -sd, -)
    elif [ "$id" = "$now" ]; then changed=""; else changed="(physics $id, now $now)"; fi
    [ -n "$changed" ] && [ -z "$why" ] && why="code $code; pins changed since: $changed"
  done <<< "$stamps"
  if [ -z "$why" ]; then echo "current    $rel  (code $codes)"; else echo "stale      $rel  ($why)"; bad=1; fi
done
[ "$check" = 1 ] && [ "$bad" = 1 ] && exit 1
exit 0
