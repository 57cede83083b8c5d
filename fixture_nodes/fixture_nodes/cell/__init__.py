"""The node suite as one unit: the cell runner (suite) and bag replay through it (replay)."""
