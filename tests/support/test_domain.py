"""A DDS domain of this test process's own: the same claim as tests/support/test_domain.hpp (an exclusive
flock on /tmp/wsr-test-domain-<N>.lock held until the process exits), so no two live test processes share
one. Import with sys.path pointing at tests/support."""
import fcntl
import os

FIRST, LAST = 1, 101
_claimed = None


def claim_test_domain(avoid=()):
    """The claimed domain (the same one on every call); 'avoid' skips domains the caller cannot use."""
    global _claimed
    if _claimed is not None:
        return _claimed[0]
    n = LAST - FIRST + 1
    start = os.getpid() % n
    for i in range(n):
        d = FIRST + (start + i) % n
        if d in avoid:
            continue
        fd = os.open(f"/tmp/wsr-test-domain-{d}.lock", os.O_RDWR | os.O_CREAT | os.O_CLOEXEC, 0o666)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            os.close(fd)
            continue
        _claimed = (d, fd)  # the fd stays open: the claim lasts the process
        return d
    raise RuntimeError("no free DDS test domain in 1..101 (every /tmp/wsr-test-domain-*.lock is held)")
