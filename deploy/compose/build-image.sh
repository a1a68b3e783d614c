#!/usr/bin/env bash
# Builds the wsr images without any image registry: a Debian 12 base made by `debootstrap` from the
# Debian archive that apt is configured for, `docker import`ed, plus a `cmake --install` of a host build
# copied in (no compile and no network inside docker).
#   deploy/compose/build-image.sh BUILD_DIR       (root; docker.io, debootstrap)
# Images: wsr-base:bookworm (the runtime libraries + systemd), wsr:latest (what deploy/compose/team.yml
# runs), wsr-systemd:latest (wsr:latest booting systemd as PID 1: tests/system/engine_systemd_test.py).
# The debootstrap tarball is cached as BUILD_DIR/engines/wsr-base-bookworm.tar.gz (delete it to refresh).
# Environment: DOCKER (default `docker`, e.g. "docker -H unix:///run/x/docker.sock").
set -euo pipefail
build=$(realpath "${1:?usage: build-image.sh BUILD_DIR}")
src=$(cd "$(dirname "$0")/../.." && pwd)
read -r -a docker <<<"${DOCKER:-docker}"
work=$build/engines
mkdir -p "$work"
tarball=$work/wsr-base-bookworm.tar.gz

# The shared libraries the installed binaries load (ldd → dpkg -S on bookworm), fastdds-tools for
# fast-discovery-server, systemd + dbus for the systemd image, procps for ps/kill in the tests.
packages=libfastrtps2.9,libfastcdr1,libfoonathan-memory0.7.2,libtinyxml2-9,libssl3,libsqlite3-0,fastdds-tools
packages+=,libspdlog1.10,libfmt9,libyaml-cpp0.7,libcairo2,libsystemd0
packages+=,systemd,systemd-sysv,dbus,procps

# The first archive URI apt uses for the bookworm suite (one-line sources.list or deb822 .sources).
apt_mirror() {
  local f
  for f in /etc/apt/sources.list /etc/apt/sources.list.d/*.list; do
    [ -f "$f" ] || continue
    awk '$1 == "deb" { i = 2; if ($2 ~ /^\[/) { while ($i !~ /\]$/) i++; i++ }
                       if ($(i + 1) == "bookworm") { print $i; exit } }' "$f"
  done
  for f in /etc/apt/sources.list.d/*.sources; do
    [ -f "$f" ] || continue
    awk 'BEGIN { RS = ""; FS = "\n" }
         { uri = ""; ok = 0
           for (j = 1; j <= NF; j++) {
             if ($j ~ /^URIs:/) { split($j, u, /[ \t]+/); uri = u[2] }
             if ($j ~ /^Suites:/) { n = split($j, s, /[ \t]+/); for (k = 2; k <= n; k++) if (s[k] == "bookworm") ok = 1 }
           }
           if (ok && uri != "") { print uri; exit } }' "$f"
  done
}

t0=$(date +%s.%N)
if [ ! -s "$tarball" ]; then
  mirror=$(apt_mirror | head -n1)
  [ -n "$mirror" ] || { echo "build-image: no bookworm archive in apt's sources" >&2; exit 1; }
  root=$work/rootfs
  rm -rf "$root"
  debootstrap --variant=minbase --include="$packages" bookworm "$root" "$mirror"
  rm -rf "$root"/var/cache/apt/archives/*.deb "$root"/var/lib/apt/lists/*
  tar -C "$root" --numeric-owner -czf "$tarball.tmp" . && mv "$tarball.tmp" "$tarball"
  rm -rf "$root"
  echo "build-image: debootstrap rootfs cached in $tarball ($(( $(stat -c %s "$tarball") / 1048576 )) MB)"
fi
t1=$(date +%s.%N)
"${docker[@]}" image inspect wsr-base:bookworm >/dev/null 2>&1 ||
  "${docker[@]}" import -c 'CMD ["/bin/bash"]' "$tarball" wsr-base:bookworm >/dev/null
t2=$(date +%s.%N)

# The host build, installed into a staging tree that becomes the image's /usr and /etc.
stage=$work/stage
rm -rf "$stage"
DESTDIR=$stage/root cmake --install "$build" --prefix /usr >/dev/null
cp "$src/deploy/compose/Dockerfile.prebuilt" "$stage/Dockerfile"
"${docker[@]}" build -q --network none --target wsr -t wsr:latest "$stage" >/dev/null
"${docker[@]}" build -q --network none --target wsr-systemd -t wsr-systemd:latest "$stage" >/dev/null
t3=$(date +%s.%N)
awk -v a="$t0" -v b="$t1" -v c="$t2" -v d="$t3" \
  'BEGIN { printf "build-image: rootfs %.1f s, import %.1f s, wsr images %.1f s\n", b - a, c - b, d - c }'
