"""A package scaffolded by `ta40-calib new --python`: CI scaffolds one for urdf/ur5.urdf,
builds it into the test environment and names its module in TA40_SCAFFOLD_MODULE. Its module
computes the Rust model's FK and J_e bit for bit (the `Ur5` the `fk_reference` example derives
from the same file), calibrates a simulated campaign and raises the library's messages."""
import importlib
import json
import os
import subprocess

import numpy as np
import pytest

from conftest import ROOT

MODULE = os.environ.get("TA40_SCAFFOLD_MODULE")

pytestmark = pytest.mark.skipif(
    not MODULE, reason="no scaffolded package (TA40_SCAFFOLD_MODULE unset; .ci/run builds one)"
)


@pytest.fixture(scope="module")
def ur5_reference() -> list:
    out = subprocess.run(
        ["cargo", "run", "-q", "-p", "ta40-model", "--example", "fk_reference", "--", "12", "ur5"],
        cwd=ROOT,
        check=True,
        capture_output=True,
        text=True,
    ).stdout
    return json.loads(out)


def test_the_scaffolded_module_is_the_rust_model(ur5_reference):
    m = importlib.import_module(MODULE)
    arm = m.arm
    assert arm.dof == 6 and len(arm.error_names) == 42
    for e in ur5_reference:
        q = np.array(e["q"])
        assert np.array_equal(arm.fk(q).ravel(), np.array(e["fk"]))
        assert np.array_equal(arm.error_jacobian(q).ravel(), np.array(e["error_jacobian"]))
    batch = arm.fk(np.array([e["q"] for e in ur5_reference]))
    assert np.array_equal(batch.reshape(len(ur5_reference), 16), [e["fk"] for e in ur5_reference])
    # Every IK solution reaches the pose.
    t = arm.fk(np.array(ur5_reference[0]["q"]))
    sols = arm.ik_all(t)
    assert len(sols) >= 1 and all(np.abs(arm.fk(s) - t).max() < 1e-10 for s in sols)
    # A simulated campaign calibrates: held-out error down by more than 50×.
    train, _ = arm.simulate(poses=80, seed=5)
    test, _ = arm.simulate(poses=40, seed=5, stream=1)
    columns = lambda c: [(k, v.tolist()) for k, v in c.items()]
    c = arm.calibrate(columns(train), holdout=columns(test))
    assert c.converged and len(c.names) == arm.independent_count("pose")
    assert c.holdout["position_after"][0] < c.holdout["position_before"][0] / 50
    with pytest.raises(m.Ta40Error, match=r"q: expected an array of shape \(6,\)"):
        arm.fk(np.zeros(5))
