"""docs/interfaces.md (the contract and what fixture_msgs adds) stays in step with the
interface files of fixture_msgs: every field of every message and service block in the doc
is in the package's .msg/.srv file with the same type (and constants with the same value),
every field of every package file is in some block of the doc, and every interface the
doc names exists. Pure text: no rclpy, no build needed."""

import pathlib
import re

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
DOC = ROOT / 'docs' / 'interfaces.md'
PACKAGE = ROOT / 'fixture_msgs'

# A documented block starts with its name: ``# fixture_msgs/msg/WrenchBatch``.
BLOCK_NAME = re.compile(r'#\s*fixture_msgs/(msg|srv)/(\w+)\b')
FENCE = re.compile(r'^```[^\n]*\n(.*?)^```', re.M | re.S)


def _type(text: str) -> str:
    """A field type with the optional ``/msg/`` of a package-qualified name removed."""
    return text.replace('/msg/', '/')


def parse_interface(text: str) -> list[dict[tuple[str, str], str | None]]:
    """The sections of a .msg (one) or .srv (request, response) definition: per section a
    map (type, name) -> constant value (None for a field). Comments and blank lines are
    skipped; a default value after the name is ignored."""
    sections: list[dict[tuple[str, str], str | None]] = [{}]
    for raw in text.splitlines():
        line = raw.split('#', 1)[0].strip()
        if not line:
            continue
        if line == '---':
            sections.append({})
            continue
        if '=' in line:
            decl, value = (s.strip() for s in line.split('=', 1))
            type_, name = decl.split()
            sections[-1][(_type(type_), name)] = value
            continue
        parts = line.split()
        assert len(parts) >= 2, f'cannot parse the interface line {raw!r}'
        sections[-1][(_type(parts[0]), parts[1])] = None
    return sections


def doc_blocks() -> list[tuple[str, str, str]]:
    """(kind, name, body) of every interface block of docs/interfaces.md."""
    blocks = []
    for match in FENCE.finditer(DOC.read_text()):
        body = match.group(1)
        first = body.lstrip().splitlines()[0] if body.strip() else ''
        named = BLOCK_NAME.match(first)
        if named:
            blocks.append((named.group(1), named.group(2), body))
    return blocks


def package_files() -> dict[tuple[str, str], pathlib.Path]:
    return {(p.parent.name, p.stem): p
            for p in sorted(PACKAGE.glob('msg/*.msg')) + sorted(PACKAGE.glob('srv/*.srv'))}


def test_the_doc_has_interface_blocks():
    kinds = {kind for kind, _, _ in doc_blocks()}
    assert kinds == {'msg', 'srv'}, f'no message or no service block found in {DOC}'


@pytest.mark.parametrize('kind, name, body', doc_blocks(),
                         ids=lambda v: v if isinstance(v, str) and '\n' not in v else '')
def test_documented_fields_are_in_the_package(kind, name, body):
    path = PACKAGE / kind / f'{name}.{kind}'
    assert path.is_file(), f'docs/interfaces.md documents {kind}/{name}; {path} does not exist'
    documented = parse_interface(body)
    actual = parse_interface(path.read_text())
    assert len(documented) == len(actual), (
        f'{kind}/{name}: {len(documented)} sections in the doc, {len(actual)} in {path.name}')
    for section, (doc, real) in enumerate(zip(documented, actual, strict=True)):
        where = {0: 'request', 1: 'response'}[section] if kind == 'srv' else 'message'
        real_names = {n: t for t, n in real}
        for (type_, field), value in doc.items():
            assert field in real_names, f'{kind}/{name} {where}: no field {field!r} in {path}'
            assert real_names[field] == type_, (
                f'{kind}/{name}.{field}: {type_} in the doc, {real_names[field]} in {path}')
            assert real[(type_, field)] == value, (
                f'{kind}/{name}.{field}: constant {value} in the doc, '
                f'{real[(type_, field)]} in {path}')


def test_every_package_field_is_documented():
    blocks: dict[tuple[str, str], list[set]] = {}
    for kind, name, body in doc_blocks():
        sections = parse_interface(body)
        union = blocks.setdefault((kind, name), [set() for _ in sections])
        for seen, section in zip(union, sections, strict=True):
            seen.update(section)
    missing = []
    for (kind, name), path in package_files().items():
        if (kind, name) not in blocks:
            missing.append(f'{kind}/{name} (no block)')
            continue
        for seen, section in zip(blocks[(kind, name)], parse_interface(path.read_text()),
                                 strict=True):
            missing += [f'{kind}/{name}.{field}' for type_, field in section
                        if (type_, field) not in seen]
    assert not missing, f'not in docs/interfaces.md: {", ".join(missing)}'


def test_every_named_interface_exists():
    named = set(re.findall(r'fixture_msgs/(msg|srv)/(\w+)', DOC.read_text()))
    files = set(package_files())
    assert named, 'docs/interfaces.md names no fixture_msgs interface'
    assert named <= files, f'named in the doc but not in fixture_msgs: {sorted(named - files)}'


def test_parser_sees_fields_constants_and_sections():
    """The parser itself: a field, a constant, a default value, comments, a srv split."""
    text = ('# c\nuint8 STICK=0  # stick\nfloat64[] force  # [N]\nint32 n 5\n---\n'
            'bool success\n')
    request, response = parse_interface(text)
    assert request == {('uint8', 'STICK'): '0', ('float64[]', 'force'): None,
                       ('int32', 'n'): None}
    assert response == {('bool', 'success'): None}
