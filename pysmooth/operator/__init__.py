"""The operator layer: the Laplacian ``K = diag(s) - W`` of a mesh, a graph
or a weight matrix, built once in C as CSR.

- ``.laplacian``: ``Laplacian`` (the operator) and its kernel handle;
- ``.build``: validation and the C builders (faces, edges, matrices);
- ``.reorder``: the breadth-first memory order and row gathers.
"""

from .build import BOUNDARIES, WEIGHTS
from .laplacian import Laplacian, OperatorKernel

__all__ = ["BOUNDARIES", "WEIGHTS", "Laplacian", "OperatorKernel"]
