"""Ctrl-C stops a long search: the GIL is released while it runs and the signal is seen."""

import subprocess
import sys
import textwrap

from conftest import default_ctrl_c

CHILD = textwrap.dedent(
    """
    import os, signal, sys, threading
    import wingc
    m = wingc.load("triangular")
    started = threading.Event()
    # another Python thread runs while the search holds no GIL, and raises SIGINT as a
    # user's Ctrl-C would
    def interrupt():
        started.wait()
        ticks = 0
        while ticks < 20:      # the main thread is inside the search; Python code still runs here
            ticks += 1
            threading.Event().wait(0.05)
        print("ticks", ticks, flush=True)
        os.kill(os.getpid(), signal.SIGINT)
    threading.Thread(target=interrupt, daemon=True).start()
    started.set()
    try:
        # 200000 frequencies on the full two-wing model: hours of work
        m.gait_optimal(search=(0.5, 200.0), grid=200000)
    except KeyboardInterrupt:
        print("interrupted", flush=True)
        # the search itself stopped (its cancel flag), not only the wait for it: over the
        # next second this process burns (almost) no CPU; a search still running in the
        # background would burn a whole core
        import time
        time.sleep(0.2)
        before = time.process_time()
        time.sleep(1.0)
        print("idle", time.process_time() - before < 0.5, flush=True)
        sys.exit(0)
    print("finished", flush=True)
    sys.exit(3)
    """
)


def test_ctrl_c_interrupts_a_long_search():
    # the bound is a safety net for a broken interrupt (the search would run for hours),
    # not a measurement
    r = subprocess.run(
        [sys.executable, "-c", CHILD], capture_output=True, text=True, timeout=300, preexec_fn=default_ctrl_c
    )
    assert r.returncode == 0, (r.stdout, r.stderr)
    assert r.stdout.splitlines() == ["ticks 20", "interrupted", "idle True"], r.stdout
