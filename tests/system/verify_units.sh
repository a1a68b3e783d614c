#!/usr/bin/env bash
# Every systemd unit of deploy/systemd passes `systemd-analyze verify` against the binaries that
# `cmake --install` put in a temporary prefix, with no warning at all (verify exits 0 on many
# mistakes, e.g. a bad Type=, and only prints them), and carries the deployment contract:
# Type=notify + WatchdogSec, Restart=on-failure but not after exit 2 (a config error), the
# EnvironmentFile, User=wsr, hardening (syscall filter, /proc, IP allow-list), capabilities and realtime
# only for csi-capture.
# The units carry the paths of the prefix they were installed to (deploy/install_units.cmake), not the
# configured one: ExecStart must be the temporary prefix's binary.
# Usage: verify_units.sh BUILD_DIR        (exit 77 = skipped)
set -uo pipefail
build=$1
if ! command -v systemd-analyze >/dev/null; then
  echo "SKIP: systemd-analyze is not installed (apt-get install systemd)"; exit 77
fi
tmp=$(mktemp -d /tmp/wsr-units-XXXXXX)
trap 'rm -rf "$tmp"' EXIT
if ! cmake --install "$build" --prefix "$tmp/prefix" >"$tmp/install.log" 2>&1; then
  echo "FAIL: cmake --install into a temporary prefix failed:"; tail -n 20 "$tmp/install.log"; exit 1
fi
units_dir="$tmp/prefix/lib/systemd/system"
failures=0
bad() { echo "FAIL: $*"; failures=$((failures + 1)); }
services="csi-capture pose-provider pairing-service aoa-engine localizer"
for s in $services; do [ -f "$units_dir/wsr-$s.service" ] || bad "wsr-$s.service not installed in lib/systemd/system"; done
[ -f "$units_dir/wsr.target" ] || bad "wsr.target not installed"
[ -f "$tmp/prefix/lib/sysusers.d/wsr.conf" ] || bad "lib/sysusers.d/wsr.conf (the wsr user) not installed"
[ -f "$tmp/prefix/share/wsr/dds/robot.xml" ] || bad "share/wsr/dds/robot.xml not installed"
[ -f "$tmp/prefix/etc/wsr/robots/rx.yaml" ] || bad "etc/wsr/robots/rx.yaml (the robot configs) not installed"
grep -qx "WSR_CONFIG_DIR=$tmp/prefix/etc/wsr/robots" "$tmp/prefix/share/wsr/systemd/robot.env" ||
  bad "share/wsr/systemd/robot.env does not point WSR_CONFIG_DIR at the installed configs"
[ "$failures" -eq 0 ] || exit 1

mkdir -p "$tmp/units"
cp "$units_dir"/wsr* "$tmp/units/"
cd "$tmp/units"
for u in wsr-*.service wsr.target; do
  out=$(systemd-analyze verify "$u" 2>&1); rc=$?
  if [ $rc -ne 0 ] || [ -n "$out" ]; then bad "systemd-analyze verify $u: rc $rc: $out"; else echo "verify $u: rc 0, no messages"; fi
done

# The check itself must be able to fail: a broken copy is reported.
sed 's/^Type=notify/Type=notifyy/' wsr-aoa-engine.service > broken.service
out=$(systemd-analyze verify broken.service 2>&1)
[ -n "$out" ] || bad "systemd-analyze verify said nothing about Type=notifyy: the check is blind"
rm -f broken.service
sed "s|$tmp/prefix/bin/wsr-aoa-engine|$tmp/prefix/bin/wsr-missing|" wsr-aoa-engine.service > missing.service
systemd-analyze verify missing.service >/dev/null 2>&1 && bad "verify accepted a missing ExecStart binary"
rm -f missing.service

# The contract, unit by unit.
need() { grep -qx -- "$2" "$1" || bad "$1 lacks '$2'"; }
for s in $services; do
  u=wsr-$s.service
  for line in Type=notify WatchdogSec=10s Restart=on-failure RestartPreventExitStatus=2 User=wsr Group=wsr \
      StateDirectory=wsr LogsDirectory=wsr ProtectSystem=strict PrivateTmp=yes NoNewPrivileges=yes PartOf=wsr.target WantedBy=wsr.target; do
    need "$u" "$line"
  done
  grep -qx "EnvironmentFile=$tmp/prefix/etc/wsr/robot.env" "$u" || bad "$u has no EnvironmentFile=$tmp/prefix/etc/wsr/robot.env"
  grep -q "^ExecStart=$tmp/prefix/bin/wsr-$s " "$u" || bad "$u does not start the installed wsr-$s"
  if [ "$s" = csi-capture ]; then
    need "$u" "AmbientCapabilities=CAP_NET_ADMIN CAP_NET_RAW"
    need "$u" "CapabilityBoundingSet=CAP_NET_ADMIN CAP_NET_RAW"
  else
    need "$u" "AmbientCapabilities="
    need "$u" "CapabilityBoundingSet="
  fi
  # Fast DDS lists the interfaces with getifaddrs(), a netlink socket: every service needs AF_NETLINK.
  grep -q '^RestrictAddressFamilies=.* AF_NETLINK\( \|$\)' "$u" || bad "$u does not allow AF_NETLINK (getifaddrs)"
  grep -c '^AmbientCapabilities=\|^CapabilityBoundingSet=' "$u" | grep -qx 2 || bad "$u sets capabilities more than once"
  # The sandbox of issue 11 (docs/deploy.md, "Hardening"; the exposure score is units_security.sh's).
  for line in SystemCallFilter=@system-service "SystemCallFilter=~@privileged @resources" SystemCallErrorNumber=EPERM \
      ProtectProc=invisible ProcSubset=pid RemoveIPC=yes IPAddressDeny=any; do
    need "$u" "$line"
  done
  grep -q '^IPAddressAllow=.*localhost' "$u" || bad "$u does not allow localhost (IPAddressAllow=)"
  if [ "$s" = csi-capture ]; then
    # SCHED_FIFO for the responder through RLIMIT_RTPRIO, not CAP_SYS_NICE; capabilities need the host userns.
    need "$u" "RestrictRealtime=no"
    need "$u" "LimitRTPRIO=20"
    need "$u" "SystemCallFilter=sched_setscheduler"
    grep -q '^PrivateUsers=yes' "$u" && bad "$u has PrivateUsers=yes: its capabilities would not count"
  else
    need "$u" "RestrictRealtime=yes"
    need "$u" "PrivateUsers=yes"
  fi
done
for s in $services; do grep -q "wsr-$s.service" wsr.target || bad "wsr.target does not want wsr-$s.service"; done
[ "$failures" -eq 0 ] && echo "PASS: 6 units verified" || exit 1
