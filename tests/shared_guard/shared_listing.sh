#!/usr/bin/env bash
# Tests write only into their temporary folders; ../shared is read-only (a user's copy may be).
#   shared_listing.sh snapshot SHARED_DIR LISTING   before every test (CTest fixture setup)
#   shared_listing.sh compare  SHARED_DIR LISTING   after every test (fixture cleanup): fails naming
#                                                   each file created, removed or changed under SHARED_DIR
# The listing holds every file and folder under SHARED_DIR with its type, size, mode and mtime.
set -euo pipefail
what="$1"; shared="$2"; listing="$3"
list() { (cd "$shared" && find . -printf '%y\t%s\t%m\t%T@\t%p\n' | LC_ALL=C sort -t "$(printf '\t')" -k5); }
if [ ! -d "$shared" ]; then
  echo "no $shared: nothing to guard"; : > "$listing"; exit 0
fi
case "$what" in
  snapshot)
    list > "$listing"
    echo "listed $(wc -l < "$listing") entries under $shared"
    ;;
  compare)
    [ -f "$listing" ] || { echo "no listing $listing: run the snapshot first"; exit 1; }
    now="$(mktemp)"; trap 'rm -f "$now"' EXIT
    list > "$now"
    if ! diff -q "$listing" "$now" > /dev/null; then
      echo "FAILED: something wrote under $shared while the tests ran (tests write only into their temporary folders):"
      awk -F '\t' 'NR == FNR { before[$5] = $2 " " $4; next }
           { now[$5] = $2 " " $4 }
           END {
             for (p in now) if (!(p in before)) print "  created: " p
             for (p in before) if (!(p in now)) print "  removed: " p
             for (p in now) if ((p in before) && before[p] != now[p]) {
               split(before[p], b, " "); split(now[p], n, " ")
               print "  changed: " p " (size " b[1] " -> " n[1] ", mtime " b[2] " -> " n[2] ")"
             }
           }' "$listing" "$now" | sort
      exit 1
    fi
    echo "unchanged: $(wc -l < "$now") entries under $shared"
    ;;
  *) echo "usage: $0 snapshot|compare SHARED_DIR LISTING" >&2; exit 2 ;;
esac
