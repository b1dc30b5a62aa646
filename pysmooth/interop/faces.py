"""Face arrays as other libraries store them, turned into what
``Laplacian.from_mesh`` takes: an (m, k) array when every face has k
vertices, else a list of index arrays.

VTK and PyVista keep polygons in one flat "padded" array, each face's
vertex count before its indices: ``[3, i, j, k, 4, a, b, c, d, ...]``.
"""

import numpy as np


def is_padded(faces):
    """Whether faces is a flat (1-D) integer array, the padded layout."""
    return isinstance(faces, np.ndarray) and faces.ndim == 1 and np.issubdtype(faces.dtype, np.integer)


def unpad(flat):
    """The faces of a VTK / PyVista padded array ``[n0, i.., n1, j.., ...]``:
    an (m, k) view when every count is k, else a list of index arrays.
    ValueError when the counts do not walk the array exactly to its end."""
    a = np.asarray(flat)
    if a.ndim != 1 or not np.issubdtype(a.dtype, np.integer):
        raise ValueError(f"a padded face array is a flat integer array, got shape {a.shape} {a.dtype}")
    if a.size == 0:
        return np.zeros((0, 3), dtype=np.int64)
    k = int(a[0])
    if k >= 3 and a.size % (k + 1) == 0 and np.all(a[:: k + 1] == k):
        return a.reshape(-1, k + 1)[:, 1:]
    starts = []
    pos, size = 0, a.size
    counts = a.tolist()
    while pos < size:
        count = counts[pos]
        if count < 1 or pos + 1 + count > size:
            raise ValueError(
                f"not a padded face array [n0, i.., n1, j.., ...]: the count {count} at position {pos} "
                f"{'is not positive' if count < 1 else f'runs past the end ({size} entries)'}"
            )
        starts.append(pos)
        pos += 1 + count
    return [a[p + 1 : p + 1 + counts[p]] for p in starts]


def from_blocks(blocks):
    """Faces from blocks of (m_b, k_b) arrays, in order: one (m, k) array
    when every block has the same k, else a list of index arrays."""
    blocks = [np.asarray(b) for b in blocks]
    if not blocks:
        return np.zeros((0, 3), dtype=np.int64)
    if len({b.shape[1] for b in blocks}) == 1:
        return blocks[0] if len(blocks) == 1 else np.concatenate(blocks)
    return [row for b in blocks for row in b]
