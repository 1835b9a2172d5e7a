"""CPU hogs for tests that must hold on a busy machine.

    with cpu_hogs(2):
        ...  # two processes spin on the CPU meanwhile

Each hog is a child process in a busy loop (`yes > /dev/null`, as a user would load the
machine); they are stopped by PID when the block ends, however it ends, and die with
their parent should the test itself be killed.
"""
import contextlib
import ctypes
import signal
import subprocess


def _die_with_parent():
    try:
        ctypes.CDLL("libc.so.6", use_errno=True).prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG
    except OSError:
        pass


@contextlib.contextmanager
def cpu_hogs(count):
    hogs = []
    try:
        for _ in range(count):
            hogs.append(subprocess.Popen(["yes"], stdout=subprocess.DEVNULL,
                                         preexec_fn=_die_with_parent))
        yield [h.pid for h in hogs]
    finally:
        for h in hogs:
            h.kill()
        for h in hogs:
            h.wait()
