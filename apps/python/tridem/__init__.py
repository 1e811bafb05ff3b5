"""tridem from Python: trishear models, trishear fits, run files and DEM simulations.

Every function goes through the C++ code of the ``tridem`` CLI (apps/), so the keywords, defaults,
files and error messages are the CLI's; bad input raises ``ValueError`` with the CLI's
``<field> = <value>: <rule>`` message. See docs/python.md.

    import tridem
    fold = tridem.trishear.forward(beds=[2, 4, 6], dip=30, ps=1.5, apex=60, slip=10)
    result = tridem.fit.traces(fold.traces(), dip=30, fix={"slip": 10})
    run = tridem.run.open("run.h5"); xy = run.frames[-1].position
"""
from . import _core
from . import fit, run, trishear
from .run import simulate

__version__ = _core.__version__
__all__ = ["trishear", "fit", "run", "simulate", "__version__"]
