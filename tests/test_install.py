"""A normal (non-symlink) colcon install of fixture_nodes, as a ROS user builds it: the
demo and the bag player run from the install, in a directory that is not the checkout,
with everything they use by default found in the share directory (ament index)."""

import os
import shutil
import subprocess

import pytest

from conftest import ROOT

pytestmark = pytest.mark.ros


@pytest.fixture(scope='module')
def install(tmp_path_factory):
    """fixture_nodes built without --symlink-install into a temporary workspace, over the
    checkout's ros_ws install (fixture_msgs, tf2_msgs)."""
    ws = tmp_path_factory.mktemp('ws')
    (ws / 'src').mkdir()
    (ws / 'src' / 'fixture_nodes').symlink_to(ROOT / 'fixture_nodes')
    run = subprocess.run(['colcon', '--log-base', 'log', 'build', '--base-paths', 'src',
                          '--event-handlers', 'console_cohesion-', 'status-'],
                         cwd=ws, capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, run.stdout[-3000:] + run.stderr[-3000:]
    prefix = ws / 'install' / 'fixture_nodes'
    assert not (prefix / 'lib').is_symlink()
    share = prefix / 'share' / 'fixture_nodes'
    for needed in ('config/cell_params.yaml', 'bags/clamp-drop', 'bags/clamp-drop.yaml',
                   'layouts/fixture_cell.rviz', 'layouts/fixture_cell.foxglove.json',
                   'launch/cell.launch.py'):
        assert (share / needed).exists(), needed
    env = dict(os.environ)
    (site,) = (prefix / 'lib').glob('python3*/site-packages')
    _copy_compiled_kernels(ROOT / 'fixture_nodes' / 'fixture_nodes', site / 'fixture_nodes')
    env['PYTHONPATH'] = f'{site}{os.pathsep}{env.get("PYTHONPATH", "")}'
    env['AMENT_PREFIX_PATH'] = f'{prefix}{os.pathsep}{env.get("AMENT_PREFIX_PATH", "")}'
    env['FIXTURE_CELL_CACHE'] = str(ws / 'cache')
    return prefix, env, tmp_path_factory.mktemp('elsewhere')


def _copy_compiled_kernels(src, dst):
    """numba's cache of the checkout's kernels (compiled once per session by conftest)
    beside the installed modules, as a first run from the install leaves it: numba keys it
    on the module's source (its hash), which the install copies unchanged, so the demo
    loads the kernels instead of compiling them again (6 s of CPU, the same machine code);
    an entry whose source differs would be ignored and compiled."""
    for cached in src.rglob('__pycache__/*.nb[ci]'):
        target = dst / cached.relative_to(src)
        if target.parent.parent.is_dir():
            target.parent.mkdir(exist_ok=True)
            shutil.copy2(cached, target)


def test_demo_runs_from_the_install(install):
    prefix, env, cwd = install
    exe = prefix / 'lib' / 'fixture_nodes' / 'fixture-cell'
    probe = subprocess.run(['python', '-c', 'import fixture_nodes.resources as r; '
                            'print(r.__file__, r.source_checkout())'], cwd=cwd, env=env,
                           capture_output=True, text=True)
    assert str(prefix) in probe.stdout and probe.stdout.split()[-1] == 'False', probe.stdout
    run = subprocess.run([str(exe), 'demo', '--out', 'demo'], cwd=cwd, env=env,
                         capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, run.stdout[-2000:] + run.stderr[-2000:]
    assert 'agrees with the ground truth' in run.stdout
    assert str(prefix / 'share' / 'fixture_nodes' / 'layouts') in run.stdout
    assert list((cwd / 'demo' / 'outputs').glob('*.mcap'))
    assert (cwd / 'demo' / 'view.png').is_file()


def test_bag_player_takes_ros_arguments_from_the_install(install):
    from fixture_nodes.ros.graph import private_domain
    prefix, env, cwd = install
    exe = prefix / 'lib' / 'fixture_nodes' / 'bag_player'
    bag = prefix / 'share' / 'fixture_nodes' / 'bags' / 'clamp-drop'
    with private_domain() as domain:
        env = {**env, 'ROS_DOMAIN_ID': str(domain)}
        run = subprocess.run([str(exe), str(bag), '--as-fast-as-possible', '--no-clock',
                              '--duration', '0.2', '--ros-args', '-p', 'use_sim_time:=false',
                              '--log-level', 'warn'], cwd=cwd, env=env, capture_output=True,
                             text=True, timeout=300)
    assert run.returncode == 0, run.stdout[-2000:] + run.stderr[-2000:]


def test_node_executables_are_installed(install):
    prefix, _, _ = install
    for name in ('geometry_node', 'dynamics_node', 'stability_node', 'accel_monitor_node',
                 'view_node', 'clamp_planner_node', 'bag_player', 'fixture-cell'):
        assert os.access(prefix / 'lib' / 'fixture_nodes' / name, os.X_OK), name
