"""Shared helpers: the CLI binary (built by run.sh: cargo build --release) and
how to call it and read its files the way a user of the CLI would."""

import csv
import json
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[2]


def cli_path() -> Path:
    p = Path(os.environ.get("CAPSIM_BIN", REPO / "target" / "release" / "capsim"))
    if not p.is_file():
        pytest.fail(f"the CLI binary {p} is missing: run `cargo build --release` (run.sh does)")
    return p


@pytest.fixture(scope="session")
def cli():
    """Run the CLI; returns the CompletedProcess (text mode)."""
    exe = cli_path()

    def call(*args, check_codes=(0,)):
        r = subprocess.run([str(exe), *map(str, args)], capture_output=True, text=True, cwd=REPO)
        assert r.returncode in check_codes, f"capsim {' '.join(map(str, args))}: exit {r.returncode}\n{r.stderr}"
        return r

    return call


def read_csv(path: Path):
    """(header, rows of strings)."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


def float_column(rows, j) -> np.ndarray:
    """Column j parsed with Python's float(): exact for Rust's shortest round-trip output."""
    return np.array([float(r[j]) for r in rows], dtype=np.float64)


def same_bits(a: np.ndarray, b: np.ndarray) -> bool:
    """Bit-identical float64 arrays (also tells -0.0 from 0.0)."""
    a, b = np.ascontiguousarray(a, np.float64), np.ascontiguousarray(b, np.float64)
    return a.shape == b.shape and np.array_equal(a.view(np.uint64), b.view(np.uint64))


def read_json(path: Path):
    with open(path) as f:
        return json.load(f)


def cli_message(stderr: str) -> str:
    """The CLI's error line minus its `error: ` prefix."""
    lines = [l for l in stderr.splitlines() if l.startswith("error: ")]
    assert len(lines) == 1, stderr
    return lines[0][len("error: "):]
