# The compiled core (rust/src/python.rs). Inputs must already be float64 C-contiguous arrays;
# planarik's public functions convert them. Checked by `python -m mypy.stubtest planarik._core`.

from typing import final

import numpy as np
import numpy.typing as npt

# (manipulability measure or None, limit_margin, rest link angles or None, rest_weight)
_Objective = tuple[str | None, float, npt.NDArray[np.float64] | None, float]

LIMIT_TOLERANCE: float
__version__: str
__all__ = ["LIMIT_TOLERANCE", "Arm", "__version__", "set_simd_path", "simd_path", "simd_paths"]

@final
class Arm:
    """A planar arm: its link lengths, validated once."""

    def __new__(
        cls, lengths: npt.NDArray[np.float64], limits: npt.NDArray[np.float64] | None = None
    ) -> Arm: ...
    @property
    def limits(self) -> npt.NDArray[np.float64] | None: ...
    @property
    def lengths(self) -> npt.NDArray[np.float64]: ...
    @property
    def n(self) -> int: ...
    @property
    def reach(self) -> tuple[float, float]: ...
    def solve(
        self,
        seed: npt.NDArray[np.float64],
        target: npt.NDArray[np.float64],
        unreachable: str = "raise",
        objective: _Objective | None = None,
        starts: int = 1,
    ) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64], int]: ...
    def solve_batch(
        self,
        seeds: npt.NDArray[np.float64],
        targets: npt.NDArray[np.float64],
        unreachable: str = "nan",
        threads: int | None = None,
        objective: _Objective | None = None,
        starts: int = 1,
    ) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.uint8]]: ...
    def plan_batch(
        self,
        q0: npt.NDArray[np.float64],
        paths: npt.NDArray[np.float64],
        seeding: str = "initial",
        unreachable: str = "nan",
        threads: int | None = None,
        one_path: bool = False,
        objective: _Objective | None = None,
        starts: int = 1,
    ) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64], npt.NDArray[np.uint8]]: ...
    def manipulability(
        self,
        q: npt.NDArray[np.float64],
        wrt: str = "link",
        threads: int | None = None,
    ) -> npt.NDArray[np.float64]: ...
    def forward_kinematics(
        self,
        q: npt.NDArray[np.float64],
        threads: int | None = None,
    ) -> npt.NDArray[np.float64]: ...

def simd_path() -> str: ...
def simd_paths() -> tuple[str, ...]: ...
def set_simd_path(name: str | None) -> None: ...
