#!/usr/bin/env python3
"""staygo sweep from the command line, as a user runs it:

- every kind of grid error exits 2 with one line naming the file, line and key, and does no
  work (the output folder is not even created);
- a grid run unsharded and in 3 shards (one process each), merged: identical bytes;
- a shard killed part-way (between its 10 % and 20 % progress lines) leaves nothing counted as
  done, only its temporary: merge names it (exit 1), a rerun of it removes the temporary (and no
  other host's, live process's or shard's) and completes, complete shards are skipped untouched,
  and the merge equals the unsharded run.

usage: cli_sweep_test.py STAYGO_BINARY
"""
import array
import fcntl
import os
import re
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import termios
import time

STAYGO = os.path.abspath(sys.argv[1])
FAILURES = []


def check(condition, what):
    if not condition:
        FAILURES.append(what)
        print("FAIL:", what)


def run(*args, **kw):
    return subprocess.run([STAYGO, *args], capture_output=True, text=True, **kw)


def read(path):
    with open(path, "rb") as f:
        return f.read()


SMALL = """[sweep]
traces = 2
days = 8
metrics = ["mean_ri", "median_ri", "worst_ri", "gain", "resets"]
baseline = "wait"
[axes]
proc_time_s = [6, 10]
WPNAV_SPEED = { from = 300, to = 500, step = 100 }
policy = ["learned", "go"]
"""

# (grid text, the line and key the one-line message must start with after the file name)
BAD = [
    ("[axes]\nproc_tme_s = [1, 2]\n", ":2: axes.proc_tme_s: unknown setting"),
    ("[axes]\nproc_time_s = [6, -1]\n", ":2: axes.proc_time_s: -1 is outside"),
    ("[axes]\n\nmemory = [\"12\", 0]\n", ":3: axes.memory: 0 is outside"),
    ("[axes]\nWPNAV_SPEED = { from = 1, to = 9, step = -1 }\n", ":2: axes.WPNAV_SPEED: step"),
    ("[axes]\npolicy = [\"learned\", \"lerned\"]\n", ":2: axes.policy: "),
    ("[axes]\nplan = [\"paper\", \"no-such-plan.csv\"]\n", ":2: axes.plan: "),
    ("[axes]\nworld = [\"stable\", \"no-such-world\"]\n", ":2: axes.world: "),
    ("[sweep]\ndayz = 3\n", ":2: sweep.dayz: unknown key"),
    ("[sweep]\ntraces = 1.5\n", ":2: sweep.traces: "),
    ("[sweep]\nmetrics = [\"gain\"]\n", ":2: sweep.metrics: gain needs sweep.baseline"),
    ("[sweep]\nzip = [[\"proc_time_s\", \"memory\"]]\n[axes]\nproc_time_s = [1, 2]\nmemory = [1, 2, 3]\n",
     ":2: sweep.zip: "),
    ("[sweep]\nheatmaps = [[\"proc_time_s\", \"nope\"]]\n[axes]\nproc_time_s = [1, 2]\n",
     ":2: sweep.heatmaps: nope is not an axis"),
    ("[sweeps]\n", ":1: sweeps: unknown section"),
    ("[axes]\nproc_time_s = [6, \n", ":2: "),
]


