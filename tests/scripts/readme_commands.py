#!/usr/bin/env python3
"""Runs every staygo command of README.md, as ns-3 runs its examples, so the README and the
program cannot drift apart.

Usage: readme_commands.py SOURCE_DIR BUILD_DIR

The commands are the lines of the README's ```sh blocks that run ./build/staygo (in the first
block, the part of each line from ./build/staygo on: the install, build and ctest commands
around it are what CI runs, not a test's business). Each runs with bash, in a scratch folder
where examples/ and config/ are the repository's and build/ is BUILD_DIR, and must exit 0. So
that the test runs beside others (and other checkouts) on one machine, /tmp/ is replaced by the
scratch folder and the TCP port 5760 by a free one. A line ending in '&' starts a background
process (the emulated vehicle); the next command waits for its first line of output, and it is
stopped at the end. Every command of the README's command table must be among those run.
"""
import os
import re
import shutil
import signal
import socket
import subprocess
import sys
import tempfile


def sh_blocks(text):
    return re.findall(r"^```sh\n(.*?)^```", text, flags=re.M | re.S)


def readme_commands(text):
    blocks = sh_blocks(text)
    commands = []
    for i, block in enumerate(blocks):
        for line in block.splitlines():
            line = line.strip()
            if "./build/staygo" not in line:
                continue
            if i == 0:
                line = line[line.index("./build/staygo"):]
            commands.append(line)
    return commands


def table_commands(text):
    """The subcommands the README's command table documents: `staygo NAME ...` in a row."""
    names = set()
    for row in re.findall(r"^\| `staygo ([a-z]+)[^|]*\|", text, flags=re.M):
        names.add(row)
    # Rows listing several commands: `staygo record ...` / `history ...` / `export ...`.
    for row in re.findall(r"^\| `staygo [^|]*\|", text, flags=re.M):
        names.update(re.findall(r"/ `(?:staygo )?([a-z]+) ", row))
    return names


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def main():
    source, build = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    with open(os.path.join(source, "README.md"), encoding="utf-8") as f:
        text = f.read()
    commands = readme_commands(text)
    if not commands:
        print("README.md: no ./build/staygo command in its sh blocks")
        return 1
    run_names = {m.group(1) for c in commands for m in re.finditer(r"\./build/staygo ([a-z]+)", c)}
    missing = sorted(table_commands(text) - run_names)
    if missing:
        print(f"README.md: the command table documents {missing}, but no sh block runs them")
        return 1

    work = tempfile.mkdtemp(prefix="staygo_readme_")
    background = []
    failures = 0
    try:
        for name in ("examples", "config"):
            os.symlink(os.path.join(source, name), os.path.join(work, name))
        os.symlink(build, os.path.join(work, "build"))
        port = str(free_port())
        for command in commands:
            line = command.replace("/tmp/", work + "/").replace(":5760", ":" + port)
            if line.endswith("&"):
                p = subprocess.Popen(["bash", "-c", "exec " + line[:-1]], cwd=work,
                                     stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                     text=True, start_new_session=True)
                background.append(p)
                first = p.stdout.readline()
                if not first:
                    print(f"FAIL {command}\n  printed nothing and exited {p.wait()}")
                    failures += 1
                else:
                    print(f"ok   {command}\n  {first.strip()}")
                continue
            r = subprocess.run(["bash", "-c", line], cwd=work, capture_output=True, text=True,
                               timeout=600)
            if r.returncode != 0:
                failures += 1
                print(f"FAIL {command}\n  exit status {r.returncode}\n{r.stdout[-2000:]}"
                      f"{r.stderr[-2000:]}")
            else:
                print(f"ok   {command}")
    finally:
        for p in background:
            if p.poll() is None:
                os.killpg(p.pid, signal.SIGTERM)
            p.wait()
        shutil.rmtree(work, ignore_errors=True)
    print(f"{len(commands) - failures} of {len(commands)} README commands ran")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
