#!/usr/bin/env python3
"""Iterating every message of an image recording (about 1 GB by default): the argus Python
module's messages/s and MB/s beside the C++ reader's, in the same run, each read twice in
turn (best of two: the page cache is warm for both). Python takes each message's .image (a
numpy view of the pixels) and touches a pixel, as the C++ side locates the pixels with the
same CDR walk. Target: Python >= 50 % of the C++ reader's MB/s.

    PYTHONPATH=build/python /usr/bin/python3 tests/bench/python_reader_bench.py [--megabytes 1024]
"""

import argparse
import os
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import argus

root = Path(__file__).resolve().parents[2]
ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
ap.add_argument("--megabytes", type=float, default=1024)
ap.add_argument("--bench-dir", default=str(root / "build" / "bench"), help="where recording_read_bench is")
ap.add_argument("--keep", help="use (and keep) this recording instead of a temporary one")
args = ap.parse_args()
bench = str(Path(args.bench_dir) / "recording_read_bench")

tmp = tempfile.TemporaryDirectory(prefix="argus_read_bench_")
path = args.keep or os.path.join(tmp.name, "images.mcap")
if not os.path.exists(path):
    print(subprocess.run([bench, "make", path, "--megabytes", str(args.megabytes)], check=True,
                         capture_output=True, text=True).stdout.strip(), flush=True)


def cpp():
    out = subprocess.run([bench, "read", path], check=True, capture_output=True, text=True).stdout
    f = dict(re.findall(r"(\w+) ([0-9.]+)", out))
    return float(f["msg_per_s"]), float(f["mb_per_s"])


def python():
    t0 = time.perf_counter()
    n = nbytes = 0
    touch = 0
    for m in argus.Recording(path).messages():
        img = m.image
        touch += int(img[img.shape[0] // 2, img.shape[1] // 2, 0])
        n += 1
        nbytes += m.data.size
    s = time.perf_counter() - t0
    return n / s, nbytes / 1e6 / s


runs = {"cpp": [], "python": []}
for _ in range(2):
    runs["cpp"].append(cpp())
    runs["python"].append(python())
c = max(runs["cpp"], key=lambda r: r[1])
p = max(runs["python"], key=lambda r: r[1])
size = os.path.getsize(path) / 1e6
print(f"recording: {size:.0f} MB of rgb8 768x576 images (zstd)")
print(f"C++ RecordingReader : {c[0]:8.1f} msg/s  {c[1]:8.1f} MB/s")
print(f"Python argus module : {p[0]:8.1f} msg/s  {p[1]:8.1f} MB/s")
print(f"Python / C++        : {p[1] / c[1]:8.2f}   (target >= 0.50)")
sys.exit(0)
