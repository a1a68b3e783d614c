#!/usr/bin/env bash
# deploy/compose/team.yml is a valid compose file in both discovery variants (docker-compose v1
# validates without an engine), and the check can fail: a broken copy is rejected.
# Usage: compose_config_test.sh SOURCE_DIR        (exit 77 = skipped)
set -uo pipefail
src=$1
if ! command -v docker-compose >/dev/null; then
  echo "SKIP: docker-compose is not installed (apt-get install -y --no-install-recommends docker-compose)"; exit 77
fi
cd "$src/deploy/compose"
fail=0
if docker-compose -f team.yml config -q; then echo "compose team.yml (multicast): config -q rc 0"; else echo "FAIL: team.yml (multicast)"; fail=1; fi
if WSR_DISCOVERY=discovery-server COMPOSE_PROFILES=discovery-server docker-compose -f team.yml config -q; then
  echo "compose team.yml (discovery-server): config -q rc 0"; else echo "FAIL: team.yml (discovery-server)"; fail=1; fi
# Every robot-service the team needs is there, each with its robot's config.
services=$(docker-compose -f team.yml config --services)
for r in rx tx2 tx3 tx4; do
  for s in csi-capture pose-provider pairing-service aoa-engine localizer; do
    # A here-string, not `echo | grep -q`: under pipefail, grep -q exiting at its first match can kill
    # the echo with SIGPIPE and fail the pipeline although the service is there.
    grep -qx "$r-$s" <<<"$services" || { echo "FAIL: no service $r-$s in: $(tr '\n' ' ' <<<"$services")"; fail=1; }
  done
  [ -f "team/$r.yaml.in" ] || { echo "FAIL: no team/$r.yaml.in"; fail=1; }
done
# Link-local addresses only: the team network is a 169.254.x.0/24 and the Discovery Server sits in it.
subnet=$(sed -n 's/^ *- subnet: \(.*\)$/\1/p' team.yml)
if [[ ! $subnet =~ ^169\.254\.([0-9]+)\.0/24$ ]]; then echo "FAIL: team network '$subnet' is not a link-local /24"; fail=1; fi
prefix=${subnet%0/24}
grep -q "ipv4_address: ${prefix}2$" team.yml || { echo "FAIL: the discovery service is not at ${prefix}2"; fail=1; }
grep -q "\"-l\", \"${prefix}2\"" team.yml || { echo "FAIL: fast-discovery-server does not listen on ${prefix}2"; fail=1; }
grep -q "<address>${prefix}2</address>" dds/discovery-server.xml || { echo "FAIL: dds/discovery-server.xml does not name ${prefix}2"; fail=1; }
# (an IPv4 address: four dot-separated decimals not inside a longer dotted run such as the GUID prefix)
if grep -Eq '(^|[^.0-9a-f])([0-9]{1,3}\.){3}[0-9]{1,3}($|[^.0-9a-f])' <(grep -Ev '169\.254\.' team.yml dds/*.xml); then
  echo "FAIL: an address outside 169.254.0.0/16 in the compose files"; fail=1; fi
# The profiles the containers use exist and are UDP only (no shared memory across containers).
for p in multicast discovery-server; do
  [ -f "dds/$p.xml" ] || { echo "FAIL: dds/$p.xml missing"; fail=1; continue; }
  grep -q '<type>SHM</type>' "dds/$p.xml" && { echo "FAIL: dds/$p.xml uses shared memory"; fail=1; }
  grep -q '<useBuiltinTransports>false</useBuiltinTransports>' "dds/$p.xml" || { echo "FAIL: dds/$p.xml keeps the built-in (SHM) transport"; fail=1; }
done
tmp=$(mktemp /tmp/wsr-compose-XXXXXX.yml)
trap 'rm -f "$tmp"' EXIT
sed 's/^    <<: \*wsr-service$/    <<: *wsr-servic/' team.yml > "$tmp"
if docker-compose -f "$tmp" config -q 2>/dev/null; then echo "FAIL: a broken compose file passed: the check is blind"; fail=1; fi
[ $fail -eq 0 ] && echo PASS || exit 1
