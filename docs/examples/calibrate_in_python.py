"""A calibration in Python, start to finish (run it as a script or cell by cell in a notebook).

    pip install ./python matplotlib   # builds the TA-40 module (needs the Rust toolchain)
    python docs/examples/calibrate_in_python.py [OUT_DIR]

1. the arm and its model, 2. a campaign (simulated here; a tracker CSV or a pandas DataFrame of
your own works the same), 3. the calibration, 4. its residuals plotted, 5. the export.
"""
import sys
import tempfile

import numpy as np

import ta40

# 1. The arm, compiled from urdf/ta40.urdf when the module was built.
print(ta40.arm, ta40.JOINT_NAMES)
print("independent errors:", ta40.independent_count("pose"), "(pose),",
      ta40.independent_count("position"), "(position only)")
q0 = np.zeros(ta40.DOF)
print("tool pose at q = 0:\n", ta40.fk(q0))

# 2. A campaign: 200 identification and 100 held-out poses of an arm with 1 mm / 1 mrad
#    errors measured by a simulated laser tracker. Your own data: a dict of columns, a pandas
#    DataFrame (`pandas.read_csv("m.csv")`) or the CSV's path, in the measurement CSV's names.
train, truth = ta40.simulate(poses=200, seed=1)
test, _ = ta40.simulate(poses=100, seed=1, stream=1)
print("columns:", list(train))

# 3. The calibration (the CLI's defaults: all identifiable errors, robust Huber loss).
c = ta40.calibrate(train, holdout=test)
print(c.summary)
for name, value, sigma in list(zip(c.names, c.estimates, c.sigma))[:5]:
    print(f"  {name:>5} = {value * 1e3:+.4f} ± {sigma * 1e3:.4f} (mm or mrad)")

# 4. The held-out poses' position errors at the nominal arm, computed in numpy from the
#    batched fk, and the library's before/after figures of the same poses.
q = np.column_stack([test[f"q{i + 1}"] for i in range(ta40.DOF)])
measured = np.column_stack([test["x"], test["y"], test["z"]])
nominal = ta40.fk(q)[:, :3, 3]
before = np.linalg.norm(measured - nominal, axis=1)
h = c.holdout
print(f"held-out RMS {h['position_before'][0] * 1e6:.1f} µm → {h['position_after'][0] * 1e6:.2f} µm")
try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 3))
    ax.hist(before * 1e6, bins=30)
    ax.set_xlabel("held-out position error before calibration (µm)")
    ax.set_ylabel("poses")
    fig.tight_layout()
    out_png = tempfile.mktemp(suffix=".png")
    fig.savefig(out_png)
    print("plot:", out_png)
except ImportError:
    print("(matplotlib not installed: no plot)")

# 5. Export: the CLI's files (calibrated.yaml, calibrated.urdf, residual CSVs, report.html, …)
#    into a new folder, and the calibrated arm's IK from the model.
out = sys.argv[1] if len(sys.argv) > 1 else tempfile.mkdtemp(prefix="ta40-py-") + "/calibration"
print("wrote", c.write(out), "into", out)
target = ta40.fk(np.array([0.3, 0.4, -0.5, 0.2, 0.6, 0.1]))
print("calibrated-arm IK solutions:\n", ta40.ik_all(target, model=c))
