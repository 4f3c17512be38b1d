"""Python threads plan in parallel: the GIL is released while planning."""

import threading
from concurrent.futures import ThreadPoolExecutor

import robopack
from conftest import without_times


def test_threads_give_the_serial_plans():
    orders = [robopack.generate(items=12, seed=s) for s in range(1, 9)]
    serial = [without_times(robopack.plan(o, seed=2).to_dict()) for o in orders]
    with ThreadPoolExecutor(max_workers=4) as pool:
        threaded = [without_times(p.to_dict()) for p in pool.map(lambda o: robopack.plan(o, seed=2), orders)]
    assert threaded == serial


def test_gil_is_released_while_planning():
    # While one thread plans, another runs Python code: with the GIL held through the call it
    # could not run at all until planning ended.
    order = robopack.generate(items=25, seed=3)
    planning = threading.Event()
    done = threading.Event()
    ticks_during = [0]

    def work():
        planning.set()
        robopack.plan(order, seed=1)
        done.set()

    t = threading.Thread(target=work)
    t.start()
    planning.wait()
    while not done.is_set():
        ticks_during[0] += 1
    t.join()
    assert ticks_during[0] > 1000
