# Type stubs of the compiled sagmill._sagmill (python/src/*.cpp). SI units; every name
# carries its unit. docs/python.md is the guide.
from os import PathLike
from typing import Any, Callable, Mapping, Sequence, TypedDict, Union

import numpy as np
import numpy.typing as npt

__version__: str
_Path = Union[str, PathLike[str]]
_F64 = npt.NDArray[np.float64]

class InputError(ValueError):
    """Bad input: the message names the file, the key, the value and the limit."""

class SimulationError(RuntimeError):
    """The DEM engine could not go on (an unstable step)."""

def set_threads(n: int) -> None:
    """OpenMP threads of the DEM engine (1..1024), as the apps' --threads."""

def get_threads() -> int: ...
def provenance() -> dict[str, Any]:
    """The build's provenance block (version, revision, compiler, flags)."""

def theory(
    radius_m: float,
    omega_rad_s: float,
    mass_kg: float | None = None,
    gravity_m_s2: float | None = None,
) -> dict[str, Any]:
    """The paper's §2 ball trajectory at one speed: sag_theory --json's dict (SI units)."""

class Particles(TypedDict):
    x_m: _F64
    y_m: _F64
    z_m: _F64
    vx_m_s: _F64
    vy_m_s: _F64
    vz_m_s: _F64
    wx_rad_s: _F64
    wy_rad_s: _F64
    wz_rad_s: _F64
    fx_n: _F64
    fy_n: _F64
    fz_n: _F64
    radius_m: _F64
    mass_kg: _F64
    material: npt.NDArray[np.int32]
    id: npt.NDArray[np.uint64]

class Mill:
    """One DEM run (sag_dem run): fill, turn, detect the steady state, average the probes."""

    def __init__(
        self,
        config: _Path | Mapping[str, Any] | None,
        out: str,
        speed_rad_s: float | None = None,
        max_time_s: float | None = None,
        average_s: float | None = None,
        force: bool = False,
        base_dir: str | None = None,
        progress: bool = False,
    ) -> None: ...
    @staticmethod
    def resume(
        checkpoint: str,
        out: str | None = None,
        force: bool = False,
        allow_changed_inputs: bool = False,
        progress: bool = False,
    ) -> Mill:
        """A run from its checkpoint.sgck (sag_dem's or a Mill's): run() continues it."""
    def run(
        self, callback: Callable[[float], object] | None = None, threads: int | None = None
    ) -> dict[str, Any]:
        """Runs to the end of the averaging window; summary.json's content. Ctrl-C:
        checkpoint written, KeyboardInterrupt raised."""
    @property
    def summary(self) -> dict[str, Any]: ...
    def particles(self, copy: bool = False) -> Particles:
        """Read-only zero-copy views of the engine's arrays (copy=True: owned copies)."""
    @property
    def time_s(self) -> float:
        """Rotation time since the fill (s)."""
    @property
    def omega_rad_s(self) -> float:
        """Drum speed (rad/s)."""
    @property
    def finished(self) -> bool: ...
    @property
    def interrupted(self) -> bool: ...
    @property
    def out_dir(self) -> str: ...
    @property
    def checkpoint_path(self) -> str: ...
    def timeseries_csv(self) -> str: ...

def dem_report(checkpoint: str, allow_changed_inputs: bool = False) -> dict[str, Any]:
    """A checkpoint's summary without stepping (sag_dem report --json)."""

class Fit:
    """A response surface with its analysis (sag_fit fit)."""

    @property
    def model(self) -> dict[str, Any]:
        """The model file's content (json.dump it for sag_fit's --out file)."""
    @property
    def report(self) -> str: ...
    @property
    def anova(self) -> dict[str, Any]:
        """Type III ANOVA rows: source, key, ss, df, ms, f, p."""
    @property
    def anova_type1(self) -> list[dict[str, Any]]: ...
    @property
    def coefficients(self) -> list[dict[str, Any]]: ...
    @property
    def statistics(self) -> dict[str, float | None]: ...
    @property
    def fitted(self) -> _F64: ...
    @property
    def residuals(self) -> _F64: ...
    @property
    def canonical(self) -> dict[str, Any]:
        """B, g, eigenvalues/eigenvectors (coded), stationary point, nature."""
    @property
    def optimum(self) -> dict[str, Any]: ...
    def predict(self, level: float = 0.95, **settings: float) -> dict[str, Any]: ...

def fit(
    data: _Path | Mapping[str, Sequence[float | str]],
    factors: Sequence[str],
    response: str,
    model: str = "quadratic",
    goal: str = "maximize",
    level: float = 0.95,
    ridge_threshold: float = 0.1,
) -> Fit:
    """Fits a response surface to a CSV file or a dict of columns (sag_fit fit)."""

def predict(
    model: _Path | Mapping[str, Any] | Fit, settings: Mapping[str, float], level: float = 0.95
) -> dict[str, Any]:
    """A model's value with confidence and prediction intervals (sag_fit predict --json)."""

def control(
    scenario: str,
    controller: str | None = None,
    duration_s: float | None = None,
    sample_period_s: float | None = None,
    model: str | None = None,
    max_trace_rows: int = 0,
) -> list[dict[str, Any]]:
    """A control scenario (sag_control run): per controller its metrics and numpy traces."""

def sweep_plan(config: _Path, strategy: str = "") -> dict[str, Any]:
    """A sweep's cases (sag_sweep plan): key, size_mm, number, seed; speeds_rad_s."""

def sweep_run(
    config: _Path,
    out: str,
    strategy: str = "",
    jobs: int = 1,
    threads: int | None = None,
    on_case: Callable[[str, str, int, int], object] | None = None,
    pandas: bool = False,
) -> dict[str, Any]:
    """Runs a sweep in-process on `jobs` threads into sag_sweep's output folder."""

def sweep_status(dir: str) -> dict[str, Any]:
    """sag_sweep status --json of a sweep folder."""

def sweep_tables(dir: str, pandas: bool = False) -> dict[str, Any]:
    """optimal_speeds and nz_curves as dicts of numpy columns (or DataFrames)."""
