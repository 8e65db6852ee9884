"""Type stubs of the TA-40 extension module (ta40._ta40)."""
from typing import Any, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

class Ta40Error(ValueError):
    """Bad input data, options or a failed calibration (the message names the cause)."""

class Calibration:
    """A finished calibration: estimates with σ, diagnostics, before/after statistics."""
    @property
    def names(self) -> List[str]: ...
    @property
    def estimates(self) -> npt.NDArray[np.float64]: ...
    @property
    def sigma(self) -> npt.NDArray[np.float64]: ...
    @property
    def errors(self) -> npt.NDArray[np.float64]: ...
    @property
    def sigma0(self) -> float: ...
    @property
    def converged(self) -> bool: ...
    @property
    def iterations(self) -> int: ...
    @property
    def condition_number(self) -> float: ...
    @property
    def poses(self) -> int: ...
    @property
    def outliers(self) -> List[int]: ...
    @property
    def training(self) -> Dict[str, Any]: ...
    @property
    def holdout(self) -> Optional[Dict[str, Any]]: ...
    @property
    def summary(self) -> str: ...
    def model_yaml(self) -> str: ...
    def urdf(self) -> str: ...
    def write(self, dir: Union[str, Any]) -> List[str]: ...

class Arm:
    """One generated arm: its constants and every computation on it."""
    @property
    def name(self) -> str: ...
    @property
    def dof(self) -> int: ...
    @property
    def joint_names(self) -> List[str]: ...
    @property
    def error_names(self) -> List[str]: ...
    def independent_names(self, kind: str = "pose") -> List[str]: ...
    def independent_count(self, kind: str = "pose") -> int: ...
    def fk(
        self,
        q: npt.NDArray[np.float64],
        threads: Optional[int] = None,
        out: Optional[npt.NDArray[np.float64]] = None,
    ) -> npt.NDArray[np.float64]: ...
    def error_jacobian(
        self,
        q: npt.NDArray[np.float64],
        threads: Optional[int] = None,
        out: Optional[npt.NDArray[np.float64]] = None,
    ) -> npt.NDArray[np.float64]: ...
    def ik_all(
        self,
        target: npt.NDArray[np.float64],
        seed: Optional[npt.NDArray[np.float64]] = None,
        model: Optional[str] = None,
    ) -> npt.NDArray[np.float64]: ...
    def simulate(
        self,
        poses: int = 200,
        seed: int = 1,
        stream: int = 0,
        sigma_translation: float = 1e-3,
        sigma_rotation: float = 1e-3,
        noise: str = "tracker",
        noise_position: float = 1e-5,
        noise_orientation: float = 1e-5,
        position_only: bool = False,
        tracker_frame: bool = False,
        outliers: float = 0.0,
        outlier_size: float = 1e-3,
    ) -> Tuple[Dict[str, npt.NDArray[np.float64]], str]: ...
    def calibrate(
        self,
        data: Union[str, Sequence[Tuple[str, Sequence[float]]]],
        holdout: Optional[Union[str, Sequence[Tuple[str, Sequence[float]]]]] = None,
        position_only: bool = False,
        register: bool = False,
        loss: str = "huber",
        threshold: Optional[float] = None,
        exclude_outliers: bool = False,
        plausibility: bool = True,
        params: str = "all",
        fix: Sequence[str] = ...,
        priors: Sequence[str] = ...,
        targets: Sequence[str] = ...,
    ) -> Calibration: ...

arm: Arm
