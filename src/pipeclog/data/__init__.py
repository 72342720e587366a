"""The dataset contract: the variable registry, netCDF I/O and provenance, the sweep loader,
and the cache of finished work (archived chunks)."""
