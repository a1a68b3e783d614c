"""A private Docker engine for the engine tests (engine_compose_test.py, engine_systemd_test.py).

Its own dockerd: no default bridge (--bridge=none), no iptables rules, socket and run state in a fresh
/tmp directory, images kept in BUILD_DIR/engines/docker so that a rerun does not import them again.
Containers only ever join the link-local networks the tests create. stop() ends the daemon it started,
by its own pid, and nothing else."""
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time

SKIP = 77


def skip_unless_engine_possible():
    """Exit 77 (ctest: skipped) when this machine cannot run a private engine."""
    why = None
    if os.geteuid() != 0:
        why = "needs root (a private dockerd)"
    else:
        for tool, pkg in (("dockerd", "docker.io"), ("docker", "docker.io"), ("debootstrap", "debootstrap")):
            if shutil.which(tool) is None:
                why = f"{tool} is not installed (apt-get install -y --no-install-recommends {pkg})"
                break
    if why:
        print(f"SKIP: {why}", flush=True)
        sys.exit(SKIP)


class PrivateDocker:
    def __init__(self, build_dir, daemon_args=()):
        self.daemon_args = list(daemon_args)  # more dockerd options, e.g. --cpu-rt-runtime
        self.data_root = os.path.join(build_dir, "engines", "docker")
        self.run_dir = tempfile.mkdtemp(prefix="wsr-dockerd-")
        self.host = "unix://" + os.path.join(self.run_dir, "docker.sock")
        self.proc = None
        self.env = dict(os.environ, DOCKER_HOST=self.host)

    def start(self, timeout_s=60):
        os.makedirs(self.data_root, exist_ok=True)
        log = open(os.path.join(self.run_dir, "dockerd.log"), "w")
        self.proc = subprocess.Popen(
            ["dockerd", "--bridge=none", "--iptables=false", "--ip6tables=false", "--data-root", self.data_root,
             "--exec-root", os.path.join(self.run_dir, "exec"), "--host", self.host,
             "--pidfile", os.path.join(self.run_dir, "docker.pid"), *self.daemon_args],
            stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            if self.proc.poll() is not None:
                raise RuntimeError(f"dockerd exited with {self.proc.returncode}: {self.log_tail()}")
            if self.docker("version", check=False).returncode == 0:
                return
            time.sleep(0.3)
        raise RuntimeError(f"dockerd did not answer within {timeout_s} s: {self.log_tail()}")

    def log_tail(self, n=20):
        try:
            return "".join(open(os.path.join(self.run_dir, "dockerd.log")).readlines()[-n:])
        except OSError:
            return ""

    def docker(self, *args, check=True, timeout=600):
        """`docker ARGS` against this engine; returns the CompletedProcess (text stdout and stderr)."""
        return subprocess.run(["docker", "-H", self.host, *args], env=self.env, capture_output=True, text=True,
                              check=check, timeout=timeout)

    def run(self, argv, check=True, timeout=600, **kw):
        """Any command with DOCKER_HOST pointing at this engine (docker-compose, build-image.sh)."""
        return subprocess.run(argv, env=dict(self.env, DOCKER="docker -H " + self.host), check=check,
                              timeout=timeout, **kw)

    def stop(self):
        if self.proc is not None and self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
            try:
                self.proc.wait(timeout=30)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        shutil.rmtree(self.run_dir, ignore_errors=True)


def build_images(engine, source_dir, build_dir):
    """deploy/compose/build-image.sh against the engine; returns its wall time in seconds."""
    t0 = time.monotonic()
    engine.run([os.path.join(source_dir, "deploy/compose/build-image.sh"), build_dir])
    return time.monotonic() - t0
