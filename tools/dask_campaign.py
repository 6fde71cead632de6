#!/usr/bin/python3
"""Run a pathdeform campaign as N shards on Dask distributed and merge them (issue 18).

    /usr/bin/python3 tools/dask_campaign.py --local-workers 2 --shards 6 -- \\
        --model all --count 200 --seed 5 --out DIR
    /usr/bin/python3 tools/dask_campaign.py --scheduler-file F --shards 60 -- ...

Everything after `--` is passed to `pathdeform campaign`; each Dask task runs one shard of it
(`--shard K/N`, in a temporary folder on the worker) and returns the shard's files, which are
written to DIR/shards/K-of-N/. A shard that fails (an exit code other than 0 or 1, a signal,
no campaign.json, the worker lost) is retried `--retries` times, on any worker, and then
reported by name. When every shard is in, `pathdeform campaign-merge` writes DIR/campaign.json
and DIR/failures/: the result of the unsharded campaign, timing aside (docs/reliability.md).

`--local-workers K` starts a LocalCluster of K single-threaded workers, its servers and its
dashboard bound to 127.0.0.1 only. `--scheduler-file F` joins a cluster started elsewhere
(`dask scheduler --scheduler-file F`, `dask worker --scheduler-file F`); its workers must run
Debian's python3 with python3-distributed and see the pathdeform executable at the same path
(or the one `--pathdeform` names).

The executable: --pathdeform, else $PATHDEFORM_BUILD/pathdeform, else build/pathdeform in the
checkout. Exit codes: 0 merged, no false success and no invariant violation; 1 merged, with
some; 2 bad usage; 3 a shard failed after its retries, or the merge failed.
"""

import argparse
import json
import os
import re
import shutil
import socket
import subprocess
import sys
import tempfile
import time
import uuid

EXIT_BAD_USAGE = 2
EXIT_SHARDS_FAILED = 3


class UsageError(Exception):
    pass


def split_argv(argv):
    """(driver arguments, campaign arguments) around the first `--`."""
    if "--" not in argv:
        return argv, None
    i = argv.index("--")
    return argv[:i], argv[i + 1:]


def take_option(args, long_name, short_name=None):
    """Removes `--long V`, `--long=V`, `-s V` from args; returns (value or None, rest)."""
    value, rest, i = None, [], 0
    while i < len(args):
        a = args[i]
        if a == long_name or (short_name and a == short_name):
            if i + 1 >= len(args):
                raise UsageError(f"{a} needs a value")
            value = args[i + 1]
            i += 2
            continue
        if a.startswith(long_name + "="):
            value = a[len(long_name) + 1:]
        elif short_name and a.startswith(short_name) and len(a) > len(short_name):
            value = a[len(short_name):]
        else:
            rest.append(a)
        i += 1
    return value, rest


def has_option(args, *names):
    """Whether args hold one of the options names (--long, --long=V, -s, -sV)."""
    def given(a, n):
        if n.startswith("--"):
            return a == n or a.startswith(n + "=")
        return a.startswith(n) and not a.startswith("--")
    return any(given(a, n) for a in args for n in names)


def find_pathdeform(explicit):
    if explicit:
        candidates = [explicit]
    elif os.environ.get("PATHDEFORM_BUILD"):
        candidates = [os.path.join(os.environ["PATHDEFORM_BUILD"], "pathdeform")]
    else:
        checkout = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
        candidates = [os.path.join(checkout, "build", "pathdeform")]
    for c in candidates:
        if os.path.isfile(c) and os.access(c, os.X_OK):
            return os.path.abspath(c)
    raise UsageError(f"no pathdeform executable at {candidates[0]} (build it, or set "
                     "PATHDEFORM_BUILD to the build folder, or give --pathdeform)")


def run_shard(exe, campaign_args, k, n, timeout):
    """One Dask task: shard k of n in a temporary folder; returns its files."""
    host = socket.gethostname()
    if not os.path.isfile(exe):
        raise RuntimeError(f"shard {k}/{n} on {host}: no pathdeform executable at {exe}")
    with tempfile.TemporaryDirectory(prefix=f"pathdeform-shard-{k}-of-{n}-") as tmp:
        out = os.path.join(tmp, "out")
        command = [exe, "campaign", *campaign_args, "--shard", f"{k}/{n}", "--out", out]
        started = time.monotonic()
        try:
            p = subprocess.run(command, stdin=subprocess.DEVNULL, capture_output=True,
                               timeout=timeout)
        except subprocess.TimeoutExpired:
            raise RuntimeError(f"shard {k}/{n} on {host}: killed after --shard-timeout "
                               f"{timeout} s") from None
        seconds = time.monotonic() - started
        stderr = p.stderr.decode("utf-8", "replace").strip()
        tail = "\n".join(stderr.splitlines()[-5:])
        if p.returncode < 0:
            raise RuntimeError(f"shard {k}/{n} on {host}: pathdeform killed by signal "
                               f"{-p.returncode}" + (f": {tail}" if tail else ""))
        if p.returncode not in (0, 1):
            raise RuntimeError(f"shard {k}/{n} on {host}: pathdeform exited with "
                               f"{p.returncode}" + (f": {tail}" if tail else ""))
        if not os.path.isfile(os.path.join(out, "campaign.json")):
            raise RuntimeError(f"shard {k}/{n} on {host}: no campaign.json written")
        files = {}
        for root, _, names in os.walk(out):
            for name in names:
                if name == ".pathdeform.lock" or name.startswith("."):
                    continue
                path = os.path.join(root, name)
                with open(path, "rb") as f:
                    files[os.path.relpath(path, out)] = f.read()
        return {"shard": k, "host": host, "returncode": p.returncode, "seconds": seconds,
                "files": files}


