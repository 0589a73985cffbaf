"""Figures of a famvr identify folder (docs/model.md section 18): the recorded angle against the
identified model (multiple shooting) with the residuals, and the held-out prediction (single shooting)
when the folder has validation.csv. Registered with reports/plot.py (famvr plot DIR)."""

import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from _common import num, read_csv, read_json  # noqa: E402
from figure_save import save_figure  # noqa: E402


def _columns(rows, *names):
    return [[num(r[n]) for r in rows] for n in names]


def identify(folder, fig_dir, captions):
    summary = read_json(os.path.join(folder, "identified.json"))
    t, measured, model, residual = _columns(read_csv(os.path.join(folder, "residuals.csv")), "t_s",
                                            "theta_measured_deg", "theta_model_deg", "residual_deg")
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(8, 6), sharex=True, gridspec_kw={"height_ratios": [2, 1]})
    top.plot(t, measured, ".", ms=1.5, color="0.5", label="measured")
    top.plot(t, model, color="tab:blue", lw=1.0, label="model (multiple shooting)")
    top.set_ylabel("theta [deg]")
    top.legend(loc="best")
    text = "\n".join(f"{k} = {v['value']:.4g} +- {1.96 * v['std_error']:.2g}" for k, v in summary["parameters"].items())
    top.text(0.02, 0.97, text, transform=top.transAxes, va="top", fontsize=8, family="monospace")
    bottom.plot(t, residual, lw=0.6, color="tab:red")
    bottom.axhline(0.0, color="0.3", lw=0.5)
    bottom.set_xlabel("t [s]")
    bottom.set_ylabel("model - measured [deg]")
    bottom.set_title(f"residual RMS {summary['residual_rms_deg']:.3g} deg", fontsize=9)
    save_figure(fig, fig_dir, "identify_fit.png", captions,
                "Identification (docs/model.md X31): the recorded angle, the identified model and the residuals; "
                "the estimates with their 95 % intervals.", label="plot_identify.py")
    if os.path.exists(os.path.join(folder, "validation.csv")):
        t, measured, model = _columns(read_csv(os.path.join(folder, "validation.csv")), "t_s", "theta_measured_deg",
                                      "theta_model_deg")
        fig, ax = plt.subplots(figsize=(8, 4))
        ax.plot(t, measured, ".", ms=1.5, color="0.5", label="measured (held out)")
        ax.plot(t, model, color="tab:green", lw=1.0, label="identified model (single shooting)")
        v = summary["validation"]
        ax.set_title(f"held-out prediction: fit {v['fit_percent']:.2f} %, RMSE {v['rmse_deg']:.3g} deg", fontsize=10)
        ax.set_xlabel("t [s]")
        ax.set_ylabel("theta [deg]")
        ax.legend(loc="best")
        save_figure(fig, fig_dir, "identify_validation.png", captions,
                    "Held-out prediction of the identified plant (single shooting from the first samples): "
                    "NRMSE fit % as MATLAB's compare.", label="plot_identify.py")


def register(reg):
    """reports/plot.py's hook: famvr identify folders."""
    reg("identify", lambda d: os.path.exists(os.path.join(d, "identified.json")),
        lambda F, d: identify(d, F.fig_dir, F.captions))
