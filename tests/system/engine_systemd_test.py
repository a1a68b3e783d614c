#!/usr/bin/env python3
"""The shipped systemd units under a real systemd (PID 1 in a container of the wsr-systemd image:
deploy/compose/build-image.sh; docs/deploy.md, section 1).

One robot, rx, on loopback only (--network none; DDS profile loopback.xml), its CSI and poses from the
simulator (`source: simulated`), the units exactly as `cmake --install` wrote them. Asserts:
  - systemd boots and creates the `wsr` user (systemd-sysusers, from lib/sysusers.d/wsr.conf);
  - `systemctl start wsr.target`: each service reaches active (running) only after READY=1
    (Type=notify: ActiveEnter after ExecMainStart), wsr.target after all five; the five are its
    dependencies (list-dependencies);
  - a stalled loop (SIGSTOP) is killed by the watchdog (WatchdogSec=10s) and restarted
    (NRestarts + 1, a new MainPID, active again), and the journal says "Watchdog timeout";
  - the journal has our lines with their severities: info lines at PRIORITY 6, and a config error
    (a robot whose config is missing) at PRIORITY 3 that `journalctl -p err` shows without the info
    lines; exit code 2 is not restarted (RestartPreventExitStatus=2, NRestarts stays 0);
  - the sandbox of issue 11 is applied (docs/deploy.md, "Hardening"): seen from the host, each service
    runs under seccomp (Seccomp 2, NoNewPrivs 1) with the filter `systemctl show` reports (no setuid,
    mount, setrlimit, bpf; sched_setscheduler only for csi-capture), its /proc is mounted
    hidepid=invisible,subset=pid and, listed as uid wsr, shows only the wsr services' pids and the self
    links, its uid_map holds only root and wsr (PrivateUsers; csi-capture keeps the host's), RLIMIT_RTPRIO
    is 20 for csi-capture and 0 for the others; IPAddressDeny/Allow are set and one drop-in in
    wsr-.service.d/ widens all five (enforcement is checked where systemd can do cgroup BPF);
  - `systemctl stop wsr.target` stops wsr.target first, then the five services, all inactive;
  - the robots' profile robot.xml (shared memory) works in the sandbox: a listener running as wsr hears
    the five; RemoveIPC keeps wsr's shared memory over one service's restart and removes it once
    wsr.target is stopped;
  - realtime under the units' own sandbox (an ExecStartPre): csi-capture may take SCHED_FIFO 20 but not
    21 (LimitRTPRIO=20, no CAP_SYS_NICE; where PID 1 cannot raise RLIMIT_RTPRIO, as here, 20 is checked
    with CAP_SYS_NICE granted instead), aoa-engine not even 1 although granted CAP_SYS_NICE (EPERM from
    RestrictRealtime/its filter).
Prints the figures (boot, READY per service, each service's sandbox, watchdog kill -> restarted, stop).
Container flags: see CONTAINER_FLAGS (cgroup v1 hosts need the cgroup tree and mount namespaces for
the units' sandboxing). Usage: engine_systemd_test.py --source-dir SRC --build-dir BUILD  (77 = skip)"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import engine_docker  # noqa: E402

NAME = "wsr-systemd-test"
SERVICES = ("csi-capture", "pose-provider", "pairing-service", "aoa-engine", "localizer")
# The fewest flags that work on this cgroup v1 (hybrid) host, found by trying: systemd as PID 1 needs
# the cgroup tree writable (docker mounts it read-only; the host cgroup namespace, docker's default on
# v1, keeps systemd inside the container's own /docker/<id> subtree) and /run, /run/lock as tmpfs.
# CAP_SYS_ADMIN: without it systemd cannot set up the units' mount namespaces and *silently* runs them
# unsandboxed ("assuming containerized execution": /tmp shared, /usr writable); the test checks that
# the sandbox is really there. --privileged is neither needed nor possible here (runc cannot apply the
# full capability set inside this machine's own sandbox).
# CAP_SYS_PTRACE: with PrivateUsers=yes and ProtectProc=invisible, systemd 252 writes the new uid_map of a
# process that already runs as wsr behind the hidepid /proc; without the capability it cannot see it and
# the unit fails "Failed to set up user namespacing: No such file or directory" (217/USER). PID 1 on a
# real host has it.
CONTAINER_FLAGS = ["--tmpfs", "/run", "--tmpfs", "/run/lock", "-v", "/sys/fs/cgroup:/sys/fs/cgroup:rw",
                   "--cap-add", "SYS_ADMIN", "--cap-add", "SYS_PTRACE"]
# On a kernel with RT group scheduling (CONFIG_RT_GROUP_SCHED, this machine's) a cgroup without real-time
# budget refuses SCHED_FIFO to everyone; docker gives containers none unless asked. 50 ms a second, for the
# realtime check below only (the daemon's --cpu-rt-runtime is the budget of docker's parent cgroup).
RT_RUNTIME_US = 50000
if os.path.exists("/sys/fs/cgroup/cpu/cpu.rt_runtime_us"):
    CONTAINER_FLAGS += [f"--cpu-rt-runtime={RT_RUNTIME_US}"]
# CAP_SYS_NICE in the container's bounding set: only the realtime check's drop-in grants it to a unit.
CONTAINER_FLAGS += ["--cap-add", "SYS_NICE"]
# robot.xml gives every participant an 8 MB shared-memory segment in /dev/shm; docker's 64 MB /dev/shm
# is full after a few of them plus one restart, and the next process to touch its segment dies of SIGBUS.
CONTAINER_FLAGS += ["--shm-size", "512m"]

ROBOT_ENV = """WSR_ROBOT=rx
WSR_CONFIG_DIR=/etc/wsr/robots
WSR_DDS_DOMAIN=7
WSR_DDS_PROFILES_FILE=/usr/share/wsr/dds/loopback.xml
WSR_LOG_LEVEL=info
"""
RX_CONFIG = """# rx alone on loopback, CSI and poses from the simulator (engine_systemd_test.py)
robot:
  name: rx
  mac: "00:21:6A:53:89:D2"
  neighbours:
    - {name: tx2, mac: "00:21:6A:3F:17:5A", position_m: [-2.42, 2.65, 0.72]}
    - {name: tx3, mac: "00:21:6A:30:D2:3C", position_m: [2.53, -2.65, 0.85]}
    - {name: tx4, mac: "00:21:6A:B2:6E:FA", position_m: [-3.73, -1.49, 0.35]}
