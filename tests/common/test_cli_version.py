"""`medgest --version`: the package's version, from its metadata or else from pyproject.toml."""

from __future__ import annotations

import importlib.metadata
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

from apps import cli

PYPROJECT_VERSION = tomllib.loads((Path(__file__).resolve().parents[2] / "pyproject.toml").read_text())["project"][
    "version"
]


def test_version_flag_prints_the_package_version(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as exc:
        cli.main(["--version"])
    assert exc.value.code == 0
    assert capsys.readouterr().out.strip() == f"medgest {importlib.metadata.version('medgest')}"


def test_installed_version_matches_pyproject() -> None:
    assert cli.version() == PYPROJECT_VERSION


def test_version_falls_back_to_pyproject(monkeypatch: pytest.MonkeyPatch) -> None:
    def missing(name: str) -> str:
        raise importlib.metadata.PackageNotFoundError(name)

    monkeypatch.setattr(importlib.metadata, "version", missing)
    assert cli.version() == PYPROJECT_VERSION


def test_console_script_prints_the_version() -> None:
    res = subprocess.run(
        [sys.executable, "-m", "apps", "--version"], capture_output=True, text=True, timeout=120, check=False
    )
    assert res.returncode == 0, res.stderr
    assert res.stdout.strip() == f"medgest {PYPROJECT_VERSION}"
