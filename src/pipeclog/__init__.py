"""pipeclog: clogging of rigid frictional disks in a narrow two-dimensional vertical pipe.

A re-implementation of the numerical study of Zhou et al., "Clogging-flowing transition of
granular media in a two-dimensional vertical pipe" (non-smooth contact dynamics as in LMGC90),
as a reproducible pipeline. SI units throughout.
"""

__version__ = "0.1.0"