csi_capture:
  source: simulated
  wait_for_readers: 1
  wait_for_readers_timeout_s: 5
  simulated: {scenario_file: /etc/wsr/scenarios/default.yaml, robot: rx, speed_factor: 1.0}
pose_provider:
  source: simulated
  simulated: {scenario_file: /etc/wsr/scenarios/default.yaml, robot: rx, sensor: t265}
pairing_service:
  idle_close_s: 1
aoa_engine:
  auto_publish: true
localizer:
  neighbour_positions: config
"""


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--source-dir", required=True)
    ap.add_argument("--build-dir", required=True)
    args = ap.parse_args()
    engine_docker.skip_unless_engine_possible()
    src = os.path.abspath(args.source_dir)
    build = os.path.abspath(args.build_dir)
    failures = []
    rt = [f"--cpu-rt-runtime={RT_RUNTIME_US}"] if f"--cpu-rt-runtime={RT_RUNTIME_US}" in CONTAINER_FLAGS else []
    engine = engine_docker.PrivateDocker(build, rt)
    # dockerd sets the budget of docker's parent cpu cgroup for the container; put it back afterwards.
    parent_rt = "/sys/fs/cgroup/cpu/docker/cpu.rt_runtime_us"
    parent_rt_before = open(parent_rt).read().strip() if rt and os.path.exists(parent_rt) else None

    def sh(cmd, check=True, timeout=120):
        return engine.docker("exec", NAME, "sh", "-c", cmd, check=check, timeout=timeout)

    def show(unit, *props):
        out = sh(f"systemctl show {unit} " + " ".join("-p " + p for p in props)).stdout
        return dict(line.split("=", 1) for line in out.splitlines() if "=" in line)

    def wait_for(pred, timeout_s, step_s=0.1):
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            v = pred()
            if v:
                return v
            time.sleep(step_s)
        return None

    def journal(*jargs):
        return sh("journalctl --no-pager -o json " + " ".join(jargs), check=False).stdout.splitlines()

    try:
        engine.start()
        print(f"images built in {engine_docker.build_images(engine, src, build):.1f} s", flush=True)
        engine.docker("rm", "-f", NAME, check=False)
        engine.docker("create", "--name", NAME, "--network", "none", *CONTAINER_FLAGS, "wsr-systemd:latest")
        with tempfile.TemporaryDirectory() as tmp:
            for name, text in (("robot.env", ROBOT_ENV), ("rx.yaml", RX_CONFIG)):
                open(os.path.join(tmp, name), "w").write(text)
            engine.docker("cp", os.path.join(tmp, "robot.env"), f"{NAME}:/etc/wsr/robot.env")
            engine.docker("cp", os.path.join(tmp, "rx.yaml"), f"{NAME}:/etc/wsr/robots/rx.yaml")
        t_boot = time.monotonic()
        engine.docker("start", NAME)
        state = wait_for(lambda: sh("systemctl is-system-running", check=False).stdout.strip() in
                         ("running", "degraded") and sh("systemctl is-system-running", check=False).stdout.strip(), 120, 0.5)
        print(f"systemd booted to '{state}' in {time.monotonic() - t_boot:.1f} s "
              f"(flags: {' '.join(CONTAINER_FLAGS)})", flush=True)
        if state != "running":
            failures.append("system state " + repr(state) + ": " +
                            sh("systemctl --failed --no-legend --plain", check=False).stdout.strip())
        if sh("id wsr", check=False).returncode != 0:
            failures.append("systemd-sysusers did not create the user wsr")

        deps = sh("systemctl list-dependencies --plain --no-legend wsr.target").stdout
        for s in SERVICES:
            if f"wsr-{s}.service" not in deps:
                failures.append(f"wsr.target does not depend on wsr-{s}.service: {deps}")

        # Start: READY per service (ExecMainStart -> ActiveEnter), then the target.
        t_start = time.monotonic()
        started = sh("systemctl start wsr.target", check=False, timeout=120)
        print(f"systemctl start wsr.target: rc {started.returncode} in {time.monotonic() - t_start:.1f} s", flush=True)
        props = ("ActiveState", "SubState", "Type", "ExecMainStartTimestampMonotonic", "ActiveEnterTimestampMonotonic",
                 "StatusText", "MainPID", "NRestarts", "WatchdogUSec")
        target = show("wsr.target", "ActiveState", "ActiveEnterTimestampMonotonic")
        for s in SERVICES:
            p = show(f"wsr-{s}.service", *props)
            ready_s = (int(p["ActiveEnterTimestampMonotonic"]) - int(p["ExecMainStartTimestampMonotonic"])) / 1e6
            print(f"wsr-{s}: {p['ActiveState']} ({p['SubState']}) READY after {ready_s:.2f} s, "
                  f"watchdog {p['WatchdogUSec']}, status '{p['StatusText']}'", flush=True)
            if p["ActiveState"] != "active" or p["SubState"] != "running" or p["Type"] != "notify":
                failures.append(f"wsr-{s} is {p['ActiveState']}/{p['SubState']} (Type {p['Type']})")
            if int(target["ActiveEnterTimestampMonotonic"]) < int(p["ActiveEnterTimestampMonotonic"]):
                failures.append(f"wsr.target became active before wsr-{s} was READY")
        if target["ActiveState"] != "active":
            failures.append(f"wsr.target is {target['ActiveState']}")

        # The services talk: `wsr status` (outside the sandbox) hears all five heartbeats, and no service
        # lost its interfaces to the sandbox (getifaddrs needs AF_NETLINK).
        status = sh("wsr status --listen 3 --json --domain 7 --profiles /usr/share/wsr/dds/loopback.xml", check=False)
        try:
            heard = {(e.get("robot"), e.get("service")): e.get("state") for e in json.loads(status.stdout)}
        except ValueError:
            heard = {}
        print("wsr status: " + ", ".join(f"{r}/{s} {st}" for (r, s), st in sorted(heard.items())), flush=True)
        for s in SERVICES:
            # FINISHED: the simulated sources are done after 10 s (on a loaded machine status comes later)
            if heard.get(("rx", s)) not in ("RUNNING", "FINISHED"):
                failures.append(f"wsr status does not hear rx's {s} (RUNNING or FINISHED): {heard.get(('rx', s))}")
        noif = [json.loads(line).get("MESSAGE") for line in journal("-g", "'getifaddrs|filtered out'")]
        if noif:
            failures.append(f"services lost their interfaces in the sandbox: {noif[:3]}")

        # The sandbox is real: each service in a mount namespace of its own, /usr read-only in it.
        # Seen from the host (root in the container may not look into another user's process): the
        # unit's processes from its cgroup (v1 name=systemd hierarchy under the container's own).
        info = json.loads(engine.docker("inspect", NAME).stdout)[0]
        cid, init_pid = info["Id"], info["State"]["Pid"]
        cg = f"/sys/fs/cgroup/systemd/docker/{info['Id']}/system.slice"
        init_ns = os.readlink(f"/proc/{info['State']['Pid']}/ns/mnt")
        for s in SERVICES:
            try:
                pid = open(f"{cg}/wsr-{s}.service/cgroup.procs").read().split()[0]
                own_ns = os.readlink(f"/proc/{pid}/ns/mnt")
                usr = [ln.split()[5] for ln in open(f"/proc/{pid}/mountinfo") if ln.split()[4] in ("/", "/usr")]
            except (OSError, IndexError) as e:
                failures.append(f"wsr-{s}: cannot inspect its process from the host: {e}")
                continue
            if own_ns == init_ns or not usr or not usr[-1].startswith("ro"):
                failures.append(f"wsr-{s} is not sandboxed: mount ns {own_ns} (systemd's {init_ns}), /usr {usr}")
        print("sandbox: every service in its own mount namespace, / and /usr read-only (ProtectSystem=strict)",
              flush=True)

        # Issue 11's lines are really applied, seen from the host and from inside each service's /proc:
        # a seccomp filter (Seccomp 2) whose set systemd reports, /proc mounted hidepid=invisible and
        # subset=pid, a user namespace holding only root and wsr (not csi-capture: its capabilities
        # must count in the host's namespaces), RLIMIT_RTPRIO 20 for csi-capture only.
        uid, gid = sh("id -u wsr").stdout.strip(), sh("id -g wsr").stdout.strip()
        main_pids = {s: show(f"wsr-{s}.service", "MainPID")["MainPID"] for s in SERVICES}
        # systemd can lower RLIMIT_RTPRIO but raises it only with CAP_SYS_RESOURCE, which this machine's
        # sandbox (and so the container) lacks: LimitRTPRIO=20 becomes min(20, PID 1's hard limit).
        init_rtprio = [ln.split()[4] for ln in open(f"/proc/{init_pid}/limits")
                       if ln.startswith("Max realtime priority")][0]
        csi_rtprio = "20" if init_rtprio == "unlimited" or int(init_rtprio) >= 20 else init_rtprio
        if csi_rtprio != "20":
            print(f"NOTE: PID 1 of the container has RLIMIT_RTPRIO {init_rtprio} (no CAP_SYS_RESOURCE here): "
                  f"csi-capture's LimitRTPRIO=20 is applied as {csi_rtprio}", flush=True)
        for s in SERVICES:
            p = show(f"wsr-{s}.service", "SystemCallFilter", "SystemCallErrorNumber", "ProtectProc", "ProcSubset",
                     "PrivateUsers", "RestrictRealtime", "LimitRTPRIO", "IPAddressDeny", "IPAddressAllow")
            allowed = set(p["SystemCallFilter"].split())
            csi = s == "csi-capture"
            if not {"read", "sendmsg", "recvmsg"} <= allowed or allowed & {"setuid", "mount", "setrlimit", "bpf"}:
                failures.append(f"wsr-{s}: SystemCallFilter is not @system-service minus @privileged @resources: "
                                f"{sorted(allowed)[:8]}... ({len(allowed)} calls)")
            if ("sched_setscheduler" in allowed) != csi:
                failures.append(f"wsr-{s}: sched_setscheduler {'not ' if csi else ''}in the filter")
            expect = {"ProtectProc": "invisible", "ProcSubset": "pid", "PrivateUsers": "no" if csi else "yes",
                      "RestrictRealtime": "no" if csi else "yes", "LimitRTPRIO": "20" if csi else "0"}
            for k, v in expect.items():
                if p[k] != v:
                    failures.append(f"wsr-{s}: {k}={p[k]}, expected {v}")
            if "0.0.0.0/0" not in p["IPAddressDeny"] or "127.0.0.0/8" not in p["IPAddressAllow"]:
                failures.append(f"wsr-{s}: IPAddressDeny={p['IPAddressDeny']} IPAddressAllow={p['IPAddressAllow']}")
            try:
                pid = open(f"{cg}/wsr-{s}.service/cgroup.procs").read().split()[0]
                status = dict(ln.split(":", 1) for ln in open(f"/proc/{pid}/status") if ":" in ln)
                procfs = [ln.split(" - ")[1].split() for ln in open(f"/proc/{pid}/mountinfo")
                          if ln.split()[4] == "/proc" and " - proc " in ln]
                uid_map = open(f"/proc/{pid}/uid_map").read().split("\n")
                rtprio = [ln.split()[3] for ln in open(f"/proc/{pid}/limits") if ln.startswith("Max realtime priority")]
                # The service's own view of /proc: `ls` with its credentials, in its mount namespace and,
                # for PrivateUsers, its user namespace (from the host, root may enter both); csi-capture's
                # view needs its two capabilities too (a process whose capabilities are not a subset of
                # the viewer's is hidden by hidepid, like one in another user namespace).
                view = (["nsenter", "-t", pid, "-m", "--", "setpriv", f"--reuid={uid}", f"--regid={gid}",
                         "--clear-groups", "--inh-caps=+net_admin,+net_raw", "--ambient-caps=+net_admin,+net_raw"]
                        if csi else ["nsenter", "-t", pid, "-U", "-m", "-S", uid, "-G", gid, "--"])
                seen = subprocess.run(view + ["ls", "-A", "/proc"], capture_output=True, text=True, timeout=30)
            except (OSError, IndexError, ValueError) as e:
                failures.append(f"wsr-{s}: cannot inspect its process from the host: {e}")
                continue
            if status.get("Seccomp", "").strip() != "2" or status.get("NoNewPrivs", "").strip() != "1":
                failures.append(f"wsr-{s}: Seccomp {status.get('Seccomp')!r} NoNewPrivs {status.get('NoNewPrivs')!r}")
            opts = procfs[-1][2].split(",") if procfs else []
            if "hidepid=invisible" not in opts or "subset=pid" not in opts:
                failures.append(f"wsr-{s}: /proc mounted {opts}, not hidepid=invisible,subset=pid")
            entries = set(seen.stdout.split())
            # ProcSubset=pid: nothing but pid directories and the self links. ProtectProc=invisible: only the
            # processes the service could ptrace-read, i.e. its own: the other four run as wsr too, but each
            # in its own user namespace (csi-capture: with capabilities the others lack), and systemd,
            # journald and root's processes belong to another user.
            if seen.returncode != 0 or entries != {main_pids[s], "self", "thread-self"}:
                failures.append(f"wsr-{s}: its /proc shows {sorted(entries)} (rc {seen.returncode} "
                                f"{seen.stderr.strip()}), expected only its own pid {main_pids[s]}, self, thread-self")
            full_map = any(ln.split()[2:] == ["4294967295"] for ln in uid_map if ln.strip())
            if full_map != csi or (not csi and len([ln for ln in uid_map if ln.strip()]) > 2):
                failures.append(f"wsr-{s}: uid_map {uid_map} (PrivateUsers={'no' if csi else 'yes'} expected)")
            if rtprio != [csi_rtprio if csi else "0"]:
                failures.append(f"wsr-{s}: RLIMIT_RTPRIO {rtprio}")
            print(f"wsr-{s}: Seccomp 2 ({len(allowed)} calls allowed), /proc {','.join(o for o in opts if '=' in o)} "
                  f"shows {sorted(entries)}, uid_map {' | '.join(ln.strip() for ln in uid_map if ln.strip())}, "
                  f"RLIMIT_RTPRIO {rtprio}", flush=True)

        # The IP allow-list: the units' own list, widened for all five by one drop-in in wsr-.service.d/
        # (docs/deploy.md). Enforced by cgroup BPF, which needs the unified cgroup hierarchy (v2):
        # where systemd says it cannot, the test says so; where it can, a pose-provider without an
        # allow-list must fall silent while the others are still heard.
        sh("mkdir -p /run/systemd/system/wsr-.service.d && printf '[Service]\\nIPAddressAllow=multicast\\n' "
           "> /run/systemd/system/wsr-.service.d/50-site.conf && systemctl daemon-reload")
        for s in SERVICES:
            allow = show(f"wsr-{s}.service", "IPAddressAllow")["IPAddressAllow"]
            if "224.0.0.0/4" not in allow or "127.0.0.0/8" not in allow:
                failures.append(f"wsr-{s}: the wsr-.service.d drop-in did not widen IPAddressAllow: {allow}")
        sh("rm -r /run/systemd/system/wsr-.service.d && systemctl daemon-reload")
        no_bpf = [json.loads(line).get("MESSAGE") for line in journal("_PID=1", "-g", "'firewall'")]
        if no_bpf:
            print(f"IP allow-list: NOT enforced on this host, systemd says: {no_bpf[0]}", flush=True)
        else:
            sh("mkdir -p /run/systemd/system/wsr-pose-provider.service.d && printf '[Service]\\nIPAddressAllow=\\n' "
               "> /run/systemd/system/wsr-pose-provider.service.d/deny.conf && systemctl daemon-reload && "
               "systemctl restart wsr-pose-provider", check=False)
            status = sh("wsr status --listen 3 --json --domain 7 --profiles /usr/share/wsr/dds/loopback.xml",
                        check=False)
            try:
                heard = {e.get("service") for e in json.loads(status.stdout) if e.get("robot") == "rx"}
            except ValueError:
                heard = set()
            if "pose-provider" in heard or not {"csi-capture", "aoa-engine"} <= heard:
                failures.append(f"IPAddressDeny=any without an allow-list: wsr status hears {sorted(heard)}")
            print(f"IP allow-list enforced: pose-provider with IPAddressAllow= emptied is not heard; "
                  f"heard {sorted(heard)}", flush=True)
            sh("rm -r /run/systemd/system/wsr-pose-provider.service.d && systemctl daemon-reload && "
               "systemctl restart wsr-pose-provider")

        # Watchdog: stall the localizer's loop (SIGSTOP the whole process).
        unit = "wsr-localizer.service"
        before = show(unit, "MainPID", "NRestarts")
        t_stall = time.monotonic()
        sh(f"kill -STOP {before['MainPID']}")
        restarted = wait_for(lambda: (lambda p: p if p["NRestarts"] != before["NRestarts"] and p["ActiveState"] ==
                                      "active" and p["MainPID"] not in ("0", before["MainPID"]) else None)(
            show(unit, "MainPID", "NRestarts", "ActiveState")), 60, 0.2)
        if restarted is None:
            failures.append(f"{unit} was not restarted within 60 s of SIGSTOP: {show(unit, *props)}")
        else:
            print(f"{unit}: SIGSTOP at t=0, watchdog kill and restart, active again with MainPID "
                  f"{restarted['MainPID']} (was {before['MainPID']}) after {time.monotonic() - t_stall:.1f} s, "
                  f"NRestarts {before['NRestarts']} -> {restarted['NRestarts']}", flush=True)
        wd = [json.loads(line) for line in journal("-u", unit)]
        wd_lines = [e for e in wd if "atchdog" in str(e.get("MESSAGE", ""))]
        for e in wd_lines:
            print(f"  journal: {e.get('MESSAGE')} (PRIORITY {e.get('PRIORITY')})", flush=True)
        if not wd_lines:
            failures.append(f"no watchdog message in the journal of {unit}")

        # Severities: our info lines, and a config error (exit 2, not restarted).
        info = [json.loads(line) for line in journal("-t", "wsr-aoa-engine")]
        prios = sorted({e.get("PRIORITY") for e in info})
        print(f"journal of wsr-aoa-engine: {len(info)} lines, priorities {prios}; e.g. "
              f"'{info[0].get('MESSAGE') if info else ''}'", flush=True)
        if not any(e.get("PRIORITY") == "6" for e in info):
            failures.append("no info (PRIORITY 6) line of wsr-aoa-engine in the journal")
        # (a drop-in pointing ExecStart at a missing config: Environment= cannot, EnvironmentFile wins)
        sh("mkdir -p /run/systemd/system/wsr-aoa-engine.service.d && printf '[Service]\\nExecStart=\\n"
           "ExecStart=/usr/bin/wsr-aoa-engine --config /etc/wsr/robots/nobody.yaml\\n'"
           " > /run/systemd/system/wsr-aoa-engine.service.d/broken.conf && systemctl daemon-reload")
        sh("systemctl restart wsr-aoa-engine", check=False)
        failed = wait_for(lambda: (lambda p: p if p["ActiveState"] == "failed" else None)(
            show("wsr-aoa-engine", "ActiveState", "ExecMainStatus", "NRestarts")), 30, 0.2)
        errs = [json.loads(line) for line in journal("-t", "wsr-aoa-engine", "-p", "err")]
        for e in errs:
            print(f"  journalctl -p err: {e.get('MESSAGE')} (PRIORITY {e.get('PRIORITY')})", flush=True)
        time.sleep(3)  # RestartSec=2s: a restart would have happened by now
        after = show("wsr-aoa-engine", "ActiveState", "ExecMainStatus", "NRestarts")
        if not failed or after["ExecMainStatus"] != "2" or after["NRestarts"] != "0":
            failures.append(f"config error: wsr-aoa-engine {after} (expected failed, status 2, not restarted)")
        if not any(e.get("PRIORITY") == "3" and "config error" in str(e.get("MESSAGE")) for e in errs):
            failures.append("no config error at PRIORITY 3 in journalctl -p err")
        if any(e.get("PRIORITY") not in ("0", "1", "2", "3") for e in errs):
            failures.append("journalctl -p err shows lines below err")
        print(f"config error: wsr-aoa-engine {after['ActiveState']}, exit {after['ExecMainStatus']}, "
              f"NRestarts {after['NRestarts']} (exit 2 is not restarted)", flush=True)
        sh("rm -r /run/systemd/system/wsr-aoa-engine.service.d && systemctl daemon-reload && "
           "systemctl reset-failed wsr-aoa-engine && systemctl start wsr-aoa-engine")

        # Stop: the target first, then the services (the reverse of the start order). The target is
        # stopped once in this test: everything from its "Stopped target" line on is this stop.
        t_stop = time.monotonic()
        sh("systemctl stop wsr.target", timeout=60)
        stop_s = time.monotonic() - t_stop

        def stop_lines(complete=True):
            msgs = [json.loads(line).get("MESSAGE", "") for line in journal("_PID=1")]
            starts = [i for i, m in enumerate(msgs) if m.startswith("Stopped target wsr.target")]
            lines = [m for m in msgs[starts[-1]:] if m.startswith("Stopped") or m.startswith("Stopping")] if starts else []
            return lines if not complete or sum(m.startswith("Stopped wsr-") for m in lines) >= len(SERVICES) else None

        order = wait_for(stop_lines, 15, 0.3) or stop_lines(complete=False)
        print("stop order (journal of PID 1):\n  " + "\n  ".join(order), flush=True)
        t_idx = next((i for i, m in enumerate(order) if "wsr.target" in m), None)
        for s in SERVICES:
            p = show(f"wsr-{s}.service", "ActiveState")
            if p["ActiveState"] != "inactive":
                failures.append(f"wsr-{s} is {p['ActiveState']} after stopping wsr.target")
            idx = next((i for i, m in enumerate(order) if f"wsr-{s}.service" in m and m.startswith("Stopped")), None)
            if t_idx is None or idx is None or idx < t_idx:
                failures.append(f"stop order: wsr-{s} stopped before wsr.target or not at all")
        print(f"systemctl stop wsr.target: {stop_s:.1f} s, all five inactive", flush=True)

        # Realtime, through the units' own sandbox (an ExecStartPre runs under the same user, filter and
        # limits as the service): csi-capture may not take SCHED_FIFO 21 (above LimitRTPRIO=20, no
        # CAP_SYS_NICE) and may take 20, through RLIMIT_RTPRIO where PID 1 can grant it; where it cannot
        # (see the NOTE above), a drop-in granting CAP_SYS_NICE instead still shows that the unit's filter
        # and RestrictRealtime=no let sched_setscheduler through. aoa-engine may not take even 1
        # (RestrictRealtime=yes, no sched_setscheduler in its filter).
        rt_budget = f"/sys/fs/cgroup/cpu/docker/{cid}/cpu.rt_runtime_us"
        budget = open(rt_budget).read().strip() if os.path.exists(rt_budget) else "unlimited"
        grant = "" if csi_rtprio == "20" else "AmbientCapabilities=CAP_SYS_NICE\\nCapabilityBoundingSet=CAP_SYS_NICE\\n"
        if grant:
            print(f"NOTE: RLIMIT_RTPRIO {csi_rtprio}: SCHED_FIFO 20 for csi-capture is checked with CAP_SYS_NICE "
                  f"granted by the drop-in (container rt budget {budget} us/s)", flush=True)
        csi_pre = (f"{grant}ExecStartPre=/usr/bin/chrt -f 20 /bin/true\\n" +
                   ("" if grant else "ExecStartPre=/bin/sh -c \"! /usr/bin/chrt -f 21 /bin/true\"\\n"))
        # aoa-engine gets CAP_SYS_NICE too, outside a user namespace (where it would not count): its
        # refusal must come from the seccomp side of the sandbox, not from the rlimit.
        nice = "AmbientCapabilities=CAP_SYS_NICE\\nCapabilityBoundingSet=CAP_SYS_NICE\\nPrivateUsers=no\\n"
        for s, pre in (("csi-capture", csi_pre), ("aoa-engine", f"{nice}ExecStartPre=/usr/bin/chrt -f 1 /bin/true\\n")):
            d = f"/run/systemd/system/wsr-{s}.service.d"
            sh(f"mkdir -p {d} && printf '[Service]\\nRestart=no\\n{pre}' > {d}/rt.conf && systemctl daemon-reload")
            rc = sh(f"systemctl start wsr-{s}", check=False, timeout=60).returncode
            p = show(f"wsr-{s}.service", "ActiveState", "Result")
            said = [json.loads(line).get("MESSAGE") for line in journal("-u", f"wsr-{s}", "-g", "'chrt'")]
            print(f"wsr-{s} with drop-in '{pre.replace(chr(92) + 'n', '; ')}': start rc {rc}, {p['ActiveState']} "
                  f"({p['Result']}); chrt said {said[-1:]}", flush=True)
            if s == "csi-capture" and (rc != 0 or p["ActiveState"] != "active" or
                                       (not grant and not any("not permitted" in str(m) for m in said))):
                failures.append(f"wsr-csi-capture: SCHED_FIFO 20 refused (or 21 allowed): rc {rc}, {p}, {said}")
            if s == "aoa-engine" and (rc == 0 or not any("not permitted" in str(m) for m in said)):
                failures.append(f"wsr-aoa-engine was not refused SCHED_FIFO (EPERM): rc {rc}, {p}, {said}")
            sh(f"systemctl stop wsr-{s}; rm -r {d} && systemctl daemon-reload && systemctl reset-failed", check=False)

        # The robots' own profile, robot.xml: shared memory between the services (/dev/shm, through
        # PrivateDevices, PrivateUsers and ProcSubset), UDP multicast discovery. A listener running as wsr
        # hears all five (as root it would not: Fast DDS makes its segments 0644, so the wsr services
        # cannot write into root's). RemoveIPC=yes: a shared-memory object of wsr survives the restart
        # of one service and is gone once the last wsr unit has stopped.
        sh("sed -i 's|dds/loopback.xml|dds/robot.xml|' /etc/wsr/robot.env && systemctl start wsr.target", timeout=120)
        as_wsr = "setpriv --reuid wsr --regid wsr --clear-groups "
        # robot.xml keeps Fast DDS's discovery defaults (one initial announcement, then every 3 s): a
        # listener may need more than one 3 s window to meet all five, so it listens up to 5 times.
        heard, listens = {}, 0
        while listens < 5 and any(heard.get(s) not in ("RUNNING", "FINISHED") for s in SERVICES):
            listens += 1
            status = sh(as_wsr + "wsr status --listen 3 --json --domain 7 --profiles /usr/share/wsr/dds/robot.xml",
                        check=False)
            try:
                heard.update({e.get("service"): e.get("state") for e in json.loads(status.stdout)
                              if e.get("robot") == "rx"})
            except ValueError:
                pass
        segments = sh("find /dev/shm -user wsr -name 'fastrtps_*' | wc -l").stdout.strip()
        print(f"robot.xml: wsr status (as wsr, {listens} x 3 s) hears {sorted(heard.items())}; {segments} Fast DDS "
              f"files of wsr in /dev/shm", flush=True)
        if any(heard.get(s) not in ("RUNNING", "FINISHED") for s in SERVICES) or segments == "0":
            failures.append(f"robot.xml (shared memory): heard {heard}, {segments} segments of wsr")
        sh(as_wsr + "touch /dev/shm/wsr-test-marker && systemctl restart wsr-localizer")
        kept = sh("test -e /dev/shm/wsr-test-marker", check=False).returncode == 0
        sh("systemctl stop wsr.target", timeout=60)
        left = wait_for(lambda: (lambda n: n if n == "0" else None)(
            sh("find /dev/shm -user wsr | wc -l").stdout.strip()), 10, 0.2)
        print(f"RemoveIPC: the marker {'survived' if kept else 'did NOT survive'} restarting wsr-localizer; after "
              f"stopping wsr.target {'no' if left else 'some'} files of wsr are left in /dev/shm", flush=True)
        if not kept or not left:
            failures.append(f"RemoveIPC: marker kept over one restart {kept}, /dev/shm of wsr empty after stop {left}: "
                            + sh("ls -la /dev/shm", check=False).stdout)
    except Exception as e:  # noqa: BLE001 - report and clean up
        failures.append(f"{type(e).__name__}: {e}")
        if getattr(e, "stderr", None):
            failures.append(str(e.stderr)[-2000:])
    finally:
        if engine.proc is not None and engine.proc.poll() is None:
            if failures:
                print(engine.docker("exec", NAME, "journalctl", "--no-pager", "-n", "60", check=False).stdout)
            engine.docker("rm", "-f", NAME, check=False)
        engine.stop()
        if parent_rt_before is not None:
            try:
                open(parent_rt, "w").write(parent_rt_before)
            except OSError as e:
                print(f"NOTE: could not restore {parent_rt} to {parent_rt_before}: {e}", flush=True)
    for f in failures:
        print("FAIL: " + f)
    if failures:
        return 1
    print("PASS")
    return 0


if __name__ == "__main__":
    sys.exit(main())
