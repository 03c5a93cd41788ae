#!/usr/bin/env bash
# Links each package under compat/ into a catkin workspace's src folder (make setup's workspace step).
# The UR driver's message packages (DRIVER_MESSAGES) are copies for machines that lack them: where an
# installed one is found (rospack, on the package path without this repository and WS_SRC), that one is
# used and no copy is linked (a link an earlier set-up left is removed). Prints one line per package.
# Usage: link-into-workspace.sh WS_SRC
set -euo pipefail
src=${1:?usage: link-into-workspace.sh WS_SRC}
here=$(cd "$(dirname "$0")" && pwd)
repo=$(dirname "$here")
DRIVER_MESSAGES=" ur_dashboard_msgs ur_msgs "

installed() {   # the path of an installed package $1 that is not ours, or nothing
  local path="" entry kept=()
  IFS=: read -ra entries <<< "${ROS_PACKAGE_PATH:-}"
  for entry in "${entries[@]}"; do
    case "$(readlink -f "$entry" 2>/dev/null || echo "$entry")" in "$repo"*|"$(readlink -f "$src")"*) ;; *) kept+=("$entry");; esac
  done
  cache=$(mktemp -d)    # rospack's crawl cache lives in ROS_HOME: a fresh one sees no link just removed
  path=$(ROS_HOME=$cache ROS_PACKAGE_PATH=$(IFS=:; echo "${kept[*]:-}") rospack find "$1" 2>/dev/null || true)
  rm -rf "$cache"
  case "$(readlink -f "$path" 2>/dev/null)" in ""|"$repo"*) ;; *) echo "$path";; esac
}

for dir in "$here"/*/; do
  name=$(basename "$dir")
  if [[ $DRIVER_MESSAGES == *" $name "* ]]; then
    rm -f "$src/$name"
    theirs=$(installed "$name")
    if [ -n "$theirs" ]; then
      echo "$name: the installed package is used ($theirs)"
      continue
    fi
  fi
  ln -sfn "$dir" "$src/$name"
  echo "$name: ur10_catch's (compat/$name)"
done
