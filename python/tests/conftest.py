"""Fixtures: the project's CLI binary and the Rust reference values (both built by cargo)."""
import json
import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


def _target_dir() -> pathlib.Path:
    return pathlib.Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))


@pytest.fixture(scope="session")
def cli() -> str:
    """The `ta40-calib` binary (TA40_CALIB, else target/debug/ta40-calib built by cargo)."""
    path = os.environ.get("TA40_CALIB") or str(_target_dir() / "debug" / "ta40-calib")
    if not os.path.exists(path):
        subprocess.run(["cargo", "build", "-q", "-p", "ta40-calib"], cwd=ROOT, check=True)
    return path


@pytest.fixture(scope="session")
def reference() -> list:
    """FK and J_e of the Rust functions at seeded configurations, shortest round-trip digits."""
    out = subprocess.run(
        ["cargo", "run", "-q", "-p", "ta40-model", "--example", "fk_reference", "--", "16"],
        cwd=ROOT,
        check=True,
        capture_output=True,
        text=True,
    ).stdout
    return json.loads(out)
