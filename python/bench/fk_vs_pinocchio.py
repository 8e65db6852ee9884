"""Same-run speed of the ta40 Python module against Pinocchio's Python bindings.

    python python/bench/fk_vs_pinocchio.py [N] [CLI]

Needs the module built in release (`cd python && maturin develop --release`) and the `pin`
wheel in the same environment (`pip install pin`). For N seeded TA-40 configurations, in
alternating rounds (a loaded machine slows every contender alike): ta40's batched `fk(Q)` on one
thread and on one thread per core, and Pinocchio's `forwardKinematics` + `updateFramePlacement`
of the tool frame in a Python loop on the same URDF, and `fk(Q, out=…)` into one array; then ta40's single `fk(q)` in a Python loop
(the per-call overhead). Last, `calibrate` of 1,000 simulated poses through Python against the
same calibration by the `ta40-calib` binary CLI (default target/release/ta40-calib, timed as a
process: reading the CSV, identifying, writing its files).
"""
import os
import pathlib
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

import ta40

ROOT = pathlib.Path(__file__).resolve().parents[2]
ROUNDS = 7


def timed(f):
    t = time.perf_counter()
    f()
    return time.perf_counter() - t


def pinocchio_loop(q):
    """A function running Pinocchio's FK of every row of q in a Python loop, or None."""
    try:
        import pinocchio as pin
    except ImportError:
        print("pinocchio not installed (pip install pin): no ratio")
        return None
    model = pin.buildModelFromUrdf(str(ROOT / "urdf" / "ta40.urdf"))
    data = model.createData()
    tool = model.getFrameId("tool0")
    # Pinocchio's configuration: a continuous joint is (cos q, sin q).
    qp = np.zeros((len(q), model.nq))
    for k, j in enumerate(list(model.joints)[1:]):
        if j.nq == 2:
            qp[:, j.idx_q], qp[:, j.idx_q + 1] = np.cos(q[:, k]), np.sin(q[:, k])
        else:
            qp[:, j.idx_q] = q[:, k]
    # Both compute the same poses.
    for i in range(0, len(q), max(1, len(q) // 100)):
        pin.forwardKinematics(model, data, qp[i])
        pin.updateFramePlacement(model, data, tool)
        assert np.abs(data.oMf[tool].homogeneous - ta40.fk(q[i])).max() < 1e-12

    def loop():
        for qi in qp:
            pin.forwardKinematics(model, data, qi)
            pin.updateFramePlacement(model, data, tool)

    return loop


def fk_speed(n):
    rng = np.random.default_rng(1)
    q = rng.uniform(-2.0, 2.0, size=(n, ta40.DOF))
    assert np.array_equal(ta40.fk(q, threads=1), ta40.fk(q))
    assert np.array_equal(ta40.fk(q, out=np.empty((n, 4, 4))), ta40.fk(q))
    pin_loop = pinocchio_loop(q)
    buf = np.empty((n, 4, 4))
    one, cores, into, pin = [], [], [], []
    for _ in range(ROUNDS):
        one.append(timed(lambda: ta40.fk(q, threads=1)))
        cores.append(timed(lambda: ta40.fk(q)))
        into.append(timed(lambda: ta40.fk(q, threads=1, out=buf)))
        if pin_loop is not None:
            pin.append(timed(pin_loop))
    ns = lambda t: f"{min(t) * 1e3:.2f} ms ({min(t) / n * 1e9:.1f} ns each)"
    print(f"ta40 fk(Q, threads=1), {n} configurations: {ns(one)}")
    print(f"ta40 fk(Q), one thread per core ({os.cpu_count()}): {ns(cores)}")
    print(f"ta40 fk(Q, threads=1, out=buf), into the same array each round: {ns(into)}")
    if pin:
        print(f"pinocchio forwardKinematics + updateFramePlacement loop: {min(pin) * 1e3:.1f} ms "
              f"({min(pin) / n * 1e6:.2f} µs each)")
        for what, t in [("one thread", one), ("one thread per core", cores),
                        ("one thread, out=", into)]:
            ratios = [p / b for p, b in zip(pin, t)]
            print(f"ta40 batched ({what}) is {min(pin) / min(t):.1f}x faster "
                  f"(best vs best; per round median {statistics.median(ratios):.1f}x)")
    k = min(n, 20_000)
    single = min(timed(lambda: [ta40.fk(q[i]) for i in range(k)]) for _ in range(3)) / k
    raw = min(timed(lambda: [ta40.arm.fk(q[i]) for i in range(k)]) for _ in range(3)) / k
    print(f"ta40.fk(q) in a Python loop: {single * 1e6:.2f} µs per call "
          f"(ta40.arm.fk, without the wrapper's conversion: {raw * 1e6:.2f} µs)")


def calibrate_speed(cli):
    train, _ = ta40.simulate(poses=1000, seed=1)
    py = min(timed(lambda: ta40.calibrate(train)) for _ in range(5))
    print(f"ta40.calibrate, 1,000 poses from columns: {py * 1e3:.1f} ms")
    if not os.path.exists(cli):
        print(f"no CLI at {cli} (cargo build --release -p ta40-calib): no comparison")
        return
    with tempfile.TemporaryDirectory() as d:
        data = pathlib.Path(d) / "train.csv"
        subprocess.run([cli, "simulate", "--poses", "1000", "--seed", "1", "--out", str(data)],
                       check=True, capture_output=True)
        by_file = min(timed(lambda: ta40.calibrate(str(data))) for _ in range(5))
        runs = []
        for r in range(5):
            out = pathlib.Path(d) / f"out{r}"
            runs.append(timed(lambda: subprocess.run(
                [cli, "calibrate", "-q", "--data", str(data), "--out", str(out)],
                check=True, capture_output=True)))
    print(f"ta40.calibrate, the same 1,000 poses from the CLI's CSV file: {by_file * 1e3:.1f} ms")
    print(f"ta40-calib calibrate (process: read, identify, write the files): "
          f"{min(runs) * 1e3:.1f} ms; Python from columns / CLI = {py / min(runs):.2f}")


def main():
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 100_000
    cli = sys.argv[2] if len(sys.argv) > 2 else str(ROOT / "target" / "release" / "ta40-calib")
    fk_speed(n)
    calibrate_speed(cli)


if __name__ == "__main__":
    main()
