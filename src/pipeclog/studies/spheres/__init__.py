"""Spheres in a cylinder: the pipe in three dimensions against López et al. (2020)."""

PREFIX = "sph_"  # the study's sweeps (config/spheres.yaml): dimension 3, one friction each


def sweeps_read(config: dict) -> list[str]:
    """The sweeps the study reads in ``config``: its sph_* sweeps of spheres (none: the study
    is not drawn)."""
    return [name for name, s in config.get("sweeps", {}).items()
            if name.startswith(PREFIX) and int(s.get("dimension", 2) or 2) == 3]
