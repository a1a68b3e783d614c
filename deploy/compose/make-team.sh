#!/bin/sh
# The compose team's one-shot setup (service `setup`): simulates the scenario mounted at /scenario
# into /team/sim (deterministic: same seed, same run) — unless a dataset is mounted at /team/sim
# already — and writes /team/<robot>.yaml from /templates/<robot>.yaml.in with one common replay
# start instant, so that every robot's CSI and poses are replayed on the same clock.
set -eu
lead_s=${WSR_START_LEAD_S:-20}      # seconds for the other containers to start and discover each other
if [ ! -d /team/sim/Dataset ]; then
  wsr simulate --scenario "${WSR_SCENARIO:-/scenario/default.yaml}" --out /team/sim --quiet
fi
start_ms=$(( $(date +%s) * 1000 + lead_s * 1000 ))
for t in /templates/*.yaml.in; do
  sed "s/@START_MS@/$start_ms/g" "$t" > "/team/$(basename "$t" .in)"
done
echo "team configs written; replay starts at $start_ms ms (in ${lead_s} s)"
