#!/usr/bin/env bash
# Runs every tests/*.test with rostest (in the sourced ROS environment), each log in $1 (a folder),
# and closes with one line of totals: "rostest: N passed, F failed". Exit 1 if any test failed.
set -u
logs=${1:?usage: rostest_all.sh LOG_DIR}
mkdir -p "$logs"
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
echo "rostest: $passed passed, $failed failed"
exit $status
