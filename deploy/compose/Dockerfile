# wsr on Debian 12, from Debian's own packages only. Build from the repository root:
#   docker build -f deploy/compose/Dockerfile -t wsr .
# The RUN steps are the CI's own scripts (tools/install-deps.sh, tools/build.sh), so CI building the
# project is the lint of this file (tests/system: dockerfile_steps).
# No registry at hand: deploy/compose/build-image.sh builds the same image from a debootstrap base and
# a host build instead (Dockerfile.prebuilt); `--build-arg BASE_IMAGE=wsr-base:bookworm` uses that base here.
ARG BASE_IMAGE=debian:12
FROM ${BASE_IMAGE}
COPY . /src
WORKDIR /src
RUN tools/install-deps.sh && rm -rf /var/lib/apt/lists/*
RUN BUILD_DIR=/build tools/build.sh -DWSR_BUILD_TESTS=OFF && cmake --install /build --prefix /usr && rm -rf /build
WORKDIR /
CMD ["wsr", "--help"]
