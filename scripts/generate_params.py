#!/usr/bin/env python3
"""Write fixture_nodes/config/cell_params.yaml and the parameter tables of docs/nodes.md
from the node schemas (fixture_nodes/nodes/*_parameters.yaml); ``--check`` only says
whether they are up to date."""

from fixture_nodes.ros.params import main

if __name__ == '__main__':
    raise SystemExit(main())
