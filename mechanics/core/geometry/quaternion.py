"""Unit quaternions of the direction-cosine matrices, scalar first, as attitude software reads them.

The listed matrix A has rows X, Y, Z (orbital frame) and columns x, y, z (body axes), so v_orbital = A v_body:
A is the rotation that carries the orbital frame's axes onto the body's. Its quaternion q = [w, x, y, z] is the
one with A = R(q), R(q) the usual rotation matrix of a unit quaternion (Shuster, "A survey of attitude
representations", J. Astronaut. Sci. 41 (1993), eq. 125, with the passive matrix there being our A's transpose).
q and -q give the same rotation; we return the one with w > 0 (or, when w = 0, the first nonzero component > 0).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

Matrix = Sequence[Sequence[float]]


def rotation_of(q: Sequence[float]) -> list[list[float]]:
    """R(q) for a unit quaternion [w, x, y, z]: the matrix whose columns are the images of the axes.

    >>> rotation_of([1, 0, 0, 0])
    [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
    """
    w, x, y, z = q
    return [
        [w * w + x * x - y * y - z * z, 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), w * w - x * x + y * y - z * z, 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), w * w - x * x - y * y + z * z],
    ]


def quaternion(A: Matrix) -> tuple[float, float, float, float]:
    """The unit quaternion [w, x, y, z] with R(q) = A, by Shepperd's method (the largest of 4 w^2, 4 x^2, ... first).

    >>> [round(c, 12) for c in quaternion([[0, -1, 0], [1, 0, 0], [0, 0, 1]])]  # a quarter turn about z
    [0.707106781187, 0.0, 0.0, 0.707106781187]
    """
    a = [[float(v) for v in row] for row in A]
    trace = a[0][0] + a[1][1] + a[2][2]
    candidates = [trace, a[0][0], a[1][1], a[2][2]]
    k = max(range(4), key=lambda i: candidates[i])
    if k == 0:
        w = 0.5 * math.sqrt(max(0.0, 1.0 + trace))
        q = [w, (a[2][1] - a[1][2]) / (4 * w), (a[0][2] - a[2][0]) / (4 * w), (a[1][0] - a[0][1]) / (4 * w)]
    else:
        i = k - 1
        j, m = (i + 1) % 3, (i + 2) % 3
        v = 0.5 * math.sqrt(max(0.0, 1.0 + a[i][i] - a[j][j] - a[m][m]))
        q = [0.0, 0.0, 0.0, 0.0]
        q[1 + i] = v
        q[0] = (a[m][j] - a[j][m]) / (4 * v)
        q[1 + j] = (a[j][i] + a[i][j]) / (4 * v)
        q[1 + m] = (a[m][i] + a[i][m]) / (4 * v)
    norm = math.sqrt(sum(c * c for c in q))
    q = [c / norm for c in q]
    lead = next(c for c in q if c != 0.0)
    if lead < 0:
        q = [-c for c in q]
    return (q[0] + 0.0, q[1] + 0.0, q[2] + 0.0, q[3] + 0.0)
