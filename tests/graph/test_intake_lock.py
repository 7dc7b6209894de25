"""escher_ros.intake.CallbackFirstLock: an executor callback is not starved by a backlogged intake
thread (the case that left a controller without the motion manager's controller_active for over
a second of free-running sim time, so that a walk requested then was aborted)."""
from __future__ import annotations

import threading

from escher_ros.intake import CallbackFirstLock


def busy_intake(lock: CallbackFirstLock, counter: list[int], stop: threading.Event) -> None:
    """An intake thread with an endless backlog: one 'message' after another, never blocking."""
    while not stop.is_set():
        with lock.intake():
            x = 0.0
            for i in range(200):     # some tens of microseconds of Python per message
                x += i * 0.5
            counter[0] += 1


def test_a_waiting_callback_goes_before_the_next_message():
    lock, counter, stop = CallbackFirstLock(), [0], threading.Event()
    thread = threading.Thread(target=busy_intake, args=(lock, counter, stop), daemon=True)
    thread.start()
    try:
        while counter[0] < 100:
            pass
        waited = []
        for _ in range(50):
            before = counter[0]
            with lock:                   # an executor callback
                waited.append(counter[0] - before)
                inside = counter[0]
                x = sum(range(100))      # the callback's work: the intake must not run meanwhile
                assert counter[0] == inside and x == 4950
        # at most the message being handled when the callback came, never a backlog's worth
        assert max(waited) <= 1, waited
        progressed = counter[0]
        while counter[0] < progressed + 100:   # and the intake goes on afterwards
            pass
    finally:
        stop.set()
        thread.join(2.0)
    assert not thread.is_alive()
