"""ird: independent reward design from Python (docs/python.md).

The C++ library's functions with NumPy arrays in and out: domains and environments
(load_world, GridDomain, ArmDomain), planning (Environment.plan), proxy tables (build_tables),
posterior inference (infer, infer_from_tables), posterior planning, regret, feasible sets,
simulated designers, the paper's experiment and a study's analysis. Settings are keyword
arguments named as in the JSON formats; bad input raises ValueError with the CLI's message.
"""
from ._ird import *  # noqa: F401,F403 (the module's public names)
from ._ird import __doc__ as _doc, __version__, have_ipopt  # noqa: F401

__doc__ = __doc__ + "\n" + _doc
