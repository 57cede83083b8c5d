"""The code base is ruff-clean (line length 99, single quotes) and the model library and
analysis pass mypy (settings of both in pyproject.toml); `make lint` runs the same two."""

import shutil
import subprocess

from conftest import ROOT


def test_ruff_clean():
    ruff = shutil.which('ruff')
    assert ruff, 'ruff is not installed (requirements/python.txt)'
    result = subprocess.run([ruff, 'check', '--no-cache', str(ROOT)], capture_output=True,
                            text=True, cwd=ROOT, timeout=120)
    assert result.returncode == 0, result.stdout + result.stderr


def test_mypy_clean():
    mypy = shutil.which('mypy')
    assert mypy, 'mypy is not installed (requirements/python.txt)'
    # The files and options are [tool.mypy]'s; the cache (.mypy_cache) makes a rerun fast.
    result = subprocess.run([mypy], capture_output=True, text=True, cwd=ROOT, timeout=300)
    assert result.returncode == 0, result.stdout + result.stderr
    assert 'Success: no issues found' in result.stdout, result.stdout
