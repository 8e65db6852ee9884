"""Type stubs of the ta40 package (the TA-40 module)."""
import os
from typing import Any, Dict, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

from ._ta40 import Arm as Arm, Calibration as Calibration, Ta40Error as Ta40Error, arm as arm

Data = Union[str, os.PathLike, Mapping[str, Any], Sequence[Tuple[str, Any]]]

NAME: str
DOF: int
JOINT_NAMES: list
ERROR_NAMES: list

def fk(
    q: npt.ArrayLike,
    threads: Optional[int] = None,
    out: Optional[npt.NDArray[np.float64]] = None,
) -> npt.NDArray[np.float64]: ...
def error_jacobian(
    q: npt.ArrayLike,
    threads: Optional[int] = None,
    out: Optional[npt.NDArray[np.float64]] = None,
) -> npt.NDArray[np.float64]: ...
def independent_count(kind: str = "pose") -> int: ...
def independent_names(kind: str = "pose") -> list: ...
def ik_all(
    target: npt.ArrayLike, seed: Optional[npt.ArrayLike] = None, model: Any = None
) -> npt.NDArray[np.float64]: ...
def simulate(poses: int = 200, seed: int = 1, **options: Any) -> Tuple[Dict[str, npt.NDArray[np.float64]], str]: ...
def calibrate(
    data: Data,
    holdout: Optional[Data] = None,
    *,
    fix: Optional[Mapping[str, float]] = None,
    priors: Optional[Mapping[str, Tuple[float, float]]] = None,
    targets: Optional[Sequence[Sequence[float]]] = None,
    **options: Any,
) -> Calibration: ...
