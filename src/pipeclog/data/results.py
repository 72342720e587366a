"""Results you can load: a sweep dataset as J per point and per-trial tables, its ragged
contact arrays unpacked per clog.

    import pipeclog
    sweep = pipeclog.load_sweep("results/paper/sweeps/n_scan.nc")
    sweep.J                      # xarray Dataset over (D_over_d, mu, N): J, J_low, J_high, counts
    sweep.points()               # pandas DataFrame, one row per grid point with trials
    sweep.curve(mu=0.4, N=50)    # the J(D/d) curve of one (mu, N), rows in D/d order
    sweep.trials()               # one row per trial: point, trial index, every per-trial variable
    sweep.samples("arch_contact")        # one row per arch contact, with its point and trial
    sweep.arch_contacts(2.6, 0.4, 50)    # {trial: DataFrame of its arch contacts}

Units are those of the dataset (SI, ``variables.yaml``; the data dictionary
``src/pipeclog/data/variables.md`` lists them); J, its interval and the counts follow the one
definition of ``pipeclog.stats.intervals.outcome_counts`` (healthy decided trials). The
dataset itself
is ``sweep.dataset`` (xarray, loaded into memory). A missing, corrupt or foreign file raises
``pipeclog.data.io.DatasetError`` naming it.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pandas as pd  # comes with xarray
import xarray as xr

from pipeclog.data import io, points

COUNTS = ("n_trials", "n_clogged", "n_flowed", "n_undecided", "n_unhealthy")


@dataclasses.dataclass
class Sweep:
    """A sweep dataset opened for analysis (see the module docstring)."""

    dataset: xr.Dataset
    path: Path

    @property
    def name(self) -> str:
        return str(self.dataset.attrs.get("sweep", self.path.stem))

    @property
    def J(self) -> xr.Dataset:
        """J with its Wilson 95% interval and the trial counts, over (D_over_d, mu, N)."""
        names = ["J", "J_low", "J_high", *(c for c in COUNTS if c in self.dataset)]
        return self.dataset[names]

    def points(self) -> pd.DataFrame:
        """One row per grid point holding trials: D_over_d, mu, N, J, J_low, J_high, counts."""
        df = self.J.to_dataframe().reset_index()
        df = df[df["n_trials"] > 0] if "n_trials" in df else df
        return df.drop(columns=[c for c in ("d",) if c in df]).reset_index(drop=True)

    def curve(self, mu: float, N: int) -> pd.DataFrame:
        """The J(D/d) rows of one (mu, N), in D/d order; a value not in the sweep raises
        ValueError naming the values it has."""
        df = self.points()
        for key, value in (("mu", mu), ("N", N)):
            have = np.unique(df[key].to_numpy(float))
            if not np.any(points.is_point(have, value)):
                raise ValueError(f"{self.name}: no {key} = {value:g} (it has {list(have)})")
        keep = points.is_point(df["mu"], mu) & (df["N"] == int(N))
        return df[keep].sort_values("D_over_d").reset_index(drop=True)

    def trials(self) -> pd.DataFrame:
        """One row per recorded trial: D_over_d, mu, N, trial and every per-trial variable."""
        ds = self.dataset
        names = [n for n in ds.data_vars if ds[n].dims == (*io.POINT_DIMS, "trial")]
        df = ds[names].to_dataframe().reset_index()
        df = df[np.isfinite(df["outcome"].to_numpy(float))]
        return df.drop(columns=[c for c in ("d",) if c in df]).reset_index(drop=True)

    def samples(self, sample_dimension: str) -> pd.DataFrame:
        """A ragged group unpacked: one row per sample along ``sample_dimension``
        (``arch_contact``, ``bulk_contact``) with the D_over_d, mu, N and trial of the
        trial it belongs to, then the sample's variables."""
        ds = self.dataset
        counts = {s: c for c, s in io.ragged_pairs().items() if c in ds}
        if sample_dimension not in counts:
            group = _GROUP_OF.get(sample_dimension)
            recorded = str(ds.attrs.get("observables", "core"))
            raise ValueError(
                f"{self.name}: no {sample_dimension!r} samples: the sweep recorded the "
                f"observables {recorded!r}"
                + (f"; add {group!r} to its sweep's observables in the config (observables: "
                   f"[core, {group}]) and run the sweep again" if group else
                   f" (ragged groups it has: {sorted(counts)})")
            )
        count = ds[counts[sample_dimension]]
        flat = ds[f"{sample_dimension}_instance"].values.astype(np.int64)
        where = np.unravel_index(flat, count.shape)
        cols = {dim: ds[dim].values[idx] for dim, idx in zip(count.dims, where, strict=True)}
        for n in ds.data_vars:
            if ds[n].dims == (sample_dimension,) and n != f"{sample_dimension}_instance":
                cols[n] = ds[n].values
        return pd.DataFrame(cols)

    def arch_contacts(self, D_over_d: float, mu: float, N: int) -> dict:
        """{trial index: DataFrame of the contacts of its lowest arch} at one point, for the
        clogged trials whose arch was recorded (forces in N/m, angles in rad)."""
        df = self.samples("arch_contact")
        at = (
            points.is_point(df["D_over_d"], D_over_d)
            & points.is_point(df["mu"], mu)
            & (df["N"] == int(N))
        )
        return {
            int(t): g.drop(columns=["D_over_d", "mu", "N", "trial"]).reset_index(drop=True)
            for t, g in df[at].groupby("trial")
        }


# the observable group (a sweep's `observables` key) that records each ragged sample
_GROUP_OF = {"arch_contact": "arch", "bulk_contact": "bulk"}


def load_sweep(path) -> Sweep:
    """Open a sweep dataset (``results/<name>/sweeps/<sweep>.nc``) for analysis."""
    path = Path(path)
    return Sweep(io.open_dataset(path, kind="sweep"), path)
