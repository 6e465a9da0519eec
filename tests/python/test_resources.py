# Resources: no memory growth over 1000 calls, the GIL released in long calls (two threads
# convert in parallel), and the per-call overhead of the binding against the same C++ call.
# CTest runs this file alone (RUN_SERIAL): the timings need the machine's cores.
import os
import sys
import threading
from pathlib import Path

import numpy as np
import pytest

import imgtool

# The measurements themselves are the benchmark's (apps/python/bench_overhead.py).
sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "apps" / "python"))
import bench_overhead  # noqa: E402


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


@pytest.mark.skipif(len(os.sched_getaffinity(0)) < 2, reason="needs 2 cores")
def test_two_threads_convert_in_about_half_the_time():
    img = np.random.default_rng(3).integers(0, 256, (1024, 1024, 3), dtype=np.uint8)
    imgtool.convert(img, "srgb8", "lab", threads=1)

    def machine_ratio():
        # What the machine gives right now: the C++ call on 2 threads against 1 (the cores are
        # shared with other jobs, so two free cores cannot be assumed).
        one = min(imgtool._time_convert_cpp(img, "srgb8", "lab", repeats=3, threads=1))
        two = min(imgtool._time_convert_cpp(img, "srgb8", "lab", repeats=3, threads=2))
        return two / one

    results = []
    for _ in range(3):  # best of 3
        serial, parallel = bench_overhead.gil(img, 4)
        machine = machine_ratio()
        results.append((parallel / serial, machine))
        print(f"serial {serial:.3f} s, two threads {parallel:.3f} s, ratio {parallel / serial:.2f} "
              f"(C++ on 2 threads vs 1 meanwhile: {machine:.2f})")
        if parallel / serial < 0.65:
            break
    # About half the time (< 0.8) on two free cores; on a busy machine no worse than what the
    # C++ library itself gains from a second thread (+0.15). A held GIL gives ~1.0 either way.
    assert any(r < max(0.8, m + 0.15) for r, m in results), results


def test_binding_overhead_on_a_megapixel_conversion_is_small():
    img = np.random.default_rng(4).integers(0, 256, (1024, 1024, 3), dtype=np.uint8)
    imgtool.convert(img, "srgb8", "lab", threads=1)
    py, cpp = bench_overhead.overhead(img, "srgb8", "lab", calls=15, threads=1)
    print(f"1 MP srgb8 -> lab: Python {py * 1e3:.2f} ms, C++ {cpp * 1e3:.2f} ms, "
          f"overhead {100 * (py / cpp - 1):+.2f} %")
    # Target 5 % (apps/python/bench_overhead.py prints it); 15 % here so a shared machine's
    # noise does not fail the suite.
    assert py < 1.15 * cpp
