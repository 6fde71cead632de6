"""pathdeform: reactive path deformation for nonholonomic mobile robots.

After Lamiraux, Bonnafous and Lefebvre, "Reactive path deformation for nonholonomic mobile
robots", IEEE T-RO 2004. The Python API mirrors the C++ one: the same names (camelCase
functions and methods such as ``integrateInputs``, ``Deformer.deform``, ``Path.samples``;
snake_case struct fields such as ``DeformationSettings.fourier_order``), argument order and
defaults. The submodules mirror the C++ namespaces:

- ``pathdeform``: models (``Unicycle``, ``Trailer``, ``Car``, ``FieldModel`` from Python
  callables), ``Path``, ``integrateInputs``, ``Body``, ``ObstaclePoints``, ``Deformer``,
  ``DeformationSettings``, ``IterationReport``, ``Status``, ``recordDeformation``;
- ``pathdeform.io``: ``loadScenario``, ``parseScenario``, ``saveScenario``, ``scenarioYaml``,
  ``demoScenarioText``, ``resultJson`` / ``traceJson`` / ``planJson`` (as dicts);
- ``pathdeform.app``: ``deformScenario``, ``planScenario``, ``simulationInput``,
  ``simulateScenario`` (what the CLI's subcommands run);
- ``pathdeform.planning``: ``plan``, ``PlannerSettings``; ``pathdeform.sim``: ``simulate``,
  ``Trace``, ``World``...; ``pathdeform.reactive``: ``ReactiveNavigator``, ``PathFollower``
  and their settings (also reachable as ``pathdeform.sim.*``); ``pathdeform.render``: ``writeFigures``,
  ``writeSimulationFigures``, ``writeAnimation``; ``pathdeform.maps``: ``loadMap``.

Units: metres, radians, seconds; s, the path parameter, in units of s. Arrays are float64
numpy arrays: a configuration q has shape (n,), a path's samples (n, N+1) (``Path.samples()``
is a writeable view into the Path, no copy), point lists and polygons (M, 2) of x, y [m].
Errors: ``ScenarioError`` (a ValueError) with the message the CLI prints after
"pathdeform: error: "; ``ValueError`` for invalid arguments. Statuses are enums whose
``str()`` is the spelling of result.json (``str(Status.CollisionFree) == "collision_free"``).
"""

import sys as _sys

from ._pathdeform import *  # noqa: F401,F403
from ._pathdeform import __doc__ as _cdoc  # noqa: F401
from ._pathdeform import __version__, app, io, maps, planning, render, sim  # noqa: F401

# `import pathdeform.io` and `from pathdeform.sim import simulate` work as for a package.
for _name in ("io", "app", "planning", "sim", "render", "maps"):
    _sys.modules[__name__ + "." + _name] = globals()[_name]
del _name, _sys
