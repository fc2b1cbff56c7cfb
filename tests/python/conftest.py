"""Shared fixtures of the Python binding tests: the C++ reference program's records."""
import os
import subprocess

import pytest


def reference_records(what):
    """Runs python_reference <what> and returns its lines split into fields, by record kind."""
    program = os.environ.get("ACTIVESENSE_PYTHON_REFERENCE")
    if not program:
        pytest.fail("ACTIVESENSE_PYTHON_REFERENCE is not set (run the tests through ctest)")
    output = subprocess.run([program, what], check=True, capture_output=True, text=True).stdout
    records = {}
    for line in output.splitlines():
        kind, *fields = line.split()
        records.setdefault(kind, []).append(fields)
    return records


def data_dir():
    """The real data folder, or None when the build found none."""
    path = os.environ.get("ACTIVESENSE_DATA_DIR", "")
    return path if path and os.path.isdir(path) else None
