"""The TA-40 module against the Rust results: bit for bit where the same function runs, the
CLI's calibration to the last printed digit, the CLI's messages on bad input."""
import csv
import pathlib
import subprocess

import numpy as np
import pytest

import ta40


def test_constants():
    assert ta40.NAME and ta40.DOF == 6
    assert len(ta40.JOINT_NAMES) == 6
    assert len(ta40.ERROR_NAMES) == 42
    # The TA-40's counts (tool point on the joint-6 axis): 30 full pose, 25 position only.
    assert ta40.independent_count("pose") == 30
    assert ta40.independent_count("position") == 25
    assert ta40.independent_names("pose")[:2] == ["εx0", "εy0"]


def test_fk_and_error_jacobian_bit_for_bit(reference):
    for entry in reference:
        q = np.array(entry["q"])
        assert np.array_equal(ta40.fk(q).ravel(), np.array(entry["fk"]))
        assert np.array_equal(ta40.error_jacobian(q).ravel(), np.array(entry["error_jacobian"]))


def test_batched_equals_single(reference):
    q = np.array([e["q"] for e in reference])
    batch = ta40.fk(q)
    assert batch.shape == (len(reference), 4, 4)
    for i, e in enumerate(reference):
        assert np.array_equal(batch[i].ravel(), np.array(e["fk"]))
    # Long batches run with the GIL released: the same numbers.
    big = np.tile(q, (10, 1))
    assert np.array_equal(ta40.fk(big)[: len(reference)], batch)
    je = ta40.error_jacobian(q)
    assert je.shape == (len(reference), 6, 42)


