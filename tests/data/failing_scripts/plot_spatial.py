#!/usr/bin/env python3
"""A plotting script that fails as the old plot_spatial.py did on a model without the ACROBOTER's
output names: the tool must print this failure's own words, not a guess at its cause."""
import sys

columns = {"p:x_L": []}
print("plot_spatial.py (failing on purpose): looking for p:x", file=sys.stderr)
columns["p:x"]  # KeyError: 'p:x'
