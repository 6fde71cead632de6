#!/usr/bin/python3
"""tools/dask_campaign.py on Dask distributed (issue 18; ctest dask_campaign_*).

    /usr/bin/python3 test_dask_campaign.py local|scheduler_file|failing_shard \\
        --pathdeform EXE --source CHECKOUT --work DIR

  local           the driver on a LocalCluster of 2 workers gives the campaign.json (timing
                  aside) and the failure files of `pathdeform campaign` alone; every server
                  it starts listens on 127.0.0.1 only.
  scheduler_file  the same through --scheduler-file, on a scheduler and 2 workers this test
                  starts on 127.0.0.1 (and stops, by pid).
  failing_shard   a shard that fails once is retried and merged; a shard that always fails
                  is reported by name, nothing is merged, and the shard run again by hand
                  and merged gives the campaign's result.

Run by Debian's /usr/bin/python3; exits 77 (ctest: skipped) when Dask distributed is not
importable.
"""

import sys

try:
    import distributed  # noqa: F401
except ImportError as error:
    print(f"SKIPPED: Dask distributed is not importable by {sys.executable} ({error}); "
          "install python3-distributed (debian-packages.txt)")
    sys.exit(77)

import argparse
import json
import os
import shutil
import signal
import subprocess
import time

# 39 cases, 6 of them closed loop; two failing car cases, of which only the first gets a file.
CAMPAIGN = ["--model", "all", "--count", "13", "--seed", "4", "--closed-loop-every", "6",
            "--max-failure-files", "1"]


def fail(message):
    print(f"FAILED: {message}")
    sys.exit(1)


def without_timing(path):
    with open(path) as f:
        doc = json.load(f)
    doc.pop("timing", None)
    return doc


def failure_files(directory):
    d = os.path.join(directory, "failures")
    return sorted(os.listdir(d)) if os.path.isdir(d) else []


def expect_same_campaign(reference, merged):
    a = without_timing(os.path.join(reference, "campaign.json"))
    b = without_timing(os.path.join(merged, "campaign.json"))
    if a != b:
        fail(f"{merged}/campaign.json differs from {reference}/campaign.json (timing aside)")
    names = failure_files(reference)
    if not names:
        fail("the reference campaign wrote no failure file: the test would not compare any")
    if failure_files(merged) != names:
        fail(f"failure files {failure_files(merged)}, expected {names}")
    for name in names:
        with open(os.path.join(reference, "failures", name), "rb") as f1, \
                open(os.path.join(merged, "failures", name), "rb") as f2:
            if f1.read() != f2.read():
                fail(f"failures/{name} differs")
    print(f"same campaign.json (timing aside) and failure files {names}")


def reference_campaign(options):
    out = os.path.join(options.work, "reference")
    subprocess.run([options.pathdeform, "campaign", *CAMPAIGN, "--out", out, "--quiet"],
                   check=True, stdout=subprocess.DEVNULL)
    return out


def driver_command(options, *driver_args, out):
    return ["/usr/bin/python3", os.path.join(options.source, "tools", "dask_campaign.py"),
            *driver_args, "--", *CAMPAIGN, "--out", out]


def driver_env(build_dir):
    env = dict(os.environ)
    env["PATHDEFORM_BUILD"] = build_dir
    return env


# --- listening sockets of given processes, from /proc --------------------------------------

def _listening_inodes():
    """inode -> local address of every listening TCP socket."""
    found = {}
    for table in ("/proc/net/tcp", "/proc/net/tcp6"):
        try:
            with open(table) as f:
                lines = f.read().splitlines()[1:]
        except OSError:
            continue
        for line in lines:
            fields = line.split()
            if len(fields) < 10 or fields[3] != "0A":  # 0A: LISTEN
                continue
            found[fields[9]] = fields[1]
    return found


def _loopback(address):
    host = address.split(":")[0]
    if len(host) == 8:  # IPv4, little-endian bytes: 127.x.x.x ends in 7F
        return host.upper().endswith("7F")
    return host.upper() in ("00000000000000000000000001000000",  # ::1
                            "0000000000000000FFFF00000100007F")  # ::ffff:127.0.0.1


