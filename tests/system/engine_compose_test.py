#!/usr/bin/env python3
"""The compose team on a real Docker engine (docs/deploy.md, section 2).

A private dockerd (engine_docker.py: no default bridge, no iptables), the images built without a
registry (deploy/compose/build-image.sh: debootstrap base + this build's `cmake --install`), then
deploy/compose/team.yml: 4 robots x 5 services replaying the default simulator scenario on a
link-local network. Asserts:
  - every installed binary finds its libraries in the image (the base's package list is complete);
  - every container's address is on the team's 169.254.78.0/24, nothing else;
  - the `bearings` container gets rx's bearing to tx2, tx3 and tx4 (status ok, packets used > 0) and
    the localization;
  - rx-aoa-engine, its process killed (a crash: SIGKILL from outside, not `docker kill`, which
    marks the container as stopped on purpose and disables its restart policy), is restarted by the
    restart policy, and the restarted engine answers for all three neighbours again (from the link
    windows the pairing service keeps for late joiners: TRANSIENT_LOCAL);
  - `down -v` removes every container, the network and the volume.
Prints the figures (image build, up -> bearings, kill -> restarted -> answered, down).
Usage: engine_compose_test.py --source-dir SRC --build-dir BUILD [--discovery-server]   (77 = skipped)"""
import argparse
import datetime
import json
import math
import os
import re
import shutil
import signal
import sys
import time

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import engine_docker  # noqa: E402

# Ground truth of the default scenario (config/scenarios/default.yaml): rx drives a 180 deg left arc of
# radius r = 0.32 m from (0.05, -0.48) heading +x: circle centre (0.05, -0.16), and the mean antenna
# position over the arc (the aperture centroid, what the plane-wave fit measures from) lies 2r/pi
# further +x. The neighbours stand still at their robot.neighbours positions (team/rx.yaml.in).
APERTURE_CENTROID_M = (0.05 + 2 * 0.32 / math.pi, -0.48 + 0.32)
NEIGHBOUR_XY_M = {"tx2": (-2.42, 2.65), "tx3": (2.53, -2.65), "tx4": (-3.73, -1.49)}
# The localizer solves for the window's start pose: rx's start, (0.05, -0.48).
RX_START_M = (0.05, -0.48)
MAX_POSITION_ERROR_M = 0.3
MAX_AZIMUTH_ERROR_DEG = 3.0  # the simulator's LOS default: 1.25 deg mean, 1.6 deg p90 (docs/simulation.md)
PROJECT = "wsrteam"
NEIGHBOURS = ("tx2", "tx3", "tx4")
SUBNET_PREFIX = "169.254.78."
BEARING_RE = re.compile(r"^(\S+)\s+rx -> (tx\d): azimuth (-?[\d.]+) deg, elevation (-?[\d.]+) deg, "
                        r"variance [\d.]+ \((accepted|rejected)\), (\d+) packets used, window (\d+)$")


