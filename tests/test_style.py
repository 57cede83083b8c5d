"""The code base is ruff-clean (line length 99, single quotes; settings in pyproject.toml)."""

import shutil
import subprocess

from conftest import ROOT


def test_ruff_clean():
    ruff = shutil.which('ruff')
    assert ruff, 'ruff is not installed (requirements/python.txt)'
    result = subprocess.run([ruff, 'check', '--no-cache', str(ROOT)], capture_output=True,
                            text=True, cwd=ROOT, timeout=120)
    assert result.returncode == 0, result.stdout + result.stderr
