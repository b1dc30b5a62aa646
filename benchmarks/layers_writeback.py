"""Ways of writing smoothed values back into a pymeshlab layer, timed
(best of --repeats) on create_sphere(subdiv=8) (655,362 vertices) and the
bunny subdivided to ~1M vertices; see pysmooth/meshlab/layers.py.

    python benchmarks/layers_writeback.py            # both meshes
    python benchmarks/layers_writeback.py --quick    # a 10k sphere

Rows (coordinates):
- "function": custom attributes + compute_coord_by_function, normals;
- "morph": scratch point cloud + compute_coord_linear_morphing, normals
  (what write_signal does; exact, read back);
- "new Mesh": pymeshlab.Mesh(Y, F, every attribute the constructor takes)
  + add_mesh, the layer replaced: loses selection, custom attributes,
  textures and the layer id, shown for its time only.
Colours: "function" (compute_color_by_function_per_vertex) against
"transfer" (scratch cloud + transfer_attributes_per_vertex).
"""

import argparse
import time

import numpy as np

from pysmooth.meshlab import layers


def best(fn, repeats):
    t = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        t.append(time.perf_counter() - t0)
    return min(t)


def make(name):
    import pymeshlab

    from pysmooth.files import sample_mesh_path

    ms = pymeshlab.MeshSet()
    if name == "sphere655k":
        ms.create_sphere(subdiv=8)
    elif name == "sphere10k":
        ms.create_sphere(subdiv=5)
    else:
        ms.load_new_mesh(sample_mesh_path("bunny.obj"))
        ms.meshing_surface_subdivision_midpoint(iterations=3, threshold=pymeshlab.PureValue(0.0016))
    ms.compute_color_perlin_noise_per_vertex()
    ms.compute_scalar_by_function_per_vertex(q="x*y")
    return ms


def main(argv=None):
    import pymeshlab

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args(argv)
    for name in ["sphere10k"] if args.quick else ["sphere655k", "bunny1M"]:
        ms = make(name)
        m = ms.current_mesh()
        V, F = m.vertex_matrix(), m.face_matrix()
        n = len(V)
        Y = V * 1.001 + 1e-4
        C = np.random.default_rng(0).random((n, 4))
        R = args.repeats

        def new_mesh():
            cur_id = ms.current_mesh_id()
            cur = ms.current_mesh()
            mesh = pymeshlab.Mesh(
                Y,
                F,
                v_normals_matrix=cur.vertex_normal_matrix(),
                f_normals_matrix=cur.face_normal_matrix(),
                v_scalar_array=cur.vertex_scalar_array(),
                v_color_matrix=cur.vertex_color_matrix(),
            )
            ms.add_mesh(mesh, cur.label())
            ms.compute_normal_per_face()
            ms.compute_normal_per_vertex()
            ms.delete_current_mesh()
            ms.set_current_mesh(cur_id)

        def copy_layer():
            cur_id = ms.current_mesh_id()
            ms.generate_copy_of_current_mesh()
            ms.delete_current_mesh()
            ms.set_current_mesh(cur_id)

        rows = [
            ("coord: function filter", lambda: layers.write_signal(ms, Y, "coord", method="function")),
            ("coord: morph (write_signal)", lambda: layers.write_signal(ms, Y, "coord")),
            ("coord: new Mesh + add_mesh (lossy)", new_mesh),
            ("color: function filter", lambda: layers.write_signal(ms, C, "color", method="function")),
            ("color: transfer (write_signal)", lambda: layers.write_signal(ms, C, "color")),
            ("scalar: function filter (write_signal)", lambda: layers.write_signal(ms, Y[:, 0], "scalar")),
            ("generate_copy_of_current_mesh (new layer)", copy_layer),
        ]
        print(f"\n{name}: {n} vertices, best of {R} (each row on a fresh MeshSet)")
        VC, Q = m.vertex_color_matrix(), m.vertex_scalar_array()
        for label, fn in rows:
            ms.clear()
            ms.add_mesh(pymeshlab.Mesh(V, F, v_scalar_array=Q, v_color_matrix=VC), name)
            print(f"  {label:44s} {best(fn, R) * 1e3:8.0f} ms", flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
