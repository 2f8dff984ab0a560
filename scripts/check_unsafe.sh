#!/usr/bin/env bash
# No `unsafe` without a reason: every crate root forbids unsafe code except
# the ones listed in ALLOWED, and there every unsafe block or impl has a
# `// SAFETY:` comment within the three lines above it.
set -euo pipefail
cd "$(dirname "$0")/.."
ALLOWED="test-support/count-alloc/src/lib.rs"
fail=0
for f in $(git ls-files '*.rs' | grep -E '(^|/)src/(lib|main)\.rs$|/src/bin/[^/]*\.rs$'); do
  case " $ALLOWED " in *" $f "*) continue ;; esac
  if ! grep -q '^#!\[forbid(unsafe_code)\]' "$f"; then
    echo "missing #![forbid(unsafe_code)]: $f"; fail=1
  fi
done
while IFS=: read -r f n _; do
  start=$((n > 3 ? n - 3 : 1))
  if ! sed -n "${start},$((n - 1))p" "$f" | grep -q '// SAFETY:'; then
    echo "unsafe without a // SAFETY: comment: $f:$n"; fail=1
  fi
done < <(git ls-files '*.rs' | xargs grep -n -E 'unsafe (\{|impl)' | grep -v -E '^[^:]*:[0-9]+:\s*//')
uses=$(git ls-files '*.rs' | xargs grep -c -E 'unsafe (\{|impl)' | awk -F: '{ s += $2 } END { print s }')
if [ "$fail" -ne 0 ]; then echo "unsafe check FAILED"; exit 1; fi
echo "unsafe check: every crate root forbids unsafe but $ALLOWED; $uses unsafe blocks/impls, each with a SAFETY comment"
