"""Type stubs of the native module capsim._capsim (use the `capsim` package's
functions: they wrap these)."""

from typing import Any, Callable, Dict, List, Optional, Tuple

import numpy as np
import numpy.typing as npt

COLUMNS: List[str]

class CapsimError(Exception):
    """Base class of capsim's errors."""

class SceneError(CapsimError):
    """A scene, set= override or case that does not load (the CLI's exit 2)."""

    file: Optional[str]
    line: Optional[int]
    column: Optional[int]
    key: Optional[str]
    arg: Optional[str]

class SimulationError(CapsimError):
    """An engine or study failed (the CLI's exit 1)."""

    engine: Optional[str]
    scene: Optional[str]
    tau: Optional[float]

class CostWarning(UserWarning):
    """A long computation is starting: its estimate, as the CLI prints it."""

def scenes() -> List[str]: ...
def load_scene(scene: str, sets: List[str]) -> str: ...
def run_engines(scene: str, sets: List[str], engines: List[str]) -> List[Dict[str, Any]]:
    """Per engine: summary (the dict of summary.json), switch_t_s (float64), switch_from and
    switch_to (int8 mode codes), columns (float64 arrays by trace.csv
    column name, all but mode), mode_code (int8)."""
    ...

def run_sweep(
    scene: str,
    sets: List[str],
    param: Optional[str],
    range: Optional[Tuple[float, float]],
    steps: Optional[int],
    engine: str,
    transient: int,
    record: int,
    period_tol: Optional[float],
    threads: int,
    shard: Optional[Tuple[int, int]],
) -> Tuple[Dict[str, Any], Optional[KeyboardInterrupt]]: ...
def validate_case(name: str, sets: List[str]) -> str: ...
def bench_solve(scene: str, sets: List[str], repeats: int, clock: Callable[[], float]) -> List[float]:
    """Seconds (by `clock`) per `capsim::ode::run` of the loaded scene (the CLI's `bench ode` solve)."""
    ...

_F64 = npt.NDArray[np.float64]
def continue_branch(
    scene: str,
    sets: List[str],
    param: str,
    from_: float,
    to: float,
    period: int = 1,
    transient: int = 300,
) -> Tuple[str, str, Optional[str], Optional[str]]: ...
