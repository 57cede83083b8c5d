"""The `fixture-cell` command tree (fixture_nodes.cli): one subparser per command with its
real options, listed by group in `--help`, value checks at parse time."""

import pytest

from fixture_nodes.cli import build_parser, main

# Each command with an option that only its own parser declares.
COMMANDS = {
    'cell': {'demo': '--scenario', 'validate': '--tolerance', 'run': '--separate-processes'},
    'bags': {'play': '--as-fast-as-possible', 'record': '--discovery-period', 'synth': '--list'},
    'model': {'show': 'CONFIG', 'analyze': '--static-only', 'harmonic': '--rpm-range',
              'toolpath': '--level-depth', 'geometry': '--no-cache',
              'compliance': '--removed-fraction-step', 'mre': '--bag',
              'clamps': '--recorded-bag'},
    'studies': {'study': '--dask'},
}
ALL = {name: option for group in COMMANDS.values() for name, option in group.items()}


def grouped_listing(text: str) -> dict[str, list[str]]:
    """group title -> command names, from the '<title> (...):' blocks of the help."""
    groups, current = {}, None
    for line in text.splitlines():
        if line and not line.startswith(' ') and line.endswith('):') and ' (' in line:
            current = groups.setdefault(line.split(' (')[0], [])
        elif not line.strip():
            current = None
        elif current is not None and line.startswith('  ') and line[2] != ' ':
            current.append(line.split()[0])
    return groups


def test_help_lists_every_command_once_by_group_demo_first(capsys):
    assert main(['--help']) == 0
    text = capsys.readouterr().out
    assert text.startswith('usage: fixture-cell [-h] [--version] COMMAND ...')
    groups = grouped_listing(text)
    assert list(groups) == ['cell', 'bags', 'model', 'studies']
    assert {g: sorted(names) for g, names in groups.items()} == {
        g: sorted(names) for g, names in COMMANDS.items()}
    assert groups['cell'][0] == 'demo'
    assert groups['model'][:3] == ['show', 'analyze', 'harmonic']
    assert text.index('  demo ') < min(text.index(f'  {n} ') for n in ALL if n != 'demo')
    # The listing is the tree: every subparser is listed, nothing else.
    sub = next(a for a in build_parser()._actions if a.dest == 'command')
    assert sorted(sub.choices) == sorted(ALL)


@pytest.mark.parametrize('name', sorted(ALL))
def test_every_command_has_its_own_help(name, capsys):
    assert main([name, '--help']) == 0
    out = capsys.readouterr().out
    assert out.startswith(f'usage: fixture-cell {name} ')
    assert ALL[name] in out
    # From the tree itself, not from a second parser behind it.
    sub = next(a for a in build_parser()._actions if a.dest == 'command')
    assert ALL[name] in sub.choices[name].format_help()


def test_unusable_values_exit_2_with_the_option_named(capsys):
    assert main(['play', 'some.mcap', '--rate', '0']) == 2
    err = capsys.readouterr().err.splitlines()
    assert err[0].startswith('usage: fixture-cell play ')
    assert err[-1] == 'fixture-cell play: error: --rate must be finite and > 0, got 0.0'
    assert main(['play', 'some.mcap', '--start-offset', 'nan']) == 2
    assert 'error: --start-offset must be finite and >= 0, got nan' in capsys.readouterr().err
    assert main(['record', '--topics', '/x', '--duration', '-1']) == 2
    assert 'error: --duration must be finite and > 0' in capsys.readouterr().err
    assert main(['clamps', 'some.yaml', '--mu-factor', 'inf']) == 2
    assert 'error: --mu-factor must be finite and > 0, got inf' in capsys.readouterr().err
    assert main(['nonesuch']) == 2
    assert "invalid choice: 'nonesuch'" in capsys.readouterr().err
    assert main([]) == 2
    assert main(['--version']) == 0
