"""Shared fixtures. rclpy tests run in-process, each with a private Context.

The test directories mirror the package (tests/model/mechanics/ holds the tests of
fixture_nodes.model.mechanics, ...). Each has an __init__.py, so that test modules of the
same name in different directories do not collide; tests/ itself is not a package and is on
sys.path, so that every test module imports this conftest, msgsamples and lightcut by name.
"""

import contextlib
import os
import pathlib
import shutil
import time

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]
CONFIG_DIR = ROOT / 'fixture_nodes' / 'config'
# Test directories all of whose tests need rclpy and the built fixture_msgs (ros_ws/): their
# tests are marked `ros` here, and so is every test that takes the ros_context fixture. A
# ROS test elsewhere carries the mark itself. `pytest -m 'not ros'` runs the pure rest.
ROS_DIRS = ('bag', 'cell', 'nodes', 'ros')

_GRAPH = contextlib.ExitStack()


# FE compliance and geometry schedules that many tests share (replays at MRE5, the thesis
# examples, the truth checks), keyed by geometry, options and cache version: copied into
# the suite's disk cache when missing, so that a fresh clone does not solve them once per
# worker (about 3 of its 6 minutes). The FE and geometry tests themselves solve into their
# own empty caches. Regenerate: rm -r tests/data/cache; FIXTURE_CELL_CACHE=$PWD/tests/data/
# cache make test.
SHARED_CACHE = pathlib.Path(__file__).parent / 'data' / 'cache'


def _seed_cache():
    from fixture_nodes.model.machining.geometry import cache_root
    root = cache_root()
    if root.resolve() == SHARED_CACHE.resolve():
        return
    root.mkdir(parents=True, exist_ok=True)
    for src in SHARED_CACHE.glob('*.npz'):
        dst = root / src.name
        if not dst.exists():
            tmp = dst.with_suffix(f'.{os.getpid()}.tmp')    # the other workers copy too
            shutil.copyfile(src, tmp)
            os.replace(tmp, dst)


def pytest_configure(config):
    """The in-process rclpy tests on a private graph: a domain id held (lock file) for the
    whole session, so that no other test run, replay or live cell on this machine shares
    it (each replay takes one more of its own), and discovery on this host only. The
    shared disk cache seeded (SHARED_CACHE)."""
    from fixture_nodes.ros.graph import private_domain
    os.environ['ROS_DOMAIN_ID'] = str(_GRAPH.enter_context(private_domain()))
    _seed_cache()
    if not hasattr(config, 'workerinput'):
        _compile_kernels()


def _compile_kernels():
    """Compile the numba kernels once, in the process that starts the test workers: on a
    fresh clone every worker (and every subprocess started before the machine code is
    cached) would compile them itself, about 10 s of CPU each. A no-op once cached."""
    from fixture_nodes.analysis import accel_kernels
    from fixture_nodes.model.config import load_config
    from fixture_nodes.model.mechanics import kernels
    from fixture_nodes.model.truth import TruthModel
    accel_kernels.warm_up()
    kernels.warm_up()
    kernels.warm_up_newton()
    TruthModel(load_config(CONFIG_DIR / 'deng2006_ch3.yaml')).simulate(1e-4, 2)


def pytest_unconfigure(config):
    _GRAPH.close()


def spin_until(executor, done, timeout: float = 10.0) -> bool:
    """Spin ``executor`` until ``done()`` is true (True) or ``timeout`` [s] has passed."""
    deadline = time.monotonic() + timeout
    while not done() and time.monotonic() < deadline:
        executor.spin_once(timeout_sec=0.05)
    return done()


def wait(predicate, timeout: float = 20.0, period: float = 0.01) -> bool:
    """Poll ``predicate`` until it is true (True) or ``timeout`` [s] has passed (False)."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if predicate():
            return True
        time.sleep(period)
    return False


# Modules with the longest single tests (10-20 s each on a quiet machine: a colcon install
# and the demo from it, mypy, the documentation examples, ROS replays, FE levels), run
# first: the workers (pytest-xdist worksteal) then end on short tests, never one waiting
# for a long test that started last. Their own order, and every other's, is kept.
LONG_FIRST = ('test_install.py', 'test_style.py', 'docs/test_examples.py',
              'bag/test_coalesce.py', 'analysis/test_mre_table.py', 'cli/test_validate.py',
              'model/compliance/test_levels.py', 'cli/test_mre.py', 'bag/test_recorder.py')


def pytest_collection_modifyitems(config, items):
    here = pathlib.Path(__file__).parent
    ros_dirs = [here / d for d in ROS_DIRS]
    for item in items:
        if ('ros_context' in getattr(item, 'fixturenames', ())
                or any(item.path.is_relative_to(d) for d in ros_dirs)):
            item.add_marker(pytest.mark.ros)
    first = {here / name: rank for rank, name in enumerate(LONG_FIRST)}
    items.sort(key=lambda item: first.get(item.path, len(first)))     # a stable sort


@pytest.fixture
def ros_context():
    """A private, initialised rclpy Context, shut down after the test."""
    import rclpy
    context = rclpy.context.Context()
    rclpy.init(context=context)
    try:
        yield context
    finally:
        rclpy.shutdown(context=context)


@pytest.fixture
def ros_node(ros_context):
    """A node and an executor on the private context: (node, executor)."""
    import rclpy
    from rclpy.executors import SingleThreadedExecutor
    node = rclpy.create_node('test_node', context=ros_context)
    executor = SingleThreadedExecutor(context=ros_context)
    executor.add_node(node)
    try:
        yield node, executor
    finally:
        executor.shutdown()
        node.destroy_node()


@pytest.fixture
def light_config(tmp_path):
    """The Chapter 3 fixture with a 0.1 mm/tooth cut, which clamps within range can hold
    (the clamp planner's node and CLI tests)."""
    from fixture_nodes.model.config import load_config
    text = (CONFIG_DIR / 'deng2006_ch3.yaml').read_text()
    text = text.replace('feed_per_tooth: 6.0e-4', 'feed_per_tooth: 1.0e-4')
    path = tmp_path / 'light.yaml'
    path.write_text(text)
    assert load_config(path).operation.feed_per_tooth == 1e-4
    return path