def shard_dir(shards_root, k, n):
    return os.path.join(shards_root, f"{k}-of-{n}")


def write_shard(shards_root, n, result):
    d = shard_dir(shards_root, result["shard"], n)
    if os.path.isdir(d):
        shutil.rmtree(d)
    for rel, data in result["files"].items():
        path = os.path.join(d, rel)
        if os.path.isabs(rel) or os.path.normpath(rel).startswith(".."):
            raise RuntimeError(f"shard {result['shard']}/{n}: bad file name {rel!r}")
        os.makedirs(os.path.dirname(path), exist_ok=True)
        with open(path, "wb") as f:
            f.write(data)
    return d


def parse_arguments(argv):
    parser = argparse.ArgumentParser(
        prog="dask_campaign.py",
        description="Run `pathdeform campaign` as N shards on Dask distributed and merge them "
                    "into DIR/campaign.json (docs/reliability.md). Everything after `--` is "
                    "passed to `pathdeform campaign`; it must hold --out DIR.",
        usage="/usr/bin/python3 tools/dask_campaign.py (--local-workers K | --scheduler-file F) "
              "--shards N [options] -- CAMPAIGN_ARGS... --out DIR")
    where = parser.add_mutually_exclusive_group(required=True)
    where.add_argument("--local-workers", type=int, metavar="K",
                       help="start a LocalCluster of K single-threaded workers on 127.0.0.1")
    where.add_argument("--scheduler-file", metavar="F",
                       help="join the cluster whose scheduler wrote F")
    parser.add_argument("--shards", type=int, required=True, metavar="N",
                        help="number of shards (Dask tasks)")
    parser.add_argument("--retries", type=int, default=2, metavar="R",
                        help="retries of a failed shard before it is reported (default 2)")
    parser.add_argument("--shard-threads", type=int, default=1, metavar="T",
                        help="--threads of each shard, unless the campaign arguments give "
                             "--threads (default 1: one core per task)")
    parser.add_argument("--shard-timeout", type=float, default=None, metavar="S",
                        help="kill a shard's process after S seconds (an attempt that fails)")
    parser.add_argument("--pathdeform", metavar="EXE",
                        help="the pathdeform executable (default: $PATHDEFORM_BUILD/pathdeform "
                             "or build/pathdeform)")
    before, campaign_args = split_argv(argv)
    args = parser.parse_args(before)
    if campaign_args is None:
        parser.error("the campaign's arguments go after `--`, e.g. "
                     "-- --model all --count 200 --seed 5 --out DIR")
    if args.local_workers is not None and args.local_workers < 1:
        parser.error("--local-workers must be at least 1")
    if not 1 <= args.shards <= 100000:
        parser.error("--shards must be in [1, 100000]")
    if args.retries < 0:
        parser.error("--retries must be >= 0")
    if args.shard_threads < 0:
        parser.error("--shard-threads must be >= 0")
    return args, campaign_args


