"""Same-run speed of the ta40 Python module against Pinocchio's Python bindings.

    python python/bench/fk_vs_pinocchio.py [N]

Needs the module built in release (`cd python && maturin develop --release`) and the `pin`
wheel in the same environment (`pip install pin`). Prints, for N seeded TA-40 configurations:
ta40's batched `fk(Q)`, ta40's single `fk(q)` in a Python loop (the per-call overhead), and
Pinocchio's `forwardKinematics` + `updateFramePlacement` of the tool frame in a Python loop on
the same URDF; and the time of `calibrate` on 1,000 simulated poses.
"""
import pathlib
import sys
import time

import numpy as np

import ta40

ROOT = pathlib.Path(__file__).resolve().parents[2]


def best(f, rounds=5):
    times = []
    for _ in range(rounds):
        t = time.perf_counter()
        f()
        times.append(time.perf_counter() - t)
    return min(times)


def main():
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 100_000
    rng = np.random.default_rng(1)
    q = rng.uniform(-2.0, 2.0, size=(n, ta40.DOF))
    batched = best(lambda: ta40.fk(q))
    k = min(n, 20_000)
    single = best(lambda: [ta40.fk(q[i]) for i in range(k)]) / k
    print(f"ta40 fk(Q), {n} configurations: {batched * 1e3:.2f} ms ({batched / n * 1e9:.1f} ns each)")
    print(f"ta40 fk(q) in a Python loop: {single * 1e6:.2f} µs per call")
    try:
        import pinocchio as pin
    except ImportError:
        print("pinocchio not installed (pip install pin): no ratio")
        pin = None
    if pin is not None:
        model = pin.buildModelFromUrdf(str(ROOT / "urdf" / "ta40.urdf"))
        data = model.createData()
        tool = model.getFrameId("tool0")
        # Pinocchio's configuration: a continuous joint is (cos q, sin q).
        qp = np.zeros((n, model.nq))
        for k, j in enumerate(list(model.joints)[1:]):
            if j.nq == 2:
                qp[:, j.idx_q], qp[:, j.idx_q + 1] = np.cos(q[:, k]), np.sin(q[:, k])
            else:
                qp[:, j.idx_q] = q[:, k]

        def loop():
            for i in range(n):
                pin.forwardKinematics(model, data, qp[i])
                pin.updateFramePlacement(model, data, tool)

        p = best(loop, rounds=3)
        # The same poses (a check that both compute the same thing).
        pin.forwardKinematics(model, data, qp[0])
        pin.updateFramePlacement(model, data, tool)
        assert np.abs(data.oMf[tool].homogeneous - ta40.fk(q[0])).max() < 1e-12
        print(f"pinocchio forwardKinematics + updateFramePlacement loop: {p * 1e3:.1f} ms "
              f"({p / n * 1e6:.2f} µs each)")
        print(f"ta40 batched is {p / batched:.1f}x faster")
    train, _ = ta40.simulate(poses=1000, seed=1)
    c = best(lambda: ta40.calibrate(train, plausibility=True), rounds=3)
    print(f"ta40.calibrate, 1,000 poses from columns: {c * 1e3:.1f} ms")


if __name__ == "__main__":
    main()
