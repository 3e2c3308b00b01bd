"""Shared paths of the pytest suite: the repository, its fixtures and the CLI binary."""

import os
import pathlib

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[3]
FIXTURES = ROOT / "crates" / "opspace" / "tests" / "fixtures"
PANDA_URDF = ROOT / "assets" / "robots" / "panda" / "panda.urdf"


@pytest.fixture(scope="session")
def cli() -> pathlib.Path:
    """The `opspace` binary the package's numbers are checked against."""
    path = pathlib.Path(os.environ.get("OPSPACE_CLI", ROOT / "target" / "release" / "opspace"))
    if not path.exists():
        pytest.fail(f"the opspace CLI is not built at {path} (cargo build --release -p opspace-cli)")
    return path
