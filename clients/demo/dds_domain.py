"""A DDS domain of our own for one run on this machine.

Runs that share a domain hear each other's simulators (the service sees RobotStates of two
sim sessions and resets on every flip). `claim_domain()` picks a random domain in 1..232
and holds an exclusive lock on <tmp>/quadmpc-domain-<d>.lock for as long as the returned
object lives (the lock goes with the process, also when it is killed), skipping domains
another run holds. The C++ tests claim theirs the same way (tests/support/test_domain.h).
"""
import fcntl
import os
import random
import tempfile

MAX_DOMAIN = 232


class DomainClaim:
    def __init__(self, domain, handle):
        self.domain = domain
        self._handle = handle  # the open, locked file: the claim lasts while it is open


def lock_path(domain):
    return os.path.join(tempfile.gettempdir(), f"quadmpc-domain-{domain}.lock")


def claim_domain():
    """A DomainClaim on a domain no other quadmpc run on this machine holds."""
    candidates = list(range(1, MAX_DOMAIN + 1))
    random.shuffle(candidates)
    for domain in candidates:
        try:
            handle = open(lock_path(domain), "a")
        except OSError:  # e.g. another user's lock file
            continue
        try:
            fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            handle.close()
            continue
        return DomainClaim(domain, handle)
    raise RuntimeError(f"every DDS domain 1..{MAX_DOMAIN} is held by another quadmpc run "
                       f"(locks {lock_path('N')})")
