"""Section geometry from coordinates: cross-sectional area and maximum thickness."""

import numpy as np


def area_coefficient(xy):
    """Enclosed section area over chord squared, by the shoelace formula.

    Parameters
    ----------
    xy : ndarray, (num_points, 2)
        Closed or open contour (the last point is joined to the first), any orientation,
        in any length unit; the chord is taken as the x extent of the contour.

    Returns
    -------
    float
        ``area / chord**2`` (the F1A thickness source uses ``area = area_coefficient * c**2``).
    """
    x, y = xy[:, 0], xy[:, 1]
    area = 0.5 * abs(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))
    chord = x.max() - x.min()
    return area / chord**2


def max_thickness(xy, num_samples=4001):
    """Maximum thickness over chord of a Selig-ordered contour (upper surface first)."""
    i_le = int(np.argmin(xy[:, 0]))
    upper = xy[: i_le + 1][::-1]
    lower = xy[i_le:]
    x0, x1 = xy[:, 0].min(), xy[:, 0].max()
    x = np.linspace(x0, x1, num_samples)
    t = np.interp(x, upper[:, 0], upper[:, 1]) - np.interp(x, lower[:, 0], lower[:, 1])
    return t.max() / (x1 - x0)
