#!/usr/bin/python3
"""Independent main-effects ANOVA for tests/calibration: ordinary least squares with dummy-coded factors
(numpy) and the F distribution of SciPy. Reads CSV lines "level_1,...,level_m,y" (0-based levels) from
argv[1]; prints one line per factor: "F p", then "SSE dfE".

Each factor's sum of squares is the increase of the residual sum of squares when its dummy columns are
dropped from the full model (a type-III comparison; for an orthogonal design it equals the level-means
formula, which is what the C++ code uses)."""
import sys

import numpy as np
from scipy import stats

rows = [list(map(float, line.split(","))) for line in open(sys.argv[1]) if line.strip()]
data = np.array(rows)
levels, y = data[:, :-1].astype(int), data[:, -1]
n, m = levels.shape


def design(skip=None):
    cols = [np.ones(n)]
    for j in range(m):
        if j == skip:
            continue
        for k in range(1, levels[:, j].max() + 1):
            cols.append((levels[:, j] == k).astype(float))
    return np.column_stack(cols)


def sse(x):
    beta, *_ = np.linalg.lstsq(x, y, rcond=None)
    r = y - x @ beta
    return float(r @ r), x.shape[1]


full_sse, full_p = sse(design())
df_e = n - full_p
ms_e = full_sse / df_e
for j in range(m):
    reduced_sse, reduced_p = sse(design(skip=j))
    df = full_p - reduced_p
    f = ((reduced_sse - full_sse) / df) / ms_e
    print(f"{f!r} {stats.f.sf(f, df, df_e)!r}")
print(f"{full_sse!r} {df_e}")
