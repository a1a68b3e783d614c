#!/usr/bin/env bash
# Every wsr service unit, as `cmake --install` writes it, has an overall exposure of at most 2.0 in
# `systemd-analyze security --offline=true` (0 = locked down, 10 = unprotected; docs/deploy.md lists
# each unit's score and the lines that earn it). The limit is the issue's: a unit that loses its
# sandbox lines must fail here, so the check is also run on a copy stripped of them.
# Usage: units_security.sh BUILD_DIR        (exit 77 = skipped: no systemd-analyze, or no --offline)
set -uo pipefail
build=$1
limit=2.0
if ! command -v systemd-analyze >/dev/null; then
  echo "SKIP: systemd-analyze is not installed (apt-get install systemd)"; exit 77
fi
tmp=$(mktemp -d /tmp/wsr-security-XXXXXX)
trap 'rm -rf "$tmp"' EXIT
# --offline (systemd 250+) reads the unit file alone; older versions reject the option.
printf '[Service]\nExecStart=/bin/true\n' >"$tmp/probe.service"
if ! systemd-analyze security --offline=true "$tmp/probe.service" >/dev/null 2>&1; then
  echo "SKIP: systemd-analyze security --offline=true is not supported here ($(systemd-analyze --version | head -n1))"
  exit 77
fi
if ! cmake --install "$build" --prefix "$tmp/prefix" >"$tmp/install.log" 2>&1; then
  echo "FAIL: cmake --install into a temporary prefix failed:"; tail -n 20 "$tmp/install.log"; exit 1
fi
cd "$tmp/prefix/lib/systemd/system" || exit 1

# Prints the overall exposure of unit file $1 ("" when the line is missing).
exposure() {
  systemd-analyze security --offline=true "$1" 2>/dev/null |
    sed -n 's/.*Overall exposure level for [^:]*: \([0-9][0-9.]*\).*/\1/p'
}
failures=0
n=0
for u in wsr-*.service; do
  n=$((n + 1))
  score=$(exposure "$u")
  if [ -z "$score" ]; then
    echo "FAIL: $u: no 'Overall exposure level' line in systemd-analyze security"; failures=$((failures + 1))
  elif awk -v s="$score" -v l="$limit" 'BEGIN { exit !(s > l) }'; then
    echo "FAIL: $u: exposure $score > $limit:"
    systemd-analyze security --offline=true "$u" 2>/dev/null | grep '✗'
    failures=$((failures + 1))
  else
    echo "security $u: exposure $score <= $limit"
  fi
done
[ "$n" -eq 5 ] || { echo "FAIL: $n service units installed, expected 5"; failures=$((failures + 1)); }

# The check must be able to fail: the aoa-engine unit without its syscall filter, /proc, user and IP
# lines (what this unit had before issue 11: 3.2) is over the limit.
grep -v '^SystemCallFilter=\|^ProtectProc=\|^ProcSubset=\|^PrivateUsers=\|^IPAddress' wsr-aoa-engine.service \
  >"$tmp/stripped.service"
score=$(exposure "$tmp/stripped.service")
if [ -z "$score" ] || ! awk -v s="$score" -v l="$limit" 'BEGIN { exit !(s > l) }'; then
  echo "FAIL: the stripped copy of wsr-aoa-engine.service scores '$score', not above $limit: the check is blind"
  failures=$((failures + 1))
else
  echo "stripped copy of wsr-aoa-engine.service: exposure $score > $limit (the check can fail)"
fi
[ "$failures" -eq 0 ] && echo "PASS: $n units at most $limit" || exit 1
