"""ActiveSense: active vision for mobile robots, from Python.

The submodules mirror the C++ namespaces and names (docs/python.md):
core, geometry, vision, estimation, zoom, grip, classify (and hw, sim, task when the sim
component is built).
Units are SI (metres, seconds, radians) and pixels, as in the C++ API.
"""
import sys as _sys

from . import _activesense
from ._activesense import __version__

InvalidArgument = _activesense.core.InvalidArgument
ParseError = _activesense.core.ParseError

_submodules = [name for name in ("core", "geometry", "vision", "estimation", "zoom", "grip", "classify",
                                "hw", "sim", "task")
               if hasattr(_activesense, name)]
for _name in _submodules:
    _module = getattr(_activesense, _name)
    _sys.modules[__name__ + "." + _name] = _module
    globals()[_name] = _module

__all__ = ["InvalidArgument", "ParseError", "__version__"] + _submodules
del _name, _module
