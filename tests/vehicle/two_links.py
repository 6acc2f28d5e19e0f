"""What the two-link tests share (ground_station_test.py, operator_mission_test.py): their
arguments and node-mavlink, their failures, and `staygo vehicle` on two loopback links."""
import os
import subprocess
import sys


class Checks:
    def __init__(self, name):
        self.name = name
        self.failures = []
        if len(sys.argv) < 3:
            sys.exit(f"usage: {name}.py STAYGO SOURCE_DIR")
        self.staygo, self.source = sys.argv[1], sys.argv[2]
        self.node_dir = os.path.join(self.source, "tests", "mavlink", "node")
        if not os.path.isdir(os.path.join(self.node_dir, "node_modules", "node-mavlink")):
            sys.exit(f"{name}: node-mavlink is missing: run scripts/install-deps.sh")

    def check(self, ok, what):
        if not ok:
            self.failures.append(what)
            print("FAIL:", what, file=sys.stderr)

    def exit_on_failures(self):
        if self.failures:
            print(f"{self.name}: {len(self.failures)} failure(s)", file=sys.stderr)
            sys.exit(1)


def start_vehicle(staygo, extra=()):
    """`staygo vehicle` listening on two loopback TCP ports: (process, [url A, url B])."""
    vehicle = subprocess.Popen([staygo, "vehicle", "--listen", "tcp:127.0.0.1:0", "--listen",
                                "tcp:127.0.0.1:0", *extra], stdout=subprocess.PIPE, text=True)
    urls = []
    for _ in range(2):
        line = vehicle.stdout.readline()
        at = line.find("tcp:")
        urls.append(line[at:line.find(" ", at)])
    return vehicle, urls
