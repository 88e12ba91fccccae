"""Experimental and analytic references that the probes compare with (PHYSICS 6)."""
import math

import numpy as np

# Martin & Moyce 1952, column aspect n^2 = 2: surge front Z/L against T = t sqrt(2 g / L), for T <= 2.5
MARTIN_MOYCE_1952 = np.array([(0.41, 1.11), (0.85, 1.22), (1.19, 1.44), (1.42, 1.67), (1.63, 1.89), (1.83, 2.11),
                              (1.98, 2.33), (2.19, 2.57), (2.31, 2.78), (2.50, 3.00)])


def front_deviation(front, column_width, gravity):
    """Largest |Z/L - Martin & Moyce| over their points inside the simulated time, and how many were compared.

    ``front`` is a series [[t_s, Z_m], ...] of the leading edge's distance from the wall behind the column.
    """
    front = np.asarray(front, dtype=float)
    if len(front) < 2 or gravity <= 0.0:
        return None, 0
    times = MARTIN_MOYCE_1952[:, 0] / math.sqrt(2.0 * gravity / column_width)
    inside = times <= front[-1, 0]
    if not inside.any():
        return None, 0
    simulated = np.interp(times[inside], front[:, 0], front[:, 1]) / column_width
    return float(np.abs(simulated - MARTIN_MOYCE_1952[inside, 1]).max()), int(inside.sum())
