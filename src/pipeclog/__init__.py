"""pipeclog: clogging of rigid frictional disks in a narrow two-dimensional vertical pipe.

A re-implementation of the numerical study of Zhou et al., "Clogging-flowing transition of
granular media in a two-dimensional vertical pipe" (non-smooth contact dynamics as in LMGC90),
as a reproducible pipeline. SI units throughout.
"""

from pipeclog._version import __version__

__all__ = ["__version__", "load_sweep"]


def __getattr__(name):  # lazy: `import pipeclog` stays light (no xarray) until it is used
    if name == "load_sweep":
        from pipeclog.data.results import load_sweep

        return load_sweep
    raise AttributeError(f"module 'pipeclog' has no attribute {name!r}")