def listening(pids):
    """(pid, local address) of the listening sockets the processes hold."""
    inodes = _listening_inodes()
    out = []
    for pid in pids:
        try:
            fds = os.listdir(f"/proc/{pid}/fd")
        except OSError:
            continue
        for fd in fds:
            try:
                target = os.readlink(f"/proc/{pid}/fd/{fd}")
            except OSError:
                continue
            if target.startswith("socket:[") and target[8:-1] in inodes:
                out.append((pid, inodes[target[8:-1]]))
    return out


def descendants(pid):
    children = {}
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            with open(f"/proc/{entry}/stat") as f:
                ppid = int(f.read().rsplit(")", 1)[1].split()[1])
        except (OSError, IndexError, ValueError):
            continue
        children.setdefault(ppid, []).append(int(entry))
    found, todo = [], [pid]
    while todo:
        for c in children.get(todo.pop(), []):
            found.append(c)
            todo.append(c)
    return found


def expect_loopback_only(sockets, what):
    if not sockets:
        fail(f"saw no listening socket of {what}: the check did not check anything")
    public = [s for s in sockets if not _loopback(s[1])]
    if public:
        fail(f"{what} listen beyond 127.0.0.1: {sorted(set(public))}")
    print(f"{what}: {len(set(a for _, a in sockets))} listening sockets, all on 127.0.0.1")


