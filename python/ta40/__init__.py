"""ta40 for Python: the TA-40 arm, compiled from its description.

Forward kinematics, the identification (error) Jacobian, all IK solutions (of the nominal or
of a calibrated arm), simulated campaigns and calibration, computed by the Rust code the ta40
model compiler generated for this arm. Arrays in and out are numpy float64; every error is a
:class:`Ta40Error` (a ``ValueError``) whose message names the file, line or field.

>>> import numpy as np, ta40
>>> ta40.fk(np.zeros(6)).shape
(4, 4)
"""
from __future__ import annotations

import os
from typing import Any, Mapping, Sequence, Union

import numpy as np

from ._ta40 import Arm, Calibration, Ta40Error, arm

__all__ = [
    "Arm",
    "Calibration",
    "Ta40Error",
    "arm",
    "NAME",
    "DOF",
    "JOINT_NAMES",
    "ERROR_NAMES",
    "fk",
    "error_jacobian",
    "independent_count",
    "independent_names",
    "ik_all",
    "simulate",
    "calibrate",
]

NAME: str = arm.name
DOF: int = arm.dof
JOINT_NAMES: list = arm.joint_names
ERROR_NAMES: list = arm.error_names

Data = Union[str, "os.PathLike[str]", Mapping[str, Any], Sequence]


def _array(x: Any, what: str) -> np.ndarray:
    try:
        return np.ascontiguousarray(x, dtype=np.float64)
    except (TypeError, ValueError) as e:
        raise Ta40Error(f"{what}: expected numbers, {e}") from None


def _columns(data: Data, what: str) -> Any:
    """A CSV path as it is; a mapping of columns (dict, pandas DataFrame) as (name, values)."""
    if isinstance(data, (str, os.PathLike)):
        return os.fspath(data)
    items = data.items() if hasattr(data, "items") else data
    out = []
    for name, values in items:
        out.append((str(name), _array(values, f"{what}: column {name!r}").ravel().tolist()))
    return out


def fk(q: Any, threads: Union[int, None] = None,
       out: Union[np.ndarray, None] = None) -> np.ndarray:
    """Tool pose ``[R p; 0 1]``: q of shape (dof,) gives (4, 4), (N, dof) gives (N, 4, 4).

    A long batch runs without the GIL, split over ``threads`` threads (None: one per core;
    a thread gets at least 16,384 rows). ``out``: a C-contiguous float64 array of the
    result's shape to write into and return (no new memory: repeated batches skip the page
    faults of a fresh result)."""
    return arm.fk(_array(q, "q"), threads, out)


def error_jacobian(q: Any, threads: Union[int, None] = None,
                   out: Union[np.ndarray, None] = None) -> np.ndarray:
    """J_e (6 × 6(n+1)); (N, dof) gives (N, 6, 6(n+1)); ``threads`` and ``out`` as for
    :func:`fk`."""
    return arm.error_jacobian(_array(q, "q"), threads, out)


def independent_count(kind: str = "pose") -> int:
    """Number of independent errors ε* for ``"pose"`` or ``"position"`` measurements."""
    return arm.independent_count(kind)


def independent_names(kind: str = "pose") -> list:
    """Names of the independent errors ε* (``εx0``, ``εy0``, …)."""
    return arm.independent_names(kind)


def _model_text(model: Any) -> Union[str, None]:
    if model is None:
        return None
    if isinstance(model, Calibration):
        return model.model_yaml()
    if isinstance(model, os.PathLike) or (isinstance(model, str) and "\n" not in model):
        with open(model, encoding="utf-8") as f:
            return f.read()
    return str(model)


def ik_all(target: Any, seed: Any = None, model: Any = None) -> np.ndarray:
    """All joint solutions (k, dof) for the 4 × 4 tool pose ``target``, nearest to ``seed``
    first. ``model`` (a :class:`Calibration`, a calibrated.yaml path or its text) gives the
    solutions of the calibrated arm."""
    s = None if seed is None else _array(seed, "seed")
    return arm.ik_all(_array(target, "target"), s, _model_text(model))


def simulate(poses: int = 200, seed: int = 1, **options: Any) -> tuple:
    """A simulated campaign of the arm with random geometric errors: ``(columns, truth_yaml)``.

    Options as the CLI's ``simulate``: ``stream``, ``sigma_translation``, ``sigma_rotation``,
    ``noise`` ("tracker", "gaussian", "none"), ``noise_position``, ``noise_orientation``,
    ``position_only``, ``tracker_frame``, ``outliers``, ``outlier_size``.
    """
    return arm.simulate(poses=poses, seed=seed, **options)


def calibrate(data: Data, holdout: Union[Data, None] = None, *, fix: Any = None,
              priors: Any = None, targets: Any = None, **options: Any) -> Calibration:
    """Calibrates the arm from measurements and returns a :class:`Calibration`.

    ``data``/``holdout``: a measurement CSV path, or columns in the CSV's names (``q1``…,
    ``x``, ``y``, ``z``, ``qw``…, ``sigma_p``, ``target``, …) as a dict of arrays or a pandas
    DataFrame. ``fix``: {name: value}; ``priors``: {name: (value, sigma)}; ``targets``: a list
    of tool offsets (x, y, z) in m. Other options as the CLI's ``calibrate``:
    ``position_only``, ``register``, ``loss`` ("huber", "cauchy", "l2"), ``threshold``,
    ``exclude_outliers``, ``plausibility``, ``params`` ("all", "joint-offsets", "angular").
    """
    fixed = [f"{k}={float(v)!r}" for k, v in (fix or {}).items()]
    prior = [f"{k}={float(v)!r}+-{float(s)!r}" for k, (v, s) in (priors or {}).items()]
    tgts = [",".join(repr(float(c)) for c in t) for t in (targets or [])]
    return arm.calibrate(
        _columns(data, "data"),
        None if holdout is None else _columns(holdout, "holdout"),
        fix=fixed,
        priors=prior,
        targets=tgts,
        **options,
    )
