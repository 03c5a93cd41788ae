#!/usr/bin/env bash
# Runs every tests/*.test with rostest (in the sourced ROS environment), each log in $1 (a folder), then
# the fault tests (tests/ros_fault_checks.py, pytest driving launches), and closes with one line of totals:
# "rostest: N passed, F failed". Exit 1 if any test failed.
# Everything listens on loopback only (rostest's own master too; tests/network.test checks it).
set -u
logs=${1:?usage: rostest_all.sh LOG_DIR}
mkdir -p "$logs"
export ROS_IP=127.0.0.1 ROS_HOSTNAME=localhost
# (make rostest also sets UR10_CATCH_LOOPBACK_PRELOAD, which keeps robot_state_publisher on loopback.)
passed=0 failed=0 status=0
for t in "$(dirname "$0")"/*.test; do
  name=$(basename "$t" .test)
  echo "== rostest $name"
  rostest ur10_catch "$name.test" > "$logs/rostest-$name.log" 2>&1 || status=1
  tests=$(sed -n 's/^ \* TESTS: \([0-9]*\).*/\1/p' "$logs/rostest-$name.log" | tail -1)
  errors=$(sed -n 's/^.* \* ERRORS: \([0-9]*\).*/\1/p' "$logs/rostest-$name.log" | tail -1)
  failures=$(sed -n 's/^.* \* FAILURES: \([0-9]*\).*/\1/p' "$logs/rostest-$name.log" | tail -1)
  if [ -z "$tests" ]; then           # rostest itself failed before running tests
    tail -40 "$logs/rostest-$name.log"; failed=$((failed + 1)); status=1; continue
  fi
  bad=$((${errors:-0} + ${failures:-0}))
  passed=$((passed + tests - bad)) failed=$((failed + bad))
  [ "$bad" = 0 ] || { tail -60 "$logs/rostest-$name.log"; status=1; }
  sed -n '/^SUMMARY/,/FAILURES/p' "$logs/rostest-$name.log"
done
echo "== pytest ros_fault_checks"
here=$(dirname "$0")
python3 -m pytest -q -p no:cacheprovider "$here/ros_fault_checks.py" > "$logs/ros_fault_checks.log" 2>&1 || status=1
tail -1 "$logs/ros_fault_checks.log"
fault_passed=$(grep -Eo '[0-9]+ passed' "$logs/ros_fault_checks.log" | tail -1 | cut -d' ' -f1)
fault_failed=$(grep -Eo '[0-9]+ (failed|error)' "$logs/ros_fault_checks.log" | tail -1 | cut -d' ' -f1)
[ "${fault_failed:-0}" = 0 ] || grep -E "^(FAILED|ERROR)" "$logs/ros_fault_checks.log"
passed=$((passed + ${fault_passed:-0})) failed=$((failed + ${fault_failed:-0}))
[ -n "$fault_passed$fault_failed" ] || { tail -30 "$logs/ros_fault_checks.log"; failed=$((failed + 1)); status=1; }
echo "rostest: $passed passed, $failed failed"
exit $status
