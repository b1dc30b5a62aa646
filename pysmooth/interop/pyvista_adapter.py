"""``pyvista.PolyData``: ``points`` (n, 3) and the polygons of its padded
``faces`` array (triangles, quads or any mix of polygon sizes).

Lines and vertex cells of the PolyData are carried over but join no
vertices in the Laplacian; triangle strips are refused (``triangulate()``
the mesh first).  ``rebuild`` works on a deep copy (cells, point, cell and
field data) and writes the new points in the mesh's own precision
(float32 points stay float32: the float64 result rounded once).  Normal
arrays (the active normals, or arrays named "Normals") are recomputed with
PyVista's ``compute_normals``, the routine behind its ``point_normals`` and
``cell_normals``."""

from .base import MeshArrays, float_dtype, instance_of, new_coordinates, read_only
from .faces import unpad

NAME = "pyvista.PolyData"


def accepts(obj):
    return instance_of(obj, "pyvista", "PolyData")


def to_arrays(mesh):
    if mesh.n_strips:
        raise ValueError(
            f"this PolyData has {mesh.n_strips} triangle strips, which pysmooth does not read: "
            "smooth mesh.triangulate() instead"
        )
    V = read_only(mesh.points)
    F = unpad(mesh.faces)
    n = V.shape[0]
    dtype = float_dtype(V.dtype)

    def rebuild(V_new):
        V_new = new_coordinates(V_new, n, NAME)
        new = mesh.copy(deep=True)
        new.points = V_new.astype(dtype, copy=True)
        recompute_normals(new, has_faces=len(F) > 0)
        return new

    return MeshArrays(V, F, rebuild)


def normal_names(attributes):
    """The normal arrays of a PolyData's point or cell data."""
    names = [name for name in attributes.keys() if name == "Normals"]
    active = getattr(attributes, "active_normals_name", None)
    if active is not None and active not in names:
        names.append(active)
    return names


def recompute_normals(new, has_faces):
    """Replace the stale normal arrays of ``new`` with PyVista's normals
    of its current points, under the same names (the active ones stay
    active)."""
    point_names = normal_names(new.point_data)
    cell_names = normal_names(new.cell_data)
    if not (point_names or cell_names) or not has_faces:
        return
    # VTK's normals filter passes normals of its input through, or derives
    # point normals from given cell normals: give it the bare geometry
    bare = new.copy(deep=False)
    bare.clear_data()
    fresh = bare.compute_normals(
        point_normals=bool(point_names), cell_normals=bool(cell_names), split_vertices=False, inplace=False
    )
    for data, fresh_data, names in (
        (new.point_data, fresh.point_data, point_names),
        (new.cell_data, fresh.cell_data, cell_names),
    ):
        active = getattr(data, "active_normals_name", None)
        for name in names:
            data[name] = fresh_data["Normals"]
        if active is not None:
            data.active_normals_name = active
