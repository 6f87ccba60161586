#!/usr/bin/env bash
# expect_exit.sh CODE PATTERN COMMAND...: runs COMMAND and passes when it exits
# with CODE and its output (stdout and stderr) matches the extended regex PATTERN.
set -u
expected="$1"
pattern="$2"
shift 2
output="$("$@" 2>&1)"
status=$?
if [ "$status" -ne "$expected" ]; then
  printf 'expected exit %s, got %s from: %s\n%s\n' "$expected" "$status" "$*" "$output"
  exit 1
fi
if ! printf '%s' "$output" | grep -Eq -- "$pattern"; then
  printf 'output of %s does not match /%s/:\n%s\n' "$*" "$pattern" "$output"
  exit 1
fi
