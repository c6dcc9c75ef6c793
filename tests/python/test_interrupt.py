"""Ctrl-C during sssval.mc: KeyboardInterrupt, the run stopped cleanly at a chunk boundary,
the partial result on the exception and equal to a run asked for exactly that many photons."""
import os
import signal
import threading

import sssval

CHUNK = 4096  # mc::kChunkPhotons: an interrupted run stops at a multiple of it


def test_sigint_stops_the_run_with_a_partial_result():
    timer = threading.Timer(0.5, os.kill, (os.getpid(), signal.SIGINT))
    timer.start()
    caught = None
    try:
        sssval.mc(mua=0.01, mus=10.0, g=0.9, eta=1.4, photons=10**10, seed=11, threads=2)
    except KeyboardInterrupt as error:
        caught = error
    finally:
        timer.cancel()
    assert caught is not None, "the run was not interrupted"
    partial = caught.result
    assert partial is not None and partial.partial and partial.stop_reason == "interrupted"
    assert 0 < partial.photons < 10**10 and partial.photons % CHUNK == 0
    # Python's own handler is back in place: the module never replaced it for good.
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
    # The photons done are a complete run of that count (mc/run/run_loop.h, determinism).
    exact = sssval.mc(mua=0.01, mus=10.0, g=0.9, eta=1.4, photons=partial.photons, seed=11,
                      threads=1)
    assert not exact.partial
    assert exact.rd == partial.rd and exact.absorbed == partial.absorbed
    # A partial result is not a reference for a comparison (as `sssval compare --mc`).
    try:
        sssval.compare(partial)
        assert False, "compare accepted a partial result"
    except ValueError as error:
        assert "partial" in str(error)
