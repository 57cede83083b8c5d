"""package.xml declares what the code imports: every imported ROS package and Python
library has its <exec_depend> (rosdep key), or is named as pip-only where rosdep has none;
nothing is declared that nothing imports."""

import ast
import sys
import xml.etree.ElementTree as ET

from conftest import ROOT

PACKAGE = ROOT / 'fixture_nodes'
# Python module -> rosdep key, for the libraries (ROS packages are their own key).
ROSDEP = {'numpy': 'python3-numpy', 'scipy': 'python3-scipy', 'yaml': 'python3-yaml',
          'matplotlib': 'python3-matplotlib', 'mpl_toolkits': 'python3-matplotlib',
          'rtree': 'python3-rtree', 'trimesh': 'python3-trimesh-pip',
          'rosbags': 'python3-rosbags-pip', 'mcap': 'mcap-ros2-support',
          'mcap_ros2': 'mcap-ros2-support'}
PIP_ONLY = {'manifold3d': 'manifold3d', 'gmsh': 'gmsh', 'skfem': 'scikit-fem',
            'dask': 'dask', 'threadpoolctl': 'threadpoolctl', 'numba': 'numba',
            'clarabel': 'clarabel'}
OWN = {'fixture_nodes'}
# Declared though not imported by name: used through another library.
INDIRECT = {'python3-rtree'}        # trimesh's closest-point queries


def _imports() -> set[str]:
    mods = set()
    files = [*PACKAGE.joinpath('fixture_nodes').rglob('*.py'),
             *PACKAGE.joinpath('launch').glob('*.py')]
    for path in files:
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Import):
                mods.update(a.name.split('.')[0] for a in node.names)
            elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                mods.add(node.module.split('.')[0])
    return {m for m in mods if m not in sys.stdlib_module_names} - OWN


def test_package_xml_declares_what_the_code_imports():
    xml = (PACKAGE / 'package.xml').read_text()
    declared = {e.text for e in ET.fromstring(xml).findall('exec_depend')}
    imported = _imports()
    needed = {ROSDEP.get(m, m) for m in imported if m not in PIP_ONLY}
    assert needed - declared == set(), 'imported but not declared'
    assert declared - needed - INDIRECT == set(), 'declared but not imported'
    for module, pip_name in PIP_ONLY.items():
        if module in imported:
            assert pip_name in xml, f'{module}: say in package.xml that it comes from pip'
    requirements = (ROOT / 'requirements' / 'python.txt').read_text()
    for pip_name in PIP_ONLY.values():
        assert pip_name in requirements
