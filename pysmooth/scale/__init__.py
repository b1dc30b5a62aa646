"""Smoothing meshes too large for one call, or too many for one machine:
the mesh is cut into parts, each part is filtered with its N-ring halo on
its own (docs/design.md, "locality of a polynomial filter"), and the parts'
rows are put back together -- bit for bit the result of filtering the whole.

- ``partition``: parts in a breadth-first order and their halos;
- ``partitioned``: ``smooth_partitioned``, on threads or a Dask cluster.
"""

from .partition import Part, halo_parts
from .partitioned import smooth_partitioned

__all__ = ["Part", "halo_parts", "smooth_partitioned"]
