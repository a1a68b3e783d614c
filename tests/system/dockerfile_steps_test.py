#!/usr/bin/env python3
"""deploy/compose/Dockerfile builds like CI: Debian 12 base, and every RUN step is one of the CI's
own commands (tools/install-deps.sh, tools/build.sh, cmake --install, apt list cleanup) — no pip,
curl, wget or git, i.e. nothing outside Debian's packages. CI runs those scripts on every build
(.ci/run → tools/run-tests.sh), which is what lints the Dockerfile without a Docker engine.
Usage: dockerfile_steps_test.py SOURCE_DIR"""
import os
import re
import sys

src = sys.argv[1]
text = open(os.path.join(src, "deploy/compose/Dockerfile")).read()
lines = [l.strip() for l in re.sub(r"\\\n", " ", text).splitlines() if l.strip() and not l.strip().startswith("#")]
# `ARG BASE_IMAGE=debian:12` + `FROM ${BASE_IMAGE}`: the base is the ARG's default.
args = dict(re.match(r"ARG (\w+)=(\S+)", l).groups() for l in lines if re.match(r"ARG \w+=\S+", l))
froms = [re.sub(r"\$\{(\w+)\}", lambda m: args.get(m.group(1), m.group(0)), l) for l in lines if l.upper().startswith("FROM ")]
runs = [l[4:].strip() for l in lines if l.upper().startswith("RUN ")]
fail = []
if not froms or not all(re.match(r"FROM debian:(12|bookworm)(-slim)?(\s|$)", f) for f in froms):
    fail.append(f"base image is not Debian 12: {froms}")
allowed = [r"tools/install-deps\.sh", r"(BUILD_DIR=\S+ )?tools/build\.sh( -D\S+)*", r"cmake --install \S+( --prefix \S+)?",
           r"rm -rf \S+"]
used = set()
for run in runs:
    for step in (s.strip() for s in run.split("&&")):
        if not any(re.fullmatch(a, step) for a in allowed):
            fail.append(f"RUN step '{step}' is not one of CI's commands")
        used.add(step.split()[0] if not step.startswith("BUILD_DIR=") else step.split()[1])
for script in ("tools/install-deps.sh", "tools/build.sh"):
    if script not in used:
        fail.append(f"the Dockerfile never runs {script}")
    if not os.access(os.path.join(src, script), os.X_OK):
        fail.append(f"{script} is not an executable script")
ci = open(os.path.join(src, "tools/run-tests.sh")).read()
for script in ("tools/install-deps.sh", "tools/build.sh"):
    if script not in ci:
        fail.append(f"CI (tools/run-tests.sh) does not run {script}, so it does not lint the Dockerfile")
for f in fail:
    print("FAIL: " + f)
if fail:
    sys.exit(1)
print(f"PASS: FROM {froms[0][5:]}; RUN steps: {' | '.join(runs)}")
