"""Relative links in the README and docs/ point at files (and headings) that exist, so a
moved or renamed page does not leave dead links behind."""

import pathlib
import re

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
PAGES = [ROOT / 'README.md', ROOT / 'bags' / 'README.md', *sorted((ROOT / 'docs').glob('*.md'))]
LINK = re.compile(r'\]\(([^)\s]+)\)')


def anchors(page: pathlib.Path) -> set[str]:
    """GitHub's heading anchors of a Markdown page: lower case, punctuation dropped,
    spaces to hyphens."""
    out = set()
    for line in page.read_text().splitlines():
        heading = re.match(r'#+\s+(.*)', line)
        if heading:
            out.add(re.sub(r'[^\w\- ]', '', heading.group(1).strip().lower()).replace(' ', '-'))
    return out


@pytest.mark.parametrize('page', PAGES, ids=lambda p: str(p.relative_to(ROOT)))
def test_relative_links_resolve(page):
    text = re.sub(r'```.*?```', '', page.read_text(), flags=re.S)   # not inside code
    dead = []
    for target in LINK.findall(text):
        if re.match(r'[a-z]+:', target):
            continue                                                  # http:, mailto:
        path, _, anchor = target.partition('#')
        resolved = (page.parent / path).resolve() if path else page
        if not resolved.exists():
            dead.append(target)
        elif anchor and resolved.suffix == '.md' and anchor not in anchors(resolved):
            dead.append(target)
    assert not dead, f'{page.relative_to(ROOT)}: dead links {dead}'
