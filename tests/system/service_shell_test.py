#!/usr/bin/env python3
"""The command-line and process conventions of one real wsr service (the shared service shell).

Asserts, against the binary:
  --help prints the usage to stdout and exits 0; --version prints "wsr-<service> VERSION" and exits 0;
  an unknown flag, a missing --config, a bad --domain (flag or $WSR_DDS_DOMAIN) or --log-level, a config
  error (given as --config=FILE), a missing and a malformed --profiles file all exit 2 and say why on
  stderr; Fast DDS's own complaint about the malformed file arrives through our logger (our line
  format, no ANSI colour codes, nothing on stdout).
When the robot's config can run here (csi-capture needs the dataset's .dat file), also: the service
starts from --config=FILE and from $WSR_CONFIG alone and stops with 0 on SIGTERM, logging text on
stderr; with $JOURNAL_STREAM naming its stderr (a systemd unit's journal stream) no text log line is
written there (the log goes to the journal).
Usage: service_shell_test.py SERVICE_BINARY CONFIG_YAML VERSION   (exit 77 = skipped)
"""
import os
import re
import signal
import subprocess
import sys
import tempfile
import time

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
import test_domain  # noqa: E402

# Our stderr line format: "2026-01-01 12:00:00.123 pose-provider[4242] info: message".
LOG_LINE = re.compile(r"^\d{4}-\d\d-\d\d \d\d:\d\d:\d\d\.\d{3} [a-z-]+\[\d+\] (trace|debug|info|warning|error|critical): ",
                      re.M)
failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what, flush=True)
    if not ok:
        failures.append(what)


def run(args, env=None, timeout=20):
    e = dict(os.environ)
    for k in ("WSR_CONFIG", "WSR_DDS_DOMAIN", "WSR_DDS_PROFILES_FILE", "WSR_LOG_LEVEL", "JOURNAL_STREAM"):
        e.pop(k, None)
    e.update(env or {})
    p = subprocess.run(args, env=e, stdout=subprocess.PIPE, stderr=subprocess.PIPE, timeout=timeout)
    return p.returncode, p.stdout.decode(errors="replace"), p.stderr.decode(errors="replace")


def runnable_config(config, workdir, name):
    """The robot's config made self-contained (as sd_notify_test.py does), or None when it needs data
    that is absent here."""
    text = open(config).read()
    base = os.path.dirname(os.path.abspath(config))
    text = re.sub(r"wait_for_readers: \d+", "wait_for_readers: 0", text)
    text = text.replace("source: trajectory_file", "source: static")
    text = re.sub(r"^(\s*(?:file|scenario_file): )(?!/)(.*)$", lambda m: m.group(1) + os.path.join(base, m.group(2)),
                  text, flags=re.M)
    if name == "wsr-csi-capture":
        m = re.search(r"^\s*file: (.*\.dat)\s*$", text, re.M)
        if not m or not os.path.exists(m.group(1)):
            return None
    path = os.path.join(workdir, "robot.yaml")
    open(path, "w").write(text)
    return path


def start_and_stop(args, env, stderr_path):
    e = dict(os.environ)
    for k in ("WSR_CONFIG", "WSR_DDS_DOMAIN", "WSR_DDS_PROFILES_FILE", "WSR_LOG_LEVEL", "JOURNAL_STREAM"):
        e.pop(k, None)
    e.update(env)
    with open(stderr_path, "w") as err:
        st = os.fstat(err.fileno())
        e = {k: (v.replace("@STDERR@", f"{st.st_dev}:{st.st_ino}") if isinstance(v, str) else v) for k, v in e.items()}
        proc = subprocess.Popen(args, env=e, stdout=subprocess.PIPE, stderr=err)
        time.sleep(2.0)
        running = proc.poll() is None
        proc.send_signal(signal.SIGTERM)
        try:
            out, _ = proc.communicate(timeout=5)
        except subprocess.TimeoutExpired:
            proc.kill()
            out, _ = proc.communicate()
    return running, proc.returncode, out.decode(errors="replace"), open(stderr_path).read()


