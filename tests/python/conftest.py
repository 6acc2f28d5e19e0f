"""Shared fixtures: the staygo executable of this build (STAYGO_BINARY, set by ctest) and a
runner for it, so every test compares the Python module with the CLI of the same build."""
import csv
import json
import os
import subprocess

import pytest

BINARY = os.environ.get("STAYGO_BINARY", "build/staygo")
SOURCE_DIR = os.environ.get("STAYGO_SOURCE_DIR", ".")


@pytest.fixture
def cli():
    def call(*args):
        done = subprocess.run([BINARY, *map(str, args)], capture_output=True, text=True)
        assert done.returncode == 0, done.stderr
        return done.stdout
    return call


@pytest.fixture
def cli_fails():
    def call(*args):
        done = subprocess.run([BINARY, *map(str, args)], capture_output=True, text=True)
        assert done.returncode == 2, (done.returncode, done.stderr)
        return done.stderr.strip().removeprefix("staygo: ")
    return call


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def read_json(path):
    with open(path) as f:
        return json.load(f)
