"""SALib's estimators re-implemented with numpy only (SALib is not a dependency of famvr), as a
reference for famvr's gsa (docs/model.md X13-X15, section 15): the formulas of

  SALib/SALib src/SALib/analyze/sobol.py  (commit 1c375488e1c85167929142fb54166eb35e4f99f6):
    Y = (Y - Y.mean()) / Y.std()                      # over every output of the design
    A = Y[0::step], B = Y[step-1::step], AB[:, j] = Y[j+1::step], BA[:, j] = Y[j+1+D::step]
    first_order  = mean(B * (AB - A)) / var(r_[A, B])
    total_order  = 0.5 * mean((A - AB) ** 2) / var(r_[A, B])
    second_order = mean(BAj * ABk - A * B) / var(r_[A, B]) - first_order(j) - first_order(k)
  SALib/SALib src/SALib/analyze/morris.py (same commit):
    ee = (y at the point where x_i is higher - y at the point where it is lower) / delta,
    delta = p / (2 (p - 1)); mu = mean(ee), mu_star = mean(|ee|), sigma = std(ee, ddof=1)

step = D + 2 (calc_second_order=False) or 2 D + 2 (True); np.var is the 1/n variance. Only the
point estimates: SALib's bootstrap draws its own resamples (numpy's generator), so its "_conf"
columns agree with famvr's in form (1.96 sd of the resamples), not to rounding.
"""

import numpy as np


def sobol_analyze(Y, D, calc_second_order):
    """S1, ST (length D) and S2 (D x D, NaN below the diagonal and without second order)."""
    Y = np.asarray(Y, dtype=float)
    step = 2 * D + 2 if calc_second_order else D + 2
    assert Y.size % step == 0
    Y = (Y - Y.mean()) / Y.std()
    A = Y[0::step]
    B = Y[step - 1::step]
    AB = np.column_stack([Y[j + 1::step] for j in range(D)])
    BA = np.column_stack([Y[j + 1 + D::step] for j in range(D)]) if calc_second_order else None
    V = np.var(np.r_[A, B])

    def first_order(ABj):
        return np.mean(B * (ABj - A)) / V

    S1 = np.array([first_order(AB[:, j]) for j in range(D)])
    ST = np.array([0.5 * np.mean((A - AB[:, j]) ** 2) / V for j in range(D)])
    S2 = np.full((D, D), np.nan)
    if calc_second_order:
        for j in range(D):
            for k in range(j + 1, D):
                Vjk = np.mean(BA[:, j] * AB[:, k] - A * B) / V
                S2[j, k] = Vjk - first_order(AB[:, j]) - first_order(AB[:, k])
    return S1, ST, S2


def morris_analyze(X, Y, num_levels):
    """mu, mu_star, sigma per column of X (trajectories of D + 1 rows, one factor moved per row)."""
    X = np.asarray(X, dtype=float)
    Y = np.asarray(Y, dtype=float)
    D = X.shape[1]
    delta = num_levels / (2.0 * (num_levels - 1))
    r = Y.size // (D + 1)
    ee = np.zeros((D, r))
    for t in range(r):
        x = X[t * (D + 1):(t + 1) * (D + 1)]
        y = Y[t * (D + 1):(t + 1) * (D + 1)]
        for m in range(D):
            change = x[m + 1] - x[m]
            i = int(np.flatnonzero(change)[0])
            up, lo = (y[m + 1], y[m]) if change[i] > 0 else (y[m], y[m + 1])
            ee[i, t] = (up - lo) / delta
    return ee.mean(axis=1), np.abs(ee).mean(axis=1), ee.std(axis=1, ddof=1)
