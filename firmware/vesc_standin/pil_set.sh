#!/bin/sh
# SPDX-License-Identifier: Apache-2.0
# The whole processor-in-the-loop set through the VESC stand-in (make pil-vesc, docs/FIRMWARE.md):
# the DISABLED_ runs of tests/firmware/vesc_standin_test.cpp in SHARDS shards side by side (each run
# waits on the serial link far more than it computes), a verdict per run, the wall time, exit 1 if
# any run disagrees with the host.
# Usage: pil_set.sh TEST_BINARY LOG_DIR [SHARDS]
set -u
test_bin=$1
logs=$2
shards=${3:-4}
mkdir -p "$logs"
rm -f "$logs"/shard*.log "$logs"/shard*.rc
start=$(date +%s)
i=0
while [ "$i" -lt "$shards" ]; do
  (
    GTEST_TOTAL_SHARDS=$shards GTEST_SHARD_INDEX=$i "$test_bin" --gtest_also_run_disabled_tests \
      --gtest_filter='*VescStandin*.DISABLED_*' >"$logs/shard$i.log" 2>&1
    echo $? >"$logs/shard$i.rc"
  ) &
  i=$((i + 1))
done
wait
failed=0
for rc in "$logs"/shard*.rc; do [ "$(cat "$rc")" = 0 ] || failed=1; done
end=$(date +%s)
grep -h '^VERDICT' "$logs"/shard*.log | sort
runs=$(grep -h '^VERDICT' "$logs"/shard*.log | wc -l)
bad=$(grep -h '^VERDICT' "$logs"/shard*.log | grep -c 'DISAGREES')
echo "pil-vesc: $runs runs, $bad disagreeing, $((end - start)) s of wall time in $shards shards (logs in $logs)"
if [ "$failed" -ne 0 ] || [ "$bad" -ne 0 ]; then
  grep -h -B2 -A8 'Failure' "$logs"/shard*.log | head -80
  exit 1
fi