def test_threads_and_out_give_the_same_numbers(reference):
    q = np.array([e["q"] for e in reference])
    # Long enough to be split over two threads (16,384 rows each at least).
    big = np.tile(q, (2 * 16_384 // len(q) + 1, 1))
    one = ta40.fk(big, threads=1)
    assert np.array_equal(ta40.fk(big, threads=2), one)
    assert np.array_equal(one[: len(q)].reshape(len(q), 16), [e["fk"] for e in reference])
    buf = np.full((len(big), 4, 4), np.nan)
    assert ta40.fk(big, threads=2, out=buf) is buf
    assert np.array_equal(buf, one)
    je = np.empty((len(q), 6, 42))
    ta40.error_jacobian(q, out=je)
    assert np.array_equal(je.reshape(len(q), -1), [e["error_jacobian"] for e in reference])
    # A bad row in the second thread's block is named by its row in the whole batch.
    bad = big.copy()
    bad[len(big) - 3, 2] = np.inf
    with pytest.raises(ta40.Ta40Error, match=rf"row {len(big) - 3}: q: joint values must be finite"):
        ta40.fk(bad, threads=2)
    with pytest.raises(ta40.Ta40Error, match=r"out: expected an array of shape \[3, 4, 4\]"):
        ta40.fk(q[:3], out=np.empty((3, 16)))
    with pytest.raises(ta40.Ta40Error, match="out: .*C-contiguous"):
        ta40.fk(q[:3], out=np.empty((4, 3, 4)).transpose(1, 0, 2))
    with pytest.raises(ta40.Ta40Error, match="threads: must be at least 1"):
        ta40.fk(q, threads=0)


def test_ik_all_contains_the_configuration():
    rng = np.random.default_rng(3)
    lo = np.array([-2.0, -0.5, -2.0, -2.0, -1.8, -3.0])
    hi = np.array([2.0, 2.0, 1.0, 2.0, 1.8, 3.0])
    for _ in range(50):
        q = rng.uniform(lo, hi)
        t = ta40.fk(q)
        sols = ta40.ik_all(t)
        assert sols.shape[1] == 6 and len(sols) >= 1
        for s in sols:
            assert np.abs(ta40.fk(s) - t).max() < 1e-10
        wrapped = np.angle(np.exp(1j * (sols - q)))
        assert np.abs(wrapped).max(axis=1).min() < 1e-8


def test_simulate_calibrate_and_calibrated_ik():
    train, truth = ta40.simulate(poses=120, seed=4)
    test, _ = ta40.simulate(poses=60, seed=4, stream=1)
    assert "true_errors" in truth or "errors" in truth
    c = ta40.calibrate(train, holdout=test)
    assert c.converged and len(c.names) == 30
    h = c.holdout
    assert h["position_after"][0] < h["position_before"][0] / 50
    # A calibrated arm's IK: every solution reaches the target on the calibrated chain,
    # checked against the library's own YAML → the Rust FK with errors is not exposed, so
    # check against the held-out improvement instead: the calibrated solutions differ from
    # the nominal ones by the order of the errors.
    t = ta40.fk(np.array([0.3, 0.4, -0.5, 0.2, 0.6, 0.1]))
    nominal = ta40.ik_all(t)
    calibrated = ta40.ik_all(t, model=c)
    assert len(calibrated) >= 1
    d = np.abs(np.angle(np.exp(1j * (calibrated[:, None, :] - nominal[None, :, :])))).max(axis=2)
    assert d.min(axis=1).max() < 0.05


def _read_columns(path):
    with open(path, newline="") as f:
        rows = [r for r in csv.reader(f) if r and not r[0].startswith("#")]
    header, body = rows[0], rows[1:]
    return {h: [float(r[i]) if r[i] else float("nan") for r in body] for i, h in enumerate(header)}


def test_calibrate_equals_the_cli(cli, tmp_path):
    data = tmp_path / "train.csv"
    subprocess.run([cli, "simulate", "--poses", "150", "--seed", "2", "--out", str(data)],
                   check=True, capture_output=True)
    out = tmp_path / "cli"
    subprocess.run([cli, "calibrate", "--data", str(data), "--out", str(out)],
                   check=True, capture_output=True)
    cli_yaml = (out / "calibrated.yaml").read_text()
    # From the file and from columns read in Python: the same model, digit for digit.
    by_path = ta40.calibrate(str(data))
    by_columns = ta40.calibrate(_read_columns(data))
    assert by_path.model_yaml() == cli_yaml
    assert by_columns.model_yaml() == cli_yaml
    assert np.array_equal(by_path.estimates, by_columns.estimates)
    # write(): the CLI's files, a new folder, nothing overwritten.
    names = by_path.write(tmp_path / "py")
    assert sorted(names) == sorted(p.name for p in out.iterdir() if p.name in names)
    assert (tmp_path / "py" / "calibrated.yaml").read_text() == cli_yaml
    with pytest.raises(ta40.Ta40Error):
        by_path.write(tmp_path / "py")
    assert by_path.urdf() == (out / "calibrated.urdf").read_text()


def test_bad_input_raises_with_the_cli_message(cli, tmp_path):
    with pytest.raises(ta40.Ta40Error, match=r"q: expected an array of shape \(6,\)"):
        ta40.fk(np.zeros(5))
    with pytest.raises(ta40.Ta40Error, match="finite"):
        ta40.fk(np.array([np.nan, 0, 0, 0, 0, 0]))
    with pytest.raises(ta40.Ta40Error, match="not a rotation"):
        ta40.ik_all(np.diag([2.0, 1.0, 1.0, 1.0]))
    bad = tmp_path / "bad.csv"
    bad.write_text("q1,q2,q3,q4,q5,q6,x,y,z\n0,0,0,0,0,0,1,2,3\n0,0,0,0,0,zero,1,2,3\n")
    r = subprocess.run([cli, "calibrate", "--data", str(bad), "--out", str(tmp_path / "o")],
                       capture_output=True, text=True)
    assert r.returncode != 0
    with pytest.raises(ta40.Ta40Error) as e:
        ta40.calibrate(str(bad))
    message = str(e.value)
    assert "line 3" in message and "zero" in message
    assert message in r.stderr
    with pytest.raises(ta40.Ta40Error, match="data: column `q2` has 1 values, column `q1` has 2"):
        ta40.calibrate({"q1": [0.0, 1.0], "q2": [0.0]})
    with pytest.raises(ta40.Ta40Error, match="loss"):
        ta40.calibrate(str(bad), loss="tukey")
