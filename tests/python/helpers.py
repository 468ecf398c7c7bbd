"""Paths and the CLI for the Python tests (ctest sets the environment)."""
import os
import subprocess
import sys

SOURCE = os.environ.get("VISATEC_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
BINARY = os.environ.get("VISATEC_BINARY_DIR", os.path.join(SOURCE, "build"))
CLI = os.environ.get("VISATEC_CLI", os.path.join(BINARY, "bin", "visatec"))
HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)


def cli(*args):
    """Runs the visatec program: (exit code, stdout, stderr)."""
    done = subprocess.run([CLI, *args], capture_output=True, text=True, timeout=60)
    return done.returncode, done.stdout, done.stderr
