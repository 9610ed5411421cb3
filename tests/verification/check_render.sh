#!/usr/bin/env bash
# Renders a run folder's snapshots off-screen (xvfb-run + pvpython, docs/tools/render_snapshot.py)
# and checks that the PNG is not blank. An X server that fails to come up (seen under load, or
# when another xvfb-run picks the same display) is retried on another display, up to 3 times.
# Usage: check_render.sh XVFB_RUN PVPYTHON ROOT RUN_DIR PNG
set -uo pipefail
xvfb_run=$1; pvpython=$2; root=$3; run_dir=$4; png=$5
rm -f "$png"
for attempt in 1 2 3; do
  if "$xvfb_run" -a -n $((100 + RANDOM % 800)) "$pvpython" "$root/docs/tools/render_snapshot.py" \
       "$run_dir" "$png" --bonds --cut y --size 800 600 > render.log 2>&1; then
    exec "$pvpython" "$root/tests/verification/check_png_not_blank.py" "$png" --size 800 600
  fi
  grep -q "bad X server connection\|Xvfb failed" render.log || break  # a real failure: report it
  echo "attempt $attempt: no X server, retrying on another display"
  sleep 2
done
cat render.log
echo "FAIL: rendering $run_dir"
exit 1