def main():
    if len(sys.argv) != 4:
        print(__doc__)
        return 2
    binary, config, version = sys.argv[1:]
    if not os.access(binary, os.X_OK):
        print(f"FAIL: {binary} is not built")
        return 1
    if not os.path.exists(config):
        print(f"SKIP: {config} is absent")
        return 77
    name = os.path.basename(binary)
    domain = str(test_domain.claim_test_domain())
    with tempfile.TemporaryDirectory(prefix="wsr-shell-") as workdir:
        rc, out, err = run([binary, "--help"])
        check(rc == 0 and f"Usage: {name}" in out and "--config" in out and "--version" in out and err == "",
              f"--help: usage on stdout, exit 0 (rc {rc})")
        rc, out, err = run([binary, "--version"])
        check(rc == 0 and out == f"{name} {version}\n", f"--version prints '{name} {version}', exit 0 (rc {rc}, {out!r})")
        rc, out, err = run([binary, "--config", config, "--no-such-flag"])
        check(rc == 2 and "--no-such-flag" in err, f"an unknown flag exits 2 and is named (rc {rc})")
        rc, out, err = run([binary])
        check(rc == 2 and "--config is required" in err, f"no --config exits 2 (rc {rc})")
        rc, out, err = run([binary, "--config", config, "--domain", "300"])
        check(rc == 2 and "'300'" in err, f"--domain 300 exits 2 (rc {rc})")
        rc, out, err = run([binary, "--config", config], env={"WSR_DDS_DOMAIN": "abc"})
        check(rc == 2 and "'abc'" in err and "WSR_DDS_DOMAIN" in err, f"WSR_DDS_DOMAIN=abc exits 2 (rc {rc})")
        rc, out, err = run([binary, "--config", config, "--log-level", "loud"])
        check(rc == 2 and "loud" in err, f"--log-level loud exits 2 (rc {rc})")

        bad = os.path.join(workdir, "bad.yaml")
        open(bad, "w").write('robot:\n  name: rx\n  mac: "00:21:6A:53:89:D2"\ndds:\n  domain_id: 500\n')
        rc, out, err = run([binary, f"--config={bad}"])
        check(rc == 2 and bad in err and "dds.domain_id" in err,
              f"--config=FILE is read; a value out of range is a config error naming file and key, exit 2 (rc {rc})")

        missing = os.path.join(workdir, "missing.xml")
        rc, out, err = run([binary, "--config", config, "--domain", domain, "--profiles", missing])
        check(rc == 2 and missing in err, f"a missing --profiles file exits 2 and is named (rc {rc})")

        broken = os.path.join(workdir, "broken.xml")
        open(broken, "w").write('<?xml version="1.0"?>\n<dds><profiles><participant profile_name="wsr_participant">\n')
        rc, out, err = run([binary, "--config", config, "--domain", domain], env={"WSR_DDS_PROFILES_FILE": broken})
        fastdds = [line for line in err.splitlines() if "fastdds XMLPARSER" in line]
        check(rc == 2 and broken in err, f"a malformed profiles file ($WSR_DDS_PROFILES_FILE) exits 2 (rc {rc})")
        check(bool(fastdds) and all(LOG_LINE.match(line) for line in fastdds),
              "Fast DDS's XMLPARSER error arrives as our log line: " + (fastdds[0] if fastdds else "(none)"))
        check("\x1b" not in out + err and out == "", "no ANSI colour codes, nothing on stdout")

        good = runnable_config(config, workdir, name)
        if good is None:
            print(f"(start/stop part skipped: {name}'s config replays a .dat file that is absent here)")
        else:
            log = os.path.join(workdir, "stderr.log")
            running, rc, out, err = start_and_stop([binary, f"--config={good}", "--domain", domain], {}, log)
            check(running and rc == 0 and LOG_LINE.search(err) and "\x1b" not in out + err and out == "",
                  f"starts from --config=FILE, logs text on stderr, SIGTERM exits 0 (rc {rc})")
            running, rc, out, err = start_and_stop([binary], {"WSR_CONFIG": good, "WSR_DDS_DOMAIN": domain}, log)
            check(running and rc == 0, f"starts from $WSR_CONFIG alone (rc {rc})")
            running, rc, out, err = start_and_stop([binary, "--config", good, "--domain", domain],
                                                   {"JOURNAL_STREAM": "@STDERR@", "INVOCATION_ID": "0" * 32}, log)
            check(running and rc == 0 and not LOG_LINE.search(err),
                  f"with JOURNAL_STREAM naming its stderr no text log line is written there (rc {rc})")
            running, rc, out, err = start_and_stop([binary, "--config", good, "--domain", domain],
                                                   {"JOURNAL_STREAM": "1:1", "INVOCATION_ID": "0" * 32}, log)
            check(running and rc == 0 and LOG_LINE.search(err),
                  f"with JOURNAL_STREAM naming another file (a unit's child with stderr redirected) text stays (rc {rc})")
    if failures:
        print(f"FAIL: {len(failures)} check(s) failed")
        return 1
    print("PASS")
    return 0


if __name__ == "__main__":
    sys.exit(main())
