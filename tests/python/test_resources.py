# Resources: no memory growth over 1000 calls, and the GIL released in long calls (Python code
# runs while another thread converts). Speeds — the binding's overhead against the same C++
# call, two threads against one — are the benchmark's: apps/python/bench_overhead.py prints them
# (timed assertions do not belong in the test suite).
import os
import threading

import numpy as np

import imgtool


def rss_bytes():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")


def test_no_leak_over_1000_calls(small):
    jpg = imgtool.jpeg_encode(small)
    itc = imgtool.encode(small)

    def calls():
        imgtool.convert(small, "srgb8", "lab", threads=1)
        imgtool.decode(itc)
        imgtool.jpeg_decode(jpg)
        imgtool.compare(small, small)
        try:
            imgtool.decode(itc[:64])
        except imgtool.CorruptDataError:
            pass
        try:
            imgtool.psnr(small, np.zeros((2, 2, 3), np.float64))
        except ValueError:
            pass

    for _ in range(100):  # warm-up: allocator pools, lazily built tables
        calls()
    before = rss_bytes()
    for _ in range(1000):
        calls()
    grown = rss_bytes() - before
    # One leaked Lab result alone is 147 KB per call: 1000 calls would leak 147 MB.
    print(f"RSS growth over 1000 calls: {grown / 2**20:.2f} MiB")
    assert grown < 16 * 2**20


def test_gil_is_released_during_a_long_call():
    # While one thread is inside convert(), another thread keeps running Python code.
    img = np.random.default_rng(2).integers(0, 256, (1024, 1024, 3), dtype=np.uint8)
    inside = threading.Event()
    done = threading.Event()
    ticks = 0

    def worker():
        inside.set()
        for _ in range(6):
            imgtool.convert(img, "srgb8", "lab", threads=1)
        done.set()

    t = threading.Thread(target=worker)
    t.start()
    inside.wait()
    while not done.is_set():
        ticks += 1
    t.join()
    print(f"Python loop iterations during 6 conversions in another thread: {ticks}")
    assert ticks > 1000
