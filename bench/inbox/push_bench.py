#!/usr/bin/python3
"""Pushes to volfocus-inbox side by side and under held connections (issue 28,
bench/README.md "Inbox: concurrent pushes").

Runs the real volfocus-inbox on 127.0.0.1 (a port the kernel picks) and
DCMTK's storescu and echoscu against it:

  one push        storescu of phantom-tilt's 54 slices, alone (the baseline)
  four at once    four storescu, each of its own copy of the series (new
                  Series and SOP Instance UIDs, dcmodify), started together;
                  the time until the last one ends
  held per address  one push while 4 connections (the default
                  --max-per-address) are held open, silent, from 127.0.0.2;
                  the push comes from 127.0.0.1
  held beyond all   an echo from an allowed AE while 10 connections are held
                  from 127.0.0.2 to 127.0.0.4: 8 take every place (the default
                  --max-associations), 2 are refused; echoscu is refused too
                  and retried until the held ones' --request-timeout (5 s)
                  frees a place: the time from the first try

The inbox runs with --settle 3600, so that no import competes with the
pushes: what is measured is receiving. Medians of --runs runs, and each
row's ratio to the one push of the same run.

    bench/inbox/push_bench.py [--build build] [--runs 5]
"""

import argparse
import os
import pathlib
import re
import shutil
import socket
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = pathlib.Path(__file__).resolve().parents[2]
PHANTOM = ROOT.parent / "shared" / "data" / "dicom" / "phantom-tilt"
AE = "VFINBOX"


def series_copy(target, number):
    """phantom-tilt's slices as another series: same voxels, new UIDs."""
    target.mkdir(parents=True)
    files = []
    for f in sorted(PHANTOM.glob("I*")):
        shutil.copy(f, target / f.name)
        files.append(str(target / f.name))
    uid = f"1.2.826.0.1.3680043.10.2828.{os.getpid()}.{number}"
    subprocess.run(["dcmodify", "-nb", "-gin", "-m", f"(0020,000e)={uid}", "-m",
                    f"(0020,0011)={900 + number}"] + files, check=True, capture_output=True)


def start_inbox(build, work):
    (work / "cases").mkdir()
    log = open(work / "inbox.log", "w")
    inbox = subprocess.Popen([str(build / "src/inbox/volfocus-inbox"), "--port", "0", "--bind", "127.0.0.1",
                              "--aet", AE, "--allow", "PACS,ECHOSCU", "--cases", str(work / "cases"),
                              "--spool", str(work / "spool"), "--settle", "3600", "--min-free-mb", "1"],
                             stdout=log, stderr=subprocess.STDOUT)
    for _ in range(500):
        m = re.search(r"Listening on 127\.0\.0\.1:(\d+)", (work / "inbox.log").read_text())
        if m:
            return inbox, int(m.group(1))
        time.sleep(0.01)
    sys.exit("push_bench: the inbox did not start:\n" + (work / "inbox.log").read_text())


def push(port, folder):
    return subprocess.Popen(["storescu", "-aet", "PACS", "-aec", AE, "+sd", "+r", "-nh", "127.0.0.1", str(port),
                             str(folder)], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


def timed_pushes(port, folders):
    start = time.monotonic()
    senders = [push(port, f) for f in folders]
    codes = [s.wait() for s in senders]
    if any(codes):
        sys.exit(f"push_bench: storescu failed ({codes}).")
    return time.monotonic() - start


def held(port, source, count):
    connections = []
    for _ in range(count):
        s = socket.socket()
        s.bind((source, 0))
        s.connect(("127.0.0.1", port))
        connections.append(s)
    return connections


def echo_until_served(port):
    start = time.monotonic()
    while subprocess.run(["echoscu", "-aet", "ECHOSCU", "-aec", AE, "127.0.0.1", str(port)],
                         capture_output=True).returncode != 0:
        time.sleep(0.05)
    return time.monotonic() - start


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--build", default=str(ROOT / "build"))
    parser.add_argument("--runs", type=int, default=5)
    args = parser.parse_args()
    build = pathlib.Path(args.build).resolve()
    work = pathlib.Path(tempfile.mkdtemp(prefix="volfocus-push-bench-"))
    try:
        folders = []
        for n in range(4):
            series_copy(work / f"series-{n}", n)
            folders.append(work / f"series-{n}")
        inbox, port = start_inbox(build, work)
        rows = {"one push": [], "four at once": [], "one push, 4 held from one address": [],
                "echo, 10 held: every place taken": []}
        for _ in range(args.runs):
            rows["one push"].append(timed_pushes(port, folders[:1]))
            rows["four at once"].append(timed_pushes(port, folders))
            conns = held(port, "127.0.0.2", 4)
            rows["one push, 4 held from one address"].append(timed_pushes(port, folders[:1]))
            for c in conns:
                c.close()
            conns = held(port, "127.0.0.2", 4) + held(port, "127.0.0.3", 4) + held(port, "127.0.0.4", 2)
            rows["echo, 10 held: every place taken"].append(echo_until_served(port))
            for c in conns:
                c.close()
            time.sleep(0.5)  # the held ones' processes end
        inbox.terminate()
        inbox.wait()
        load = os.getloadavg()
        print(f"load average {load[0]:.1f}, {load[1]:.1f}, {load[2]:.1f} on {os.cpu_count()} cores\n")
        print("| what (phantom-tilt, 54 slices, 28 MB each) | median | x one push |\n|---|---:|---:|")
        base = statistics.median(rows["one push"])
        for name, times in rows.items():
            median = statistics.median(times)
            print(f"| {name} | {median * 1000:.0f} ms | {median / base:.2f} |")
    finally:
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
