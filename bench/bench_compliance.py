"""Benchmark: the FE workpiece compliance (thesis Section 5.4, MRE5) of the Chapter 3 part.

Run: ``make bench``. Seconds for k_w of all 8 contacts at the first level (uncut part) and
at the last level (after the 600 passes of the step), each from a cold cache: meshing the
uncut part (gmsh), element deletion, assembly (scikit-fem) and one sparse factorisation
per contact (SuperLU). The baseline in the same process is the same level with the
unsymmetric default ordering of SuperLU (COLAMD), which the solver used before. Prints
only.
"""

import pathlib
import time

from fixture_nodes.model import compliance as fe
from fixture_nodes.model.compliance import fe as fe_solve
from fixture_nodes.model.compliance import levels, mesh
from fixture_nodes.model.config import load_config
from fixture_nodes.model.machining import geometry
from fixture_nodes.model.machining.toolpath import step_milling

CH3 = pathlib.Path(__file__).resolve().parents[1] / 'fixture_nodes' / 'config' / \
    'deng2006_ch3.yaml'


def timed(fn):
    t0 = time.perf_counter()
    out = fn()
    return out, time.perf_counter() - t0


def main() -> None:
    config = load_config(CH3)
    path = step_milling(config, 0.254, 0.150, 0.0127, 0.005)
    schedule, _ = geometry.cached_schedule(config, path)
    last = len(schedule) - 1
    _, solids = geometry.build_schedule(config, path, check_fixture=False,
                                        solids_at=frozenset([0, last]))
    options = fe.FEOptions()
    mesh._BASE_MESHES.clear()
    first, t_first = timed(lambda: fe.workpiece_compliance(config, solids[0], options,
                                                           cache_dir=False))
    levels._MEMORY.clear()
    final, t_last = timed(lambda: fe.workpiece_compliance(config, solids[last], options,
                                                          cache_dir=False))
    print(f'FE compliance of the Ch. 3 part ({len(config.elements)} contacts, linear tets, '
          f'patch {options.patch_radius * 1e3:g} mm):')
    print(f'  first level (uncut, incl. meshing): {t_first:6.2f} s  '
          f'({first.nodes} nodes, {first.elements} tets)')
    print(f'  last level ({schedule.removed_fraction[last]:.1%} removed):  {t_last:6.2f} s  '
          f'({final.nodes} nodes, {final.elements} tets)')
    # Baseline: the unsymmetric ordering, on the last level's mesh.
    original = fe_solve.splu

    def colamd(a, **_kw):
        return original(a)
    fe_solve.splu = colamd
    levels._MEMORY.clear()
    try:
        _, t_base = timed(lambda: fe.workpiece_compliance(config, solids[last], options,
                                                          cache_dir=False))
    finally:
        fe_solve.splu = original
    print(f'  last level with COLAMD ordering (baseline): {t_base:6.2f} s; '
          f'symmetric ordering is {t_base / t_last:.2f}x faster')


if __name__ == '__main__':
    main()
