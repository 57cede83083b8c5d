"""Every docs/examples/*.py runs to completion (scikit-fem style: the examples of the
documentation are tests). Each example asserts its own physical checks, so a non-zero
exit is a broken example or a broken library; each runs in a fresh interpreter, from a
scratch directory, so that it depends on neither this process nor the working directory."""

import pathlib
import re
import subprocess
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
EXAMPLES = sorted((ROOT / 'docs' / 'examples').glob('*.py'))


def test_there_are_examples():
    assert len(EXAMPLES) >= 3, f'expected at least 3 examples in {ROOT / "docs" / "examples"}'


@pytest.mark.parametrize('example', EXAMPLES, ids=lambda p: p.stem)
def test_example_runs(example, tmp_path):
    result = subprocess.run([sys.executable, str(example)], cwd=tmp_path, capture_output=True,
                            text=True, timeout=300)
    assert result.returncode == 0, (
        f'{example.name} exited with {result.returncode}\n{result.stdout}\n{result.stderr}')
    assert result.stdout.strip(), f'{example.name} printed nothing'
    assert not re.search(r'\bnan\b', result.stdout, re.I), (
        f'{example.name} printed a NaN:\n{result.stdout}')
