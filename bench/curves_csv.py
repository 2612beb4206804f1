"""What the bench scripts need of a run's curves.csv (written by shearbox run and study): its rows,
and linear interpolation along the shear displacement."""
import csv


def read_rows(path):
    """The rows of a curves.csv as dicts; ValueError if the file is not one (OSError if unreadable)."""
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows or "stage" not in rows[0]:
        raise ValueError(f"{path} is not a shearbox curves.csv")
    return rows


def interpolate(points, x):
    """Linear interpolation of (u, value) points, u increasing; None outside them."""
    for (u0, v0), (u1, v1) in zip(points, points[1:]):
        if u0 <= x <= u1:
            return v0 + (v1 - v0) * (x - u0) / (u1 - u0) if u1 > u0 else v1
    return None
