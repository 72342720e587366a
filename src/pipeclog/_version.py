"""The package version, apart so that the netCDF writer's provenance reads it without
importing the package's face (which loads the sweep reader lazily)."""

__version__ = "0.1.0"
