"""Grid surfaces to and from triangle meshes (pymeshlab), so spline results
can be saved, viewed in MeshLab and compared with mesh filters."""
import numpy as np

__all__ = ["grid_faces", "heightfield_to_mesh", "parametric_to_mesh"]


def grid_faces(rows, cols, *, wrap_u=False):
    """Two triangles per cell of a ``rows x cols`` vertex grid (row-major
    vertex order), consistently oriented; ``wrap_u`` closes the first axis
    (a periodic parameter such as the angle of a surface of revolution)."""
    if rows < 2 or cols < 2:
        raise ValueError(f"a grid mesh needs at least 2 x 2 vertices, got {rows} x {cols}")
    r = np.arange(rows if wrap_u else rows - 1)
    c = np.arange(cols - 1)
    i, j = np.meshgrid(r, c, indexing="ij")
    i, j = i.ravel(), j.ravel()
    i1 = (i + 1) % rows
    v00, v01 = i * cols + j, i * cols + j + 1
    v10, v11 = i1 * cols + j, i1 * cols + j + 1
    return np.vstack([np.column_stack([v00, v10, v11]),
                      np.column_stack([v00, v11, v01])]).astype(np.int32)


def heightfield_to_mesh(z, *, x=None, y=None):
    """A pymeshlab.Mesh of the height field ``z`` (rows, cols), vertices at
    (x[j], y[i], z[i, j]) (default x = column index, y = row index)."""
    import pymeshlab
    z = np.asarray(z, dtype=np.float64)
    if z.ndim != 2:
        raise ValueError(f"a height field is a 2-D array, got shape {z.shape}")
    rows, cols = z.shape
    x = np.arange(cols, dtype=float) if x is None else np.asarray(x, dtype=float)
    y = np.arange(rows, dtype=float) if y is None else np.asarray(y, dtype=float)
    if x.shape != (cols,) or y.shape != (rows,):
        raise ValueError("x must have one value per column and y one per row")
    X, Y = np.meshgrid(x, y)
    v = np.column_stack([X.ravel(), Y.ravel(), z.ravel()])
    return pymeshlab.Mesh(vertex_matrix=v, face_matrix=grid_faces(rows, cols))


def parametric_to_mesh(xyz, *, wrap_u=False):
    """A pymeshlab.Mesh of a parametric grid surface ``xyz`` (U, V, 3)."""
    import pymeshlab
    xyz = np.asarray(xyz, dtype=np.float64)
    if xyz.ndim != 3 or xyz.shape[2] != 3:
        raise ValueError(f"a parametric grid is (U, V, 3), got shape {xyz.shape}")
    rows, cols, _ = xyz.shape
    return pymeshlab.Mesh(vertex_matrix=xyz.reshape(-1, 3),
                          face_matrix=grid_faces(rows, cols, wrap_u=wrap_u))