def main():
    tmp = tempfile.mkdtemp(prefix="staygo_cli_sweep_")
    try:
        # Grid errors: exit 2, one line, file:line: key, no folder made.
        for i, (text, want) in enumerate(BAD):
            grid = os.path.join(tmp, f"bad{i}.toml")
            with open(grid, "w") as f:
                f.write(text)
            out = os.path.join(tmp, f"bad_out{i}")
            r = run("sweep", grid, "--out", out)
            lines = r.stderr.strip().splitlines()
            check(r.returncode == 2, f"{want}: exit {r.returncode}, want 2")
            check(len(lines) == 1, f"{want}: {len(lines)} lines on stderr: {r.stderr!r}")
            check(r.stderr.startswith(f"staygo: {grid}{want}"), f"got {r.stderr!r}, want {grid}{want}")
            check(not os.path.exists(out), f"{want}: the output folder was created")
        # Option errors: exit 2.
        grid = os.path.join(tmp, "small.toml")
        with open(grid, "w") as f:
            f.write(SMALL)
        for shard in ["3/3", "1", "a/b"]:
            r = run("sweep", grid, "--out", os.path.join(tmp, "x"), "--shard", shard)
            check(r.returncode == 2 and r.stderr.startswith("staygo: --shard"), f"--shard {shard}: {r.stderr!r}")
        env = {k: v for k, v in os.environ.items() if not k.startswith("SLURM_")}
        r = run("sweep", grid, "--out", os.path.join(tmp, "x"), "--shard", "auto", env=env)
        check(r.returncode == 2 and "SLURM_ARRAY_TASK_ID" in r.stderr, f"--shard auto outside Slurm: {r.stderr!r}")
        env.update(SLURM_ARRAY_TASK_ID="1", SLURM_ARRAY_TASK_MIN="0", SLURM_ARRAY_TASK_MAX="2",
                   SLURM_ARRAY_TASK_COUNT="3")
        auto_dir = os.path.join(tmp, "auto")
        r = run("sweep", grid, "--out", auto_dir, "--shard", "auto", env=env)
        check(r.returncode == 0 and os.path.exists(os.path.join(auto_dir, "shards", "shard-1-of-3.tsv")),
              f"--shard auto as Slurm task 1 of 0-2: {r.stderr!r}")

        # Unsharded against 3 shards, one process each.
        one = os.path.join(tmp, "one")
        r = run("sweep", grid, "--out", one, "--jobs", "2")
        check(r.returncode == 0, f"unsharded: {r.stderr}")
        three = os.path.join(tmp, "three")
        procs = [subprocess.Popen([STAYGO, "sweep", grid, "--out", three, "--shard", f"{i}/3", "--jobs", "1"],
                                  stdout=subprocess.PIPE, stderr=subprocess.PIPE) for i in range(3)]
        for p in procs:
            p.communicate()
            check(p.returncode == 0, "a shard failed")
        r = run("sweep", "merge", three)
        check(r.returncode == 0, f"merge: {r.stderr}")
        figures = sorted(os.listdir(os.path.join(one, "figures")))
        check(figures == sorted(os.listdir(os.path.join(three, "figures"))), "the figures differ")
        want = [f"{n}.{e}" for n in ["line_WPNAV_SPEED", "line_policy", "line_proc_time_s"]
                for e in ["dat", "gp", "svg"]]
        check(figures == want, f"figures: {figures}")
        for name in ["sweep.csv", "sweep.json"] + [os.path.join("figures", f) for f in figures]:
            check(read(os.path.join(one, name)) == read(os.path.join(three, name)), f"{name} differs")
        rows = read(os.path.join(one, "sweep.csv")).decode().splitlines()
        check(len(rows) == 13 and rows[0] == "cell,proc_time_s,WPNAV_SPEED,policy,mean_ri,median_ri,worst_ri,gain,resets",
              f"sweep.csv: {rows[:2]}")

        # A shard killed part-way. It must not be able to finish before the kill, whatever the
        # scheduler does, so its stderr is a pipe left with room for one progress line only:
        # the shard writes its 10 % line, then blocks writing its 20 % line (a blocking write
        # of at most PIPE_BUF bytes waits until all of it fits), and it writes its 100 % line
        # before it commits its file. The test waits until the 10 % line is in the pipe
        # (FIONREAD, nothing read), so the kill lands between 10 % and 20 %, every run.
        kill_grid = os.path.join(tmp, "kill.toml")
        with open(kill_grid, "w") as f:
            f.write("[sweep]\ntraces = 16\ndays = 41\nmetrics = [\"mean_ri\", \"worst_ri\"]\n"
                    "[axes]\nproc_time_s = { from = 2, to = 31, step = 1 }\nmemory = [8, 16]\n")
        whole = os.path.join(tmp, "kill_whole")
        r = run("sweep", kill_grid, "--out", whole, "--jobs", "2", "--quiet", "--no-figures")
        check(r.returncode == 0, f"unsharded kill grid: {r.stderr}")
        split = os.path.join(tmp, "kill_split")
        read_end, write_end = os.pipe()
        fcntl.fcntl(write_end, fcntl.F_SETPIPE_SZ, 4096)
        # Room for one line of at most 60 bytes, not for two of at least 31 each.
        filler = fcntl.fcntl(write_end, fcntl.F_GETPIPE_SZ) - 60
        os.write(write_end, b"#" * filler)
        p = subprocess.Popen([STAYGO, "sweep", kill_grid, "--out", split, "--shard", "1/2", "--jobs", "1"],
                             stdout=subprocess.DEVNULL, stderr=write_end)
        os.close(write_end)
        waiting = array.array("i", [0])
        while p.poll() is None:
            fcntl.ioctl(read_end, termios.FIONREAD, waiting)
            if waiting[0] > filler:
                break
            time.sleep(0.01)  # how soon the line is seen, never whether the kill is in time
        check(p.poll() is None, f"the shard ended before it was killed ({p.returncode})")
        p.send_signal(signal.SIGKILL)
        p.wait()
        with os.fdopen(read_end, "rb") as f:
            first = f.read()[filler:].decode()
        check(p.returncode == -signal.SIGKILL, f"the shard was not killed ({p.returncode})")
        check(first.startswith("staygo sweep: shard 1/2: 10%") and first.count("\n") == 1,
              f"written before the kill: {first!r}")
        check(not os.path.exists(os.path.join(split, "shards", "shard-1-of-2.tsv")),
              "a killed shard left its result file")
        # What it leaves is its temporary, named with this host and its (now dead) pid.
        shards = os.path.join(split, "shards")
        host = re.sub(r"[^A-Za-z0-9._-]", "_", socket.gethostname())
        dead = p.pid

        def temporary(shard, host, pid, k=0):
            return os.path.join(shards, f".shard-{shard}-of-2.tsv.{host}.{pid}-{k}.tmp")

        left = os.listdir(shards)
        check(len(left) == 1 and re.fullmatch(rf"\.shard-1-of-2\.tsv\.{re.escape(host)}\.{dead}-\d+\.tmp",
                                              left[0]), f"after the kill, shards/ holds {left}")
        r = run("sweep", kill_grid, "--out", split, "--shard", "0/2", "--quiet")
        check(r.returncode == 0, f"shard 0/2: {r.stderr}")
        r = run("sweep", "merge", split, "--no-figures")
        check(r.returncode == 1 and "shard 1/2 missing" in r.stderr and len(r.stderr.splitlines()) == 1,
              f"merge before the rerun: {r.returncode} {r.stderr!r}")
        check(not os.path.exists(os.path.join(split, "sweep.csv")), "merge wrote with a shard missing")
        shard0 = os.path.join(split, "shards", "shard-0-of-2.tsv")
        before = os.stat(shard0)
        # A temporary of shard 0 by a dead process of this host: even a skipped rerun removes it.
        open(temporary(0, host, dead), "w").close()
        r = run("sweep", kill_grid, "--out", split, "--shard", "0/2")
        check(r.returncode == 0 and "already complete" in r.stdout, f"rerun of a complete shard: {r.stdout!r}")
        check("removed 1 temporary left by a killed run" in r.stdout, f"rerun of shard 0: {r.stdout!r}")
        check(not os.path.exists(temporary(0, host, dead)), "a dead process's temporary of shard 0 is left")
        after = os.stat(shard0)
        check((before.st_ino, before.st_mtime_ns) == (after.st_ino, after.st_mtime_ns),
              "a complete shard was rewritten")
        # The rerun of the killed shard removes its temporary and nothing that may be in use:
        # another node's (its process cannot be seen from here), a live process's (this test's
        # pid), another shard's.
        kept = [temporary(1, "other-node", dead), temporary(1, host, os.getpid()), temporary(0, host, dead, 1)]
        for name in kept:
            open(name, "w").close()
        r = run("sweep", kill_grid, "--out", split, "--shard", "1/2")
        check(r.returncode == 0, f"rerun of the killed shard: {r.stderr}")
        check("removed 1 temporary left by a killed run" in r.stdout, f"rerun of shard 1: {r.stdout!r}")
        want = sorted([os.path.basename(n) for n in kept] + ["shard-0-of-2.tsv", "shard-1-of-2.tsv"])
        check(sorted(os.listdir(shards)) == want, f"after the rerun, shards/ holds {sorted(os.listdir(shards))}")
        r = run("sweep", "merge", split, "--no-figures")
        check(r.returncode == 0, f"merge after the rerun: {r.stderr}")
        for name in ["sweep.csv", "sweep.json"]:
            check(read(os.path.join(whole, name)) == read(os.path.join(split, name)),
                  f"{name} after kill and rerun differs from the unsharded run")
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    if FAILURES:
        print(f"{len(FAILURES)} failures")
        return 1
    print("ok")
    return 0


if __name__ == "__main__":
    sys.exit(main())
