#!/usr/bin/env python3
"""Readiness and watchdog of one real wsr service, as systemd sees them.

Runs wsr-<service> with NOTIFY_SOCKET pointing at a unix datagram socket this test binds (what
systemd does for Type=notify) and WATCHDOG_USEC set (what WatchdogSec= does), then asserts:
  READY=1 (with MAINPID = the child's pid) within the start timeout,
  WATCHDOG=1 repeatedly, never further apart than WATCHDOG_USEC (systemd would kill it),
  STOPPING=1 and exit code 0 within the units' TimeoutStopSec of SIGTERM.
The bounds are what systemd enforces, not performance figures: a loaded 2-core machine can delay the
loop by a good part of a second (seen: 0.6 s at load 44), which must not fail a test of the protocol.
A second run without WATCHDOG_USEC must send no WATCHDOG=1 (the pings follow the setting).
Usage: sd_notify_test.py SERVICE_BINARY CONFIG_YAML   (exit 77 = skipped)
"""
import os
import re
import signal
import socket
import subprocess
import sys
import tempfile
import time

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
import test_domain  # noqa: E402

WATCHDOG_USEC = 2_000_000        # systemd sends WatchdogSec in µs (the units: 10 s); pings every 1 s
RUN_S = 6.0                      # observed this long: ~6 pings expected
READY_TIMEOUT_S = 15.0           # csi-capture may wait for readers first (set to 0 in the config)
STOP_LIMIT_S = 5.0               # the units' TimeoutStopSec: past it systemd kills the service


def fail(msg):
    print("FAIL: " + msg, flush=True)
    sys.exit(1)


def adapt_config(src, dst):
    """The robot's config with the producers made self-contained: no waiting for readers (nobody
    subscribes here) and a static pose source (no trajectory file needed)."""
    text = open(src).read()
    text = re.sub(r"wait_for_readers: \d+", "wait_for_readers: 0", text)
    text = text.replace("source: trajectory_file", "source: static")
    open(dst, "w").write(text)


def run_once(binary, config, domain, with_watchdog, workdir):
    sock_path = os.path.join(workdir, "notify.sock")
    if os.path.exists(sock_path):
        os.unlink(sock_path)
    sock = socket.socket(socket.AF_UNIX, socket.SOCK_DGRAM)
    sock.bind(sock_path)
    env = dict(os.environ)
    env["NOTIFY_SOCKET"] = sock_path
    env.pop("WATCHDOG_PID", None)
    if with_watchdog:
        env["WATCHDOG_USEC"] = str(WATCHDOG_USEC)
    else:
        env.pop("WATCHDOG_USEC", None)
    log = open(os.path.join(workdir, "service.log"), "w")
    t0 = time.monotonic()
    proc = subprocess.Popen([binary, "--config", config, "--domain", str(domain)], env=env,
                            stdout=log, stderr=subprocess.STDOUT)
    messages = []  # (t_s since start, {key: value})

    def receive(until_s, stop_when=None):
        while time.monotonic() - t0 < until_s:
            sock.settimeout(max(0.01, until_s - (time.monotonic() - t0)))
            try:
                data = sock.recv(4096)
            except socket.timeout:
                break
            fields = dict(line.split("=", 1) for line in data.decode().splitlines() if "=" in line)
            messages.append((time.monotonic() - t0, fields))
            if stop_when and stop_when(fields):
                return True
        return False

    try:
        ready = receive(READY_TIMEOUT_S, lambda f: f.get("READY") == "1")
        if not ready:
            fail(f"no READY=1 within {READY_TIMEOUT_S} s (exit {proc.poll()}); log: {log.name}")
        t_ready = messages[-1][0]
        mainpid = messages[-1][1].get("MAINPID")
        if mainpid != str(proc.pid):
            fail(f"READY=1 carried MAINPID={mainpid}, the child is {proc.pid}")
        receive(t_ready + RUN_S)
        pings = [t for t, f in messages if f.get("WATCHDOG") == "1" and t >= t_ready]
        t_term = time.monotonic() - t0
        proc.send_signal(signal.SIGTERM)
        stopping = receive(t_term + STOP_LIMIT_S, lambda f: f.get("STOPPING") == "1")
        t_stopping = messages[-1][0] - t_term if stopping else None
        try:
            rc = proc.wait(timeout=max(0.05, STOP_LIMIT_S - (time.monotonic() - t0 - t_term)))
        except subprocess.TimeoutExpired:
            rc = None
        t_exit = time.monotonic() - t0 - t_term
        return dict(t_ready=t_ready, pings=pings, stopping=stopping, t_stopping=t_stopping, rc=rc, t_exit=t_exit)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
        sock.close()
        log.close()


