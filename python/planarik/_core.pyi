# The compiled core (rust/src/python.rs). Inputs must already be float64 C-contiguous arrays;
# planarik's public functions convert them. Checked by `python -m mypy.stubtest planarik._core`.

import numpy as np
import numpy.typing as npt

__version__: str
__all__ = [
    "__version__",
    "forward_kinematics",
    "manipulability",
    "plan_batch",
    "reach",
    "solve_batch",
    "solve_one",
]

def solve_batch(
    lengths: npt.NDArray[np.float64],
    seeds: npt.NDArray[np.float64],
    targets: npt.NDArray[np.float64],
    unreachable: str = "nan",
    threads: int | None = None,
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.uint8]]: ...
def plan_batch(
    lengths: npt.NDArray[np.float64],
    q0: npt.NDArray[np.float64],
    paths: npt.NDArray[np.float64],
    seeding: str = "initial",
    unreachable: str = "nan",
    threads: int | None = None,
    one_path: bool = False,
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64], npt.NDArray[np.uint8]]: ...
def manipulability(
    lengths: npt.NDArray[np.float64],
    q: npt.NDArray[np.float64],
    wrt: str = "link",
    threads: int | None = None,
) -> npt.NDArray[np.float64]: ...
def forward_kinematics(
    lengths: npt.NDArray[np.float64],
    q: npt.NDArray[np.float64],
    threads: int | None = None,
) -> npt.NDArray[np.float64]: ...
def reach(lengths: npt.NDArray[np.float64]) -> tuple[float, float]: ...
def solve_one(
    lengths: npt.NDArray[np.float64],
    seed: npt.NDArray[np.float64],
    target: npt.NDArray[np.float64],
    unreachable: str = "raise",
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64], int]: ...
