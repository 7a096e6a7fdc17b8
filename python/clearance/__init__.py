"""clearance: exact signed distance between primitive shapes, a collision
monitor for mobile manipulators, movement generation and a scenario simulator.

Units are metres, radians and seconds; every pose and point is in the world
frame W unless a name says otherwise (``p_WA`` is a point of A in W,
``n_AB_W`` the unit normal from A to B in W). Invalid input raises
``ValueError`` with the C++ library's message, which names the field.

Submodules: ``clearance.reference`` (the exact long-double reference) and
``clearance.fcl`` (FCL's unsigned distance; separated pairs only), for
cross-checks. See python/README.md.
"""

import sys as _sys

from . import _clearance
from ._clearance import *  # noqa: F401,F403
from ._clearance import reference, fcl  # noqa: F401

# `import clearance.reference` / `from clearance.fcl import distance` work too.
_sys.modules[__name__ + ".reference"] = reference
_sys.modules[__name__ + ".fcl"] = fcl

__all__ = [name for name in dir(_clearance) if not name.startswith("_")]
