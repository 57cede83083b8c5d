"""``python -m fixture_nodes.cli``: the same as the ``fixture-cell`` command."""

import sys

from fixture_nodes.cli import main

sys.exit(main())