def run_watching(command, env, timeout=240):
    """Runs command; samples the listening sockets of its descendants while it runs."""
    process = subprocess.Popen(command, env=env, stdin=subprocess.DEVNULL,
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    sockets = set()
    deadline = time.monotonic() + timeout
    try:
        while process.poll() is None:
            if time.monotonic() > deadline:
                fail(f"{command} took more than {timeout} s")
            sockets.update(listening([process.pid, *descendants(process.pid)]))
            time.sleep(0.1)
    finally:
        if process.poll() is None:
            process.kill()  # only the driver, by its pid; its cluster ends with it
        stdout, stderr = process.communicate()
    return process.returncode, stdout, stderr, sockets


# --- the tests ------------------------------------------------------------------------------

def test_local(options):
    reference = reference_campaign(options)
    out = os.path.join(options.work, "dask")
    started = time.monotonic()
    rc, stdout, stderr, sockets = run_watching(
        driver_command(options, "--local-workers", "2", "--shards", "3", out=out),
        driver_env(os.path.dirname(options.pathdeform)))
    print(stderr, end="")
    if rc != 0:
        fail(f"the driver exited with {rc}\n{stdout}")
    print(f"driver: {time.monotonic() - started:.1f} s")
    expect_same_campaign(reference, out)
    for k in range(1, 4):
        if not os.path.isfile(os.path.join(out, "shards", f"{k}-of-3", "campaign.json")):
            fail(f"shards/{k}-of-3/campaign.json missing")
    expect_loopback_only(sockets, "the LocalCluster's processes")


def stop(process):
    """Stops one process this test started, by its pid."""
    if process.poll() is None:
        process.terminate()
        try:
            process.wait(timeout=20)
        except subprocess.TimeoutExpired:
            process.kill()
            process.wait()


def test_scheduler_file(options):
    reference = reference_campaign(options)
    scheduler_file = os.path.join(options.work, "scheduler.json")
    logs = os.path.join(options.work, "logs")
    os.makedirs(logs, exist_ok=True)
    dask = ["/usr/bin/python3", "-m", "dask"]
    started = []
    try:
        with open(os.path.join(logs, "scheduler.log"), "w") as log:
            started.append(subprocess.Popen(
                dask + ["scheduler", "--host", "127.0.0.1", "--port", "0",
                        "--dashboard-address", "127.0.0.1:0", "--scheduler-file",
                        scheduler_file], stdin=subprocess.DEVNULL, stdout=log, stderr=log))
        deadline = time.monotonic() + 60
        while not os.path.isfile(scheduler_file):
            if time.monotonic() > deadline or started[0].poll() is not None:
                fail(f"the scheduler wrote no {scheduler_file} (see {logs}/scheduler.log)")
            time.sleep(0.1)
        for w in range(2):
            # --no-dashboard is not enough: a worker's HTTP server (/health, /metrics) would
            # still listen on every interface.
            with open(os.path.join(logs, f"worker{w}.log"), "w") as log:
                started.append(subprocess.Popen(
                    dask + ["worker", "--scheduler-file", scheduler_file, "--host", "127.0.0.1",
                            "--dashboard-address", "127.0.0.1:0", "--nthreads", "1",
                            "--no-nanny", "--local-directory",
                            os.path.join(options.work, f"worker{w}")],
                    stdin=subprocess.DEVNULL, stdout=log, stderr=log))
        out = os.path.join(options.work, "dask")
        rc, stdout, stderr, _ = run_watching(
            driver_command(options, "--scheduler-file", scheduler_file, "--shards", "4",
                           out=out), driver_env(os.path.dirname(options.pathdeform)))
        print(stderr, end="")
        if rc != 0:
            fail(f"the driver exited with {rc}\n{stdout}")
        expect_same_campaign(reference, out)
        expect_loopback_only(listening([p.pid for p in started]),
                             "the scheduler and the workers")
    finally:
        for p in reversed(started):
            stop(p)
    if any(p.poll() is None for p in started):
        fail("a process this test started is still running")


def test_failing_shard(options):
    reference = reference_campaign(options)
    # A pathdeform that fails shard 2/3 always and shard 1/3 on its first attempt (killed by
    # a signal), and runs the real one otherwise.
    fake_build = os.path.join(options.work, "fake_build")
    os.makedirs(fake_build, exist_ok=True)
    mark = os.path.join(options.work, "shard1_failed_once")
    if os.path.isdir(mark):
        os.rmdir(mark)
    wrapper = os.path.join(fake_build, "pathdeform")
    with open(wrapper, "w") as f:
        f.write(f"""#!/bin/sh
for a in "$@"; do
  case "$a" in
    2/3) echo "injected failure of shard 2/3" >&2; exit 3;;
    1/3) if mkdir '{mark}' 2>/dev/null; then kill -9 $$; fi;;
  esac
done
exec '{options.pathdeform}' "$@"
""")
    os.chmod(wrapper, 0o755)
    out = os.path.join(options.work, "dask")
    rc, stdout, stderr, _ = run_watching(
        driver_command(options, "--local-workers", "2", "--shards", "3", "--retries", "1",
                       out=out), driver_env(fake_build))
    print(stderr, end="")
    if rc != 3:
        fail(f"the driver exited with {rc}, expected 3 (a shard failed)\n{stdout}")
    if "shard 2/3 failed after 2 attempts" not in stderr or "injected failure" not in stderr:
        fail("the failed shard is not reported by name with its error")
    if "shard 1/3 failed" in stderr or "shard 3/3 failed" in stderr:
        fail("a shard that succeeded (1/3 on its retry, 3/3) is reported as failed")
    if not os.path.isdir(mark):
        fail("shard 1/3 did not fail its first attempt: the retry was not tested")
    if os.path.exists(os.path.join(out, "campaign.json")):
        fail("campaign.json written although a shard failed")
    for k in (1, 3):
        if not os.path.isfile(os.path.join(out, "shards", f"{k}-of-3", "campaign.json")):
            fail(f"shards/{k}-of-3 missing")
    # What the report says to do: run the failed shard again, then merge.
    shards = os.path.join(out, "shards")
    subprocess.run([options.pathdeform, "campaign", *CAMPAIGN, "--quiet", "--shard", "2/3",
                    "--out", os.path.join(shards, "2-of-3")], check=True,
                   stdout=subprocess.DEVNULL)
    subprocess.run([options.pathdeform, "campaign-merge",
                    *[os.path.join(shards, f"{k}-of-3") for k in (1, 2, 3)], "--out", out],
                   check=True, stdout=subprocess.DEVNULL)
    expect_same_campaign(reference, out)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("case", choices=["local", "scheduler_file", "failing_shard"])
    parser.add_argument("--pathdeform", required=True)
    parser.add_argument("--source", required=True)
    parser.add_argument("--work", required=True)
    options = parser.parse_args()
    options.pathdeform = os.path.abspath(options.pathdeform)
    if os.path.isdir(options.work):
        shutil.rmtree(options.work)
    os.makedirs(options.work)
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(1))  # ctest's timeout: run the finally
    {"local": test_local, "scheduler_file": test_scheduler_file,
     "failing_shard": test_failing_shard}[options.case](options)
    print("PASSED")


if __name__ == "__main__":
    main()
