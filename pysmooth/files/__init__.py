"""Mesh files and output files, shared by the command line, the demo and
the reports.

- ``meshes``: pymeshlab's sample meshes, loading meshes (every file checked
  by ``pysmooth.filecheck`` before pymeshlab reads it), the formats
  pymeshlab writes, writing a smoothed mesh with every attribute, the
  encoding and the normals of its input;
- ``meshio_files``: the formats pymeshlab does not read or write (.vtu,
  .vtk, .msh, ...) through meshio, surfaces and volume meshes;
- ``layout``: what an input file holds that the loaded mesh does not say
  (text or binary, stored normals);
- ``atomic``: outputs written atomically (a target is complete or
  untouched; what an interrupted or killed write can leave is in
  docs/files.md).
"""

from .atomic import (
    STALE_AGE,
    TEMP_PREFIX,
    check_output_name,
    one_line,
    remove_stale_temporaries,
    savefig_atomic,
    signals_deferred,
    temporary_name,
    write_atomic,
    write_into_folder,
)
from .layout import ENCODED_FORMATS, ENCODINGS, encoding, has_vertex_normals, output_encoding
from .meshes import (
    MESH_FORMATS,
    SAVE_FORMATS,
    check_output_dir,
    check_output_path,
    check_writable_dir,
    load_mesh,
    load_meshset,
    meshset_from_arrays,
    sample_mesh_path,
    save_mesh_atomic,
    save_mesh_like,
    save_meshset,
    save_options,
    set_coordinates,
)
from .meshio_files import (
    MESHIO_READ_FORMATS,
    MESHIO_SAVE_FORMATS,
    check_volume_output,
    coordinates,
    mesh_kind,
    read_meshio,
    reads_with_meshio,
    replace_points,
    surface_arrays,
    volume_cells,
    write_meshio,
)

__all__ = [
    "ENCODED_FORMATS",
    "ENCODINGS",
    "MESHIO_READ_FORMATS",
    "MESHIO_SAVE_FORMATS",
    "MESH_FORMATS",
    "SAVE_FORMATS",
    "STALE_AGE",
    "TEMP_PREFIX",
    "check_output_dir",
    "check_output_name",
    "check_output_path",
    "check_writable_dir",
    "encoding",
    "has_vertex_normals",
    "load_mesh",
    "load_meshset",
    "mesh_kind",
    "meshset_from_arrays",
    "one_line",
    "output_encoding",
    "read_meshio",
    "reads_with_meshio",
    "remove_stale_temporaries",
    "replace_points",
    "sample_mesh_path",
    "save_mesh_atomic",
    "save_mesh_like",
    "save_meshset",
    "save_options",
    "savefig_atomic",
    "set_coordinates",
    "signals_deferred",
    "temporary_name",
    "volume_cells",
    "write_atomic",
    "write_into_folder",
    "write_meshio",
    "surface_arrays",
    "coordinates",
    "check_volume_output",
]