def main():
    if len(sys.argv) != 3:
        print(__doc__)
        return 2
    binary, config = sys.argv[1], sys.argv[2]
    if not os.access(binary, os.X_OK):
        fail(f"{binary} is not built")
    if not os.path.exists(config):
        print(f"SKIP: {config} is absent")
        return 77
    name = os.path.basename(binary)
    text = open(config).read()
    if name in ("wsr-csi-capture",):
        m = re.search(r"^\s*file: (.*\.dat)\s*$", text, re.M)
        path = os.path.join(os.path.dirname(config), m.group(1)) if m else ""
        if not m or not os.path.exists(path):
            print(f"SKIP: {name} replays {path or 'a .dat file'}, which is absent (the dataset is not here)")
            return 77
    domain = test_domain.claim_test_domain()
    with tempfile.TemporaryDirectory(prefix="wsr-sdnotify-") as workdir:
        cfg = os.path.join(workdir, "robot.yaml")
        adapt_config(config, cfg)
        # Relative paths in the config resolve against its directory: keep them valid.
        text2 = open(cfg).read()
        text2 = re.sub(r"^(\s*file: )(?!/)(.*)$", lambda m: m.group(1) + os.path.join(os.path.dirname(os.path.abspath(config)), m.group(2)),
                       text2, flags=re.M)
        open(cfg, "w").write(text2)

        r = run_once(binary, cfg, domain, True, workdir)
        pings = r["pings"]
        gaps = [b - a for a, b in zip(pings, pings[1:])]
        print(f"{name}: READY=1 after {r['t_ready']*1000:.0f} ms; {len(pings)} WATCHDOG=1 in {RUN_S:.0f} s "
              f"(WATCHDOG_USEC={WATCHDOG_USEC}); largest gap {max(gaps)*1000 if gaps else float('nan'):.0f} ms; "
              f"STOPPING=1 {r['t_stopping']*1000 if r['stopping'] else float('nan'):.0f} ms after SIGTERM; "
              f"exit {r['rc']} after {r['t_exit']*1000:.0f} ms", flush=True)
        # sd_watchdog_enabled() + Tick(): a ping every WATCHDOG_USEC/2 → 6 s / 1 s ≈ 6; ask for 4.
        if len(pings) < 4:
            fail(f"only {len(pings)} WATCHDOG=1 messages in {RUN_S:.0f} s")
        if gaps and max(gaps) > WATCHDOG_USEC / 1e6:
            fail(f"watchdog gap {max(gaps):.3f} s exceeds WATCHDOG_USEC: systemd would have killed the service")
        if not r["stopping"]:
            fail(f"no STOPPING=1 within {STOP_LIMIT_S} s of SIGTERM")
        if r["rc"] != 0:
            fail(f"exit code {r['rc']} (None = still running) within {STOP_LIMIT_S} s of SIGTERM")

        r2 = run_once(binary, cfg, domain, False, workdir)
        if r2["pings"]:
            fail(f"{len(r2['pings'])} WATCHDOG=1 sent without WATCHDOG_USEC")
        print(f"{name}: without WATCHDOG_USEC: READY=1 after {r2['t_ready']*1000:.0f} ms, no WATCHDOG=1 (as expected)")
    print("PASS")
    return 0


if __name__ == "__main__":
    sys.exit(main())