def main(argv):
    try:
        args, campaign_args = parse_arguments(argv)
        out, campaign_args = take_option(campaign_args, "--out", "-o")
        if not out:
            raise UsageError("the campaign's arguments need --out DIR")
        if has_option(campaign_args, "--shard"):
            raise UsageError("--shard is set by the driver; do not pass it")
        if not has_option(campaign_args, "--threads", "-j"):
            campaign_args += ["--threads", str(args.shard_threads)]
        if not has_option(campaign_args, "--quiet", "-q"):
            campaign_args.append("--quiet")
        exe = find_pathdeform(args.pathdeform)
        if args.scheduler_file and not os.path.isfile(args.scheduler_file):
            raise UsageError(f"no scheduler file {args.scheduler_file}")
    except UsageError as e:
        print(f"dask_campaign: {e}", file=sys.stderr)
        return EXIT_BAD_USAGE
    try:
        import dask  # noqa: F401
        from distributed import Client, LocalCluster, as_completed
    except ImportError as e:
        print(f"dask_campaign: Dask distributed is not importable by {sys.executable} ({e}); "
              "install python3-distributed and run with /usr/bin/python3", file=sys.stderr)
        return EXIT_BAD_USAGE

    n = args.shards
    out = os.path.abspath(out)
    shards_root = os.path.join(out, "shards")
    os.makedirs(shards_root, exist_ok=True)
    for name in os.listdir(shards_root):  # shards of an earlier run
        if re.fullmatch(r"[0-9]+-of-[0-9]+", name):
            shutil.rmtree(os.path.join(shards_root, name))

    started = time.monotonic()
    cluster = None
    if args.local_workers is not None:
        cluster = LocalCluster(n_workers=args.local_workers, threads_per_worker=1,
                               processes=True, host="127.0.0.1",
                               dashboard_address="127.0.0.1:0",
                               # a worker serves HTTP (/health, /metrics) even without a
                               # dashboard, on every interface unless told otherwise
                               worker_dashboard_address="127.0.0.1:0", silence_logs=40)
        client = Client(cluster)
        where = f"a LocalCluster of {args.local_workers} workers"
    else:
        client = Client(scheduler_file=args.scheduler_file)
        where = f"the cluster of {args.scheduler_file}"
    cluster_seconds = time.monotonic() - started
    workers = len(client.scheduler_info().get("workers", {}))
    print(f"dask_campaign: {n} shards on {where} ({workers} workers connected, "
          f"{cluster_seconds:.1f} s to connect)", file=sys.stderr)

    token = uuid.uuid4().hex[:8]
    futures = {}
    for k in range(1, n + 1):
        f = client.submit(run_shard, exe, campaign_args, k, n, args.shard_timeout,
                          key=f"pathdeform-shard-{k}-of-{n}-{token}", retries=args.retries,
                          pure=False)
        futures[f] = k
    failed, done = {}, []
    try:
        for f in as_completed(list(futures)):
            k = futures[f]
            if f.status == "finished":
                result = f.result()
                write_shard(shards_root, n, result)
                done.append({key: result[key] for key in ("shard", "host", "returncode",
                                                          "seconds")})
                print(f"dask_campaign: shard {k}/{n} done on {result['host']} in "
                      f"{result['seconds']:.1f} s (exit {result['returncode']}); "
                      f"{len(done)} of {n}", file=sys.stderr)
            else:
                try:
                    failed[k] = f"{type(f.exception()).__name__}: {f.exception()}"
                except Exception as e:  # cancelled: there is no exception to ask for
                    failed[k] = f"{f.status} ({type(e).__name__}: {e})"
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    shard_seconds = time.monotonic() - started - cluster_seconds

    timing = {"shards": n, "workers": workers, "cluster_seconds": cluster_seconds,
              "shard_phase_seconds": shard_seconds,
              "shard_runs": sorted(done, key=lambda d: d["shard"]),
              "failed": {str(k): v for k, v in sorted(failed.items())}}
    if failed:
        for k, why in sorted(failed.items()):
            print(f"dask_campaign: shard {k}/{n} failed after {args.retries + 1} attempts: "
                  f"{why}", file=sys.stderr)
        print(f"dask_campaign: {len(failed)} of {n} shards failed ("
              + ", ".join(f"{k}/{n}" for k in sorted(failed)) + "); nothing merged. The "
              f"others are in {shards_root}. To finish by hand, run the failed shards:",
              file=sys.stderr)
        for k in sorted(failed):
            print(f"  {exe} campaign " + " ".join(campaign_args) +
                  f" --shard {k}/{n} --out {shard_dir(shards_root, k, n)}", file=sys.stderr)
        print(f"and merge:\n  {exe} campaign-merge {shards_root}/*-of-{n} --out {out}",
              file=sys.stderr)
        write_timing(shards_root, timing)
        return EXIT_SHARDS_FAILED

    merge_started = time.monotonic()
    merge = subprocess.run([exe, "campaign-merge",
                            *[shard_dir(shards_root, k, n) for k in range(1, n + 1)],
                            "--out", out], stdin=subprocess.DEVNULL)
    timing["merge_seconds"] = time.monotonic() - merge_started
    timing["wall_seconds"] = time.monotonic() - started
    write_timing(shards_root, timing)
    if merge.returncode not in (0, 1):
        print(f"dask_campaign: pathdeform campaign-merge exited with {merge.returncode}",
              file=sys.stderr)
        return EXIT_SHARDS_FAILED
    runs = sorted(d["seconds"] for d in done)
    print(f"dask_campaign: {n} shards in {shard_seconds:.1f} s (each {runs[0]:.1f} to "
          f"{runs[-1]:.1f} s), merged in {timing['merge_seconds']:.1f} s; "
          f"{timing['wall_seconds']:.1f} s in all", file=sys.stderr)
    return merge.returncode


def write_timing(shards_root, timing):
    with open(os.path.join(shards_root, "dask_timing.json"), "w") as f:
        json.dump(timing, f, indent=2)
        f.write("\n")


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
