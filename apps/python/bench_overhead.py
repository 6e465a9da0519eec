#!/usr/bin/env python3
"""Per-call overhead of the imgtool Python binding (issue 18: target <= 5 %).

Times a 1-megapixel colour conversion (srgb8 -> lab, 1024x1024 RGB uint8) through Python,
imgtool.convert(), against the same C++ call (color::convert_image) timed inside C++ by
imgtool._time_convert_cpp(); both allocate their output per call. Runs alternate
call by call and the medians compared, so a busy machine slows both alike; the fixed cost per
call is measured on an 8x8 image. Also times two Python threads
converting at once against the same calls one after the other (the GIL is released).

    PYTHONPATH=build/release/apps/python /usr/bin/python3 apps/python/bench_overhead.py
"""
import argparse
import statistics
import threading
import time

import numpy as np

import imgtool


def overhead(img, src, dst, calls, threads):
    """Median seconds per call through Python and in C++, the two alternating call by call."""
    py_times, cpp_times = [], []
    for _ in range(calls):
        t0 = time.perf_counter()
        out = imgtool.convert(img, src, dst, threads=threads)
        py_times.append(time.perf_counter() - t0)
        del out  # freed outside the timing, as the C++ loop frees its result after the clock
        cpp_times += imgtool._time_convert_cpp(img, src, dst, repeats=1, threads=threads)
    return statistics.median(py_times), statistics.median(cpp_times)


def gil(img, calls):
    """(serial seconds, parallel seconds) for 2 x `calls` single-threaded conversions."""
    def work():
        for _ in range(calls):
            imgtool.convert(img, "srgb8", "lab", threads=1)
    t0 = time.perf_counter()
    work()
    work()
    serial = time.perf_counter() - t0
    ts = [threading.Thread(target=work) for _ in range(2)]
    t0 = time.perf_counter()
    for t in ts:
        t.start()
    for t in ts:
        t.join()
    return serial, time.perf_counter() - t0


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--size", type=int, default=1024, help="image side in pixels (default 1024: 1 MP)")
    ap.add_argument("--calls", type=int, default=40, help="calls of each kind (default 40)")
    ap.add_argument("--threads", type=int, default=1, help="C++ threads per call (0: all cores)")
    args = ap.parse_args()
    rng = np.random.default_rng(1)
    img = rng.integers(0, 256, (args.size, args.size, 3), dtype=np.uint8)
    imgtool.convert(img, "srgb8", "lab")  # warm-up: tables, thread arena
    for src, dst in [("srgb8", "lab"), ("srgb8", "linear-srgb")]:
        py, cpp = overhead(img, src, dst, args.calls, args.threads)
        print(f"convert {src} -> {dst}, {args.size}x{args.size}, threads={args.threads}: "
              f"Python {py * 1e3:.3f} ms, C++ {cpp * 1e3:.3f} ms, "
              f"overhead {100 * (py / cpp - 1):+.2f} % (ratio {py / cpp:.4f})")
    tiny = np.ascontiguousarray(img[:8, :8])
    py, cpp = overhead(tiny, "srgb8", "linear-srgb", 2000, 1)
    print(f"fixed cost per call (8x8 image): Python {py * 1e6:.2f} us, C++ {cpp * 1e6:.2f} us, "
          f"binding {1e6 * (py - cpp):.2f} us")
    serial, parallel = gil(img, 4)
    print(f"GIL: 2x4 conversions one after the other {serial:.3f} s, in two threads {parallel:.3f} s "
          f"(ratio {parallel / serial:.2f}; 0.5 = perfect on 2 free cores)")


if __name__ == "__main__":
    main()
