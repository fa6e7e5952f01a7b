#!/usr/bin/env bash
# ./laflector demo builds only `scripts/demo.sh --apps`: that list must be exactly the apps demo.sh runs.
set -euo pipefail
repo="$1"
listed="$("$repo/scripts/demo.sh" --apps | tr ' ' '\n' | sort -u)"
called="$(grep -o '"\$bin/laflector-[a-z]*"' "$repo/scripts/demo.sh" | sed 's/.*bin\///; s/"//' | sort -u)"
if [ "$listed" != "$called" ]; then
  echo "scripts/demo.sh --apps lists:"; echo "$listed"; echo "but demo.sh runs:"; echo "$called"; exit 1
fi
if grep -n 'build/bin/' "$repo/scripts/demo.sh"; then echo "demo.sh: call apps as \"\$bin/...\" (above)"; exit 1; fi
echo "demo apps: $(echo $listed)"
