"""famvr quickstart: actuator curves, a Figure 10 run and a small Figure 11 sweep, in one figure.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/quickstart.py [OUT_DIR]

writes OUT_DIR/quickstart.png (default: the current folder) and prints a short summary.
"""

import json
import os
import sys

import matplotlib

matplotlib.use(os.environ.get("MPLBACKEND", "Agg"))
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import famvr  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
out_dir = sys.argv[1] if len(sys.argv) > 1 else "."

# 1. The actuator model over numpy arrays (SI units): force-strain curves at five pressures.
fam = famvr.Actuator.load(os.path.join(ROOT, "data", "latex_fam.json"))
P = np.array([100e3, 200e3, 300e3, 450e3, 600e3])  # Pa
eps = np.linspace(0.0, 0.3, 301)
F = fam.force(P[:, None], eps[None, :])  # N, shape (5, 301): broadcasting
print(f"blocked force at 600 kPa: {fam.force(600e3, 0.0):.1f} N, free strain {fam.free_strain(600e3):.4f}")

# 2. Figure 10's slow lift with the under_eps controller (chatter at the transitions).
run = famvr.simulate(os.path.join(ROOT, "studies-data", "fig10.json"), run="batch_under_eps")["batch_under_eps"]
s, trace = run["summary"], run["trace"]
print(f"batch_under_eps: efficiency {s['efficiency']:.4f}, IAE {s['IAE_rad_s']:.4f} rad s, "
      f"{len(s['transitions'])} transitions, chatter {s['chatter']}")

# 3. A small sweep (Figure 11's study on a 6 x 2 x 3 grid): efficiency over lift duration.
with open(os.path.join(ROOT, "studies-data", "fig11.json")) as f:
    study = json.loads("".join(line for line in f if not line.lstrip().startswith("//")))
study["actuator"] = os.path.join(ROOT, "data", "latex_fam.json")
study["arm"] = os.path.join(ROOT, "data", "arm.json")
study["space"]["grid"][0]["count"] = 6
study["space"]["grid"][1].update({"from": 20, "to": 40, "count": 2})
table = famvr.sweep(study, frame=False, progress=False)
for scheme in ("batch", "orderly", "semu"):
    pick = table["scheme"] == scheme
    print(f"sweep {scheme}: median efficiency {np.median(table['efficiency'][pick]):.4f}")

fig, ax = plt.subplots(1, 3, figsize=(13, 3.8))
for p, f in zip(P, F):
    ax[0].plot(eps, f, label=f"{p / 1e3:g} kPa")
ax[0].set(xlabel="strain eps", ylabel="force F [N]", title="FAM force (E15, E26)")
ax[0].legend(fontsize=8)
ax[1].plot(trace["t_s"], trace["theta_des_deg"], "k--", label="desired")
ax[1].plot(trace["t_s"], trace["theta_deg"], label="arm")
ax[1].set(xlabel="t [s]", ylabel="theta [deg]", title="Figure 10: batch, under_eps")
ax[1].legend(fontsize=8)
for scheme in ("batch", "orderly", "semu"):
    pick = (table["scheme"] == scheme) & (table["trajectory.range_deg"] == 40)
    ax[2].semilogx(table["trajectory.duration_s"][pick], table["efficiency"][pick], "o-", label=scheme)
ax[2].set(xlabel="lift duration [s]", ylabel="efficiency", title="Figure 11 (40 deg lifts)")
ax[2].legend(fontsize=8)
fig.tight_layout()
png = os.path.join(out_dir, "quickstart.png")
fig.savefig(png, dpi=100)
print(f"wrote {png}")