def log_time(stamp):
    """docker logs -t stamp (RFC 3339, nanoseconds, UTC) -> unix seconds."""
    m = re.match(r"(\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d)(?:\.(\d+))?Z", stamp)
    t = datetime.datetime.strptime(m.group(1), "%Y-%m-%dT%H:%M:%S").replace(tzinfo=datetime.timezone.utc)
    return t.timestamp() + (float("0." + m.group(2)) if m.group(2) else 0.0)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--source-dir", required=True)
    ap.add_argument("--build-dir", required=True)
    ap.add_argument("--discovery-server", action="store_true",
                    help="the Discovery Server variant (WSR_DISCOVERY=discovery-server COMPOSE_PROFILES=discovery-server)")
    args = ap.parse_args()
    engine_docker.skip_unless_engine_possible()
    if shutil.which("docker-compose") is None:
        print("SKIP: docker-compose is not installed (apt-get install -y --no-install-recommends docker-compose)")
        return engine_docker.SKIP
    src = os.path.abspath(args.source_dir)
    compose_file = os.path.join(src, "deploy/compose/team.yml")
    failures = []
    engine = engine_docker.PrivateDocker(os.path.abspath(args.build_dir))
    # Seconds from the setup to the common replay start: 20 containers must be up and discovered by
    # then. Up takes ~20 s on a quiet 2-core machine, 57-105 s while it builds: 60 s of margin (the
    # test says so when the team was late; WSR_START_LEAD_S in the environment overrides).
    engine.env.setdefault("WSR_START_LEAD_S", "60")
    if args.discovery_server:
        engine.env.update(WSR_DISCOVERY="discovery-server", COMPOSE_PROFILES="discovery-server")
    compose = ["docker-compose", "-p", PROJECT, "-f", compose_file]

    def container(service):
        return f"{PROJECT}_{service}_1"

    def inspect(name):
        return json.loads(engine.docker("inspect", name).stdout)[0]

    try:
        engine.start()
        build_s = engine_docker.build_images(engine, src, os.path.abspath(args.build_dir))
        print(f"images built in {build_s:.1f} s", flush=True)

        missing = engine.docker("run", "--rm", "--network", "none", "wsr:latest", "sh", "-c",
                                "ldd /usr/bin/wsr /usr/bin/wsr-* /usr/bin/fast-discovery-server | grep 'not found' || true")
        if missing.stdout.strip():
            failures.append("libraries missing in the image: " + " ".join(missing.stdout.split()))
        else:
            print("image: every installed binary finds its libraries", flush=True)

        t_up = time.time()
        engine.run(compose + ["up", "-d", "--no-build"], capture_output=True, text=True)
        up_s = time.time() - t_up
        print(f"docker-compose up -d: {up_s:.1f} s ({'Discovery Server' if args.discovery_server else 'multicast'}"
              " discovery; setup simulated the scenario, then the team started)", flush=True)
        setup_log = engine.docker("logs", container("setup")).stdout
        m = re.search(r"replay starts at (\d+) ms", setup_log)
        replay_start = int(m.group(1)) / 1000.0 if m else None
        if replay_start is not None:
            margin_s = replay_start - (t_up + up_s)
            print(f"team up {margin_s:.1f} s before the replay start (WSR_START_LEAD_S={engine.env['WSR_START_LEAD_S']})",
                  flush=True)
            if margin_s < 0:
                failures.append(f"the team was up only {-margin_s:.1f} s after the replay start: raise WSR_START_LEAD_S")

        names = engine.docker("ps", "-a", "--filter", f"label=com.docker.compose.project={PROJECT}",
                              "--format", "{{.Names}}").stdout.split()
        for n in names:
            nets = inspect(n)["NetworkSettings"]["Networks"]
            ips = [v["IPAddress"] for v in nets.values() if v["IPAddress"]]
            if not inspect(n)["State"]["Running"]:
                continue  # setup is done (and bearings may be): an exited container has no address
            if not ips or not all(ip.startswith(SUBNET_PREFIX) for ip in ips):
                failures.append(f"{n} has addresses {ips}, not only {SUBNET_PREFIX}0/24")
        print(f"{len(names)} containers, the running ones on {SUBNET_PREFIX}0/24 only" if not failures else failures[-1],
              flush=True)

        # The bearings container: three answers, then the localization, then it exits.
        deadline = time.time() + 300
        state = {}
        while time.time() < deadline:
            state = inspect(container("bearings"))["State"]
            if state["Status"] == "exited":
                break
            time.sleep(1)
        out = engine.docker("logs", "-t", container("bearings")).stdout
        print("bearings container output:\n  " + "\n  ".join(out.strip().splitlines()), flush=True)
        answers = {}
        for line in out.splitlines():
            bm = BEARING_RE.match(line.strip())
            if bm:
                answers[bm.group(2)] = (log_time(bm.group(1)), float(bm.group(3)), int(bm.group(6)), int(bm.group(7)))
        loc = [json.loads(line.split(" ", 1)[1]) for line in out.splitlines() if line.split(" ", 1)[-1].startswith("{")]
        if state.get("ExitCode") != 0:
            failures.append(f"bearings exited with {state.get('ExitCode')} ({state.get('Status')})")
        for nb in NEIGHBOURS:
            if nb not in answers or answers[nb][2] <= 0:
                failures.append(f"no bearing rx -> {nb} with packets used in the bearings output")
        for nb, (_, az, _, _) in answers.items():
            dx, dy = (NEIGHBOUR_XY_M[nb][i] - APERTURE_CENTROID_M[i] for i in (0, 1))
            truth = math.degrees(math.atan2(dy, dx))
            err = (az - truth + 180) % 360 - 180
            print(f"rx -> {nb}: {az:.2f} deg, true {truth:.2f} deg from the aperture centroid, error {err:+.2f} deg")
            if abs(err) > MAX_AZIMUTH_ERROR_DEG:
                failures.append(f"rx -> {nb}: azimuth {az} deg is {err:+.1f} deg off the truth {truth:.1f} deg")
        if not loc or not loc[-1].get("ok") or loc[-1].get("rays_used") != 3:
            failures.append(f"the last localization is not a 3-ray fix: {loc[-1] if loc else 'none'}")
        else:
            x, y = loc[-1]["position_m"][:2]
            off_m = math.hypot(x - RX_START_M[0], y - RX_START_M[1])
            print(f"localization: {len(loc)} updates, the last from {loc[-1]['rays_used']} rays at "
                  f"({x:.3f}, {y:.3f}) m, {off_m:.3f} m from rx's true start {RX_START_M}", flush=True)
            if off_m > MAX_POSITION_ERROR_M:
                failures.append(f"localization ({x:.3f}, {y:.3f}) m is {off_m:.2f} m from the truth {RX_START_M}")
        if answers:
            last = max(a[0] for a in answers.values())
            rel = f", {last - replay_start:.1f} s after the replay start" if replay_start else ""
            print(f"all bearings: {len(answers)}/3, last one {last - t_up:.1f} s after `up`{rel}", flush=True)

        # Crash rx-aoa-engine: SIGKILL its container's init from outside.
        victim = container("rx-aoa-engine")
        before = inspect(victim)
        t_kill = time.time()
        os.kill(before["State"]["Pid"], signal.SIGKILL)
        restarted_s = None
        while time.time() < t_kill + 60:
            st = inspect(victim)
            if st["RestartCount"] > before["RestartCount"] and st["State"]["Running"]:
                restarted_s = time.time() - t_kill
                break
            time.sleep(0.1)
        if restarted_s is None:
            failures.append(f"{victim} was not restarted within 60 s of its crash")
        else:
            print(f"{victim}: killed (SIGKILL), restarted by the restart policy after {restarted_s:.2f} s "
                  f"(RestartCount {st['RestartCount']}, exit code seen {st['State'].get('ExitCode')})", flush=True)
            ask = " ".join(
                f"wsr request --robot rx --neighbour {nb} --mode latest --timeout 60 & p{i}=$!;" for i, nb in
                enumerate(NEIGHBOURS)) + " rc=0; for p in $p0 $p1 $p2; do wait $p || rc=1; done; exit $rc"
            again = engine.run(compose + ["run", "--rm", "--no-deps", "-T", "bearings", "sh", "-c", ask],
                               check=False, capture_output=True, text=True, timeout=180)
            answered_s = time.time() - t_kill
            matches = [BEARING_RE.match("t " + line.strip()) for line in again.stdout.splitlines()]
            again_az = {bm.group(2): (float(bm.group(3)), int(bm.group(7))) for bm in matches if bm}
            got = set(again_az)
            first = {nb: (a[1], a[3]) for nb, a in answers.items()}
            if again_az != first:
                failures.append(f"the restarted engine's answers {again_az} differ from the first ones {first}")
            print("after the restart:\n  " + "\n  ".join(again.stdout.strip().splitlines()), flush=True)
            if again.returncode != 0 or got != set(NEIGHBOURS):
                failures.append(f"the restarted engine answered {sorted(got)} (rc {again.returncode}): {again.stderr[-500:]}")
            else:
                print(f"team answers again: 3/3 bearings {answered_s:.1f} s after the crash (a new `bearings` "
                      "container included), equal to the first answers (same window, same azimuths)", flush=True)
    except Exception as e:  # noqa: BLE001 - report and clean up
        failures.append(f"{type(e).__name__}: {e}")
        if hasattr(e, "stderr") and e.stderr:
            failures.append(str(e.stderr)[-2000:])
    finally:
        if engine.proc is not None and engine.proc.poll() is None:
            t_down = time.time()
            down = engine.run(compose + ["down", "-v", "--remove-orphans"], check=False, capture_output=True,
                              text=True, timeout=180)
            left = engine.docker("ps", "-aq", "--filter", f"label=com.docker.compose.project={PROJECT}",
                                 check=False).stdout.split()
            vols = [v for v in engine.docker("volume", "ls", "-q", check=False).stdout.split() if v.startswith(PROJECT)]
            nets = [n for n in engine.docker("network", "ls", "--format", "{{.Name}}", check=False).stdout.split()
                    if n.startswith(PROJECT)]
            if down.returncode != 0 or left or vols or nets:
                failures.append(f"down -v left containers {left}, volumes {vols}, networks {nets} (rc {down.returncode})")
            else:
                print(f"docker-compose down -v: {time.time() - t_down:.1f} s, no container, volume or network left")
        engine.stop()
    for f in failures:
        print("FAIL: " + f)
    if failures:
        return 1
    print("PASS")
    return 0


if __name__ == "__main__":
    sys.exit(main())
