/*
 * pysmooth.h -- the one public header of the pysmooth C library.
 *
 * Signal processing on meshes, graphs and grids (Taubin, Zhang, Golub,
 * "Optimal surface smoothing as filter design"; Gross, Kleiner, "Wiener
 * Splines").  Portable C99.
 *
 * Conventions, valid for every function below unless its comment says
 * otherwise:
 *  - Every function returns an int error code: PS_OK (0) or one of the
 *    PS_E* codes; ps_strerror() turns a code into a sentence.  Nothing
 *    aborts, nothing prints.
 *  - All buffers are owned by the caller.  Array lengths and capacities
 *    are given in elements.  Scratch buffers are `void *work, size_t
 *    work_bytes` and every *_work_size function counts bytes; a scratch
 *    buffer needs no initialisation, only the alignment malloc gives (that
 *    of double and int64_t).  (The filters' work is not such a scratch but
 *    a second signal, typed and shaped like x.)  No function keeps a
 *    pointer after it returns.
 *  - Sizes: every array a function is given must fit in memory, i.e. its
 *    byte count (the product of its counts and element size) is at most
 *    PTRDIFF_MAX; counts or strides whose products exceed that are refused
 *    with PS_EINVAL before any arithmetic on them could wrap.
 *  - Aliasing: a buffer a function writes (an output or a scratch) must not
 *    overlap another buffer of the call, read or written, except where the
 *    comment allows it (such as "x may equal y", which means the same
 *    array, not a shifted one).  This is checked, in O(1) from the
 *    addresses and sizes, and refused with PS_EINVAL (for strided views the
 *    range from the lowest to the highest element counts); single values
 *    written through a pointer (a count, a bound, a plan) are not checked.
 *  - Arguments are checked before anything is written: on an argument
 *    error the outputs are left as they were (exceptions are named).
 *  - There is no global mutable state: every function is reentrant and
 *    thread-safe as long as two threads do not write the same buffer.
 *  - Signals are row-major (n, d) arrays of doubles: row i holds the d
 *    values of vertex i (coordinates, colours, scalars, ...).
 *
 * The block between PS_CDEF_BEGIN and PS_CDEF_END is also read by the cffi
 * build of the Python package, so it holds only plain declarations and
 * integer #defines.
 */
#ifndef PYSMOOTH_H
#define PYSMOOTH_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* PS_CDEF_BEGIN */

/* ---------------------------------------------------------------- errors */

#define PS_VERSION_MAJOR 0
#define PS_VERSION_MINOR 3

#define PS_OK 0
#define PS_EINVAL 1       /* an argument is out of its documented range    */
#define PS_ENULL 2        /* a required pointer is NULL                    */
#define PS_EINDEX 3       /* a vertex index is negative or >= n            */
#define PS_ENONFINITE 4   /* an input value is NaN or infinite             */
#define PS_ECAPACITY 5    /* an output buffer is smaller than needed       */
#define PS_ENOTTRI 6      /* the operation needs triangles only            */
#define PS_EDEGENERATE 7  /* zero-length edge or non-positive weight sum   */
#define PS_ECANCELLED 8   /* the progress callback asked to stop           */
#define PS_ENOMEM 9       /* an allocation failed (FFT/spline plans only)  */

/* A sentence describing the error code; never NULL, static storage. */
const char *ps_strerror(int code);

/* The library version as MAJOR * 1000 + MINOR (API and ABI version). */
int ps_version(void);

/* Progress callback: called by long kernels between chunks of work with
 * the number of mat-vecs done and the total.  Return 0 to go on, non-zero
 * to stop: the kernel then returns PS_ECANCELLED (outputs are undefined). */
typedef int (*ps_progress_fn)(void *ctx, int64_t done, int64_t total);

/* -------------------------------------------------------------- operator */

/*
 * The Laplacian operator K = diag(s) - W, stored as CSR of the off-diagonal
 * weights W plus the diagonal s (docs/core.md: s_i is the sum of the
 * weights of row i, 0 for an empty neighbourhood).
 *   (K x)_i = s_i x_i - sum_j w_ij x_j
 * If val is NULL every entry of row i has the weight rowscale[i] (uniform
 * weights); otherwise val[k] is the weight of entry k and rowscale is
 * unused (may be NULL).  The col entries of a row are distinct and differ
 * from the row; they need not be sorted (the builders keep them in the
 * order the faces first name them).
 */
typedef struct ps_operator {
    int64_t n;               /* number of rows (vertices)                 */
    const int64_t *rowptr;   /* n + 1 offsets into col / val              */
    const int32_t *col;      /* rowptr[n] column indices                  */
    const double *val;       /* rowptr[n] weights, or NULL (uniform)      */
    const double *rowscale;  /* n weights per row when val is NULL        */
    const double *diag;      /* n diagonal entries s_i                    */
} ps_operator;

#define PS_WEIGHTS_UNIFORM 0        /* w_ij = 1 / |i*|                     */
#define PS_WEIGHTS_COTANGENT 1      /* w_ij = A_ij / sum_j A_ij, cotangents */
#define PS_WEIGHTS_INVERSE_LENGTH 2 /* w_ij ~ 1 / |x_i - x_j| (Fujiwara)   */

#define PS_BOUNDARY_GRAPH 0   /* plain first-order neighbourhoods         */
#define PS_BOUNDARY_FIXED 1   /* vertices on a boundary edge do not move  */
#define PS_BOUNDARY_MESHLAB 2 /* VCG's Taubin/Laplacian rule (see below)  */

/*
 * Face-vertex incidence of a polygon mesh, in CSR form: face f uses the
 * vertices fvert[fstart[f] .. fstart[f+1]-1], in order; its edges join
 * consecutive vertices and the last to the first.  When every face has the
 * same number of vertices (a triangle mesh, say) fstart may be NULL and
 * arity gives that number (>= 1): face f is fvert[arity f .. arity f +
 * arity - 1].  arity is ignored when fstart is given, so an initialiser
 * that leaves it 0 keeps the CSR form.
 */
typedef struct ps_faces {
    int64_t nfaces;
    const int64_t *fstart;  /* nfaces + 1 offsets, fstart[0] == 0; or NULL */
    const int32_t *fvert;   /* fstart[nfaces] (or nfaces * arity) indices */
    int64_t arity;          /* vertices per face when fstart is NULL     */
} ps_faces;

/*
 * Upper bound of the number of CSR entries ps_laplacian_from_faces may
 * write: twice the number of face edges.  Reads faces->fstart only (all of
 * it: O(nfaces)).
 * Errors: PS_ENULL (fvert, or fstart with arity < 1, missing for
 * nfaces > 0), PS_EINVAL (negative counts, fstart[0] != 0, a decreasing
 * fstart, more indices than fit in memory).
 */
int ps_faces_entry_bound(const ps_faces *faces, int64_t *bound);

/*
 * Size in bytes of the scratch buffer ps_laplacian_from_faces and
 * ps_laplacian_from_edges want for n vertices, to build with all the
 * threads the calling thread would use (T <= 8, see ps_set_num_threads):
 * T * n * 12 + n * 8 (rows are merged in place, so the entry capacity does
 * not enter).  A smaller buffer makes the build use fewer threads; one
 * thread needs n * 20 (less is PS_ECAPACITY).  The result is bitwise the
 * same for every thread count.
 * 0 for negative n; SIZE_MAX when the size does not fit in size_t (no
 * buffer is that large, so the builders then fail with PS_ECAPACITY).
 */
size_t ps_laplacian_work_size(int64_t n);

/*
 * What the builders build: the inputs besides the topology.
 *  weights   PS_WEIGHTS_*; COTANGENT needs triangles (else PS_ENOTTRI).
 *  boundary  PS_BOUNDARY_*.  A boundary edge is an edge in exactly one
 *            face; edges in two or more faces are interior.
 *            MESHLAB: uniform weights counting an edge once per incident
 *            face, except that a vertex on a boundary edge averages itself
 *            and its neighbours across boundary edges only:
 *            (Kx)_i = x_i - (x_i + sum_b x_b) / (1 + nb).  Only UNIFORM
 *            weights are accepted with MESHLAB.  MeshLab's Taubin filter
 *            also rounds lambda and mu to float: see ps_round_to_float.
 *  vertices  n x 3 coordinates; needed for COTANGENT and INVERSE_LENGTH,
 *            may be NULL for UNIFORM.
 *  fixed     n flags or NULL; a non-zero flag empties row i (vertex fixed).
 *  flags     reserved for later options: must be 0 (else PS_EINVAL).
 * The defaults are all zero: UNIFORM weights, the GRAPH rule, no vertices,
 * nothing fixed.  So `ps_build_options opt = {0};` and
 * ps_build_options_init(&opt) give the same options, and a builder given
 * opt = NULL uses them too.
 */
typedef struct ps_build_options {
    int weights;                 /* PS_WEIGHTS_*, default UNIFORM (0)      */
    int boundary;                /* PS_BOUNDARY_*, default GRAPH (0)       */
    const double *vertices;      /* n x 3 coordinates, or NULL             */
    const unsigned char *fixed;  /* n flags, or NULL                       */
    unsigned int flags;          /* 0                                      */
} ps_build_options;

/* Sets *opt to the defaults (all fields zero).  Errors: PS_ENULL. */
int ps_build_options_init(ps_build_options *opt);

/*
 * Where the builders write, all buffers owned by the caller.  Filled in by
 * the caller:
 *  rowptr         n + 1 offsets (required).
 *  col, val       capacity entries each (use ps_faces_entry_bound, or
 *                 2 * ne for edges); col may be NULL when capacity is 0.
 *                 val may be NULL with UNIFORM weights, which saves its
 *                 memory: rows then get only rowscale, and a row whose
 *                 weights differ (MESHLAB rule with edges in different
 *                 numbers of faces, i.e. non-manifold edges) makes the call
 *                 fail with PS_ECAPACITY: call again with val.
 *  capacity       entries col (and val) hold, >= 0.
 *  rowscale, diag n entries each (required).
 *  mass           n entries or NULL: the diagonal M in which K is
 *                 self-adjoint, the row sums of the symmetric A with
 *                 W = M^-1 A; for MESHLAB, or with fixed or boundary-fixed
 *                 rows, M does not exist and mass is filled with the row
 *                 sums anyway.
 *  boundary_flag  n entries or NULL: 1 for vertices on a boundary edge.
 * Written by a successful build (left as they were on an error):
 *  nnz            entries written, rowptr[n] (<= capacity).
 *  nempty         rows without entries (fixed, boundary-fixed, isolated).
 *  uniform        1 when every row has equal weights, so val may be
 *                 dropped and rowscale used instead; else 0.
 */
typedef struct ps_build_output {
    int64_t *rowptr;
    int32_t *col;
    double *val;
    int64_t capacity;
    double *rowscale;
    double *diag;
    double *mass;
    unsigned char *boundary_flag;
    int64_t nnz;
    int64_t nempty;
    int uniform;
} ps_build_output;

/*
 * Builds the operator of a polygon mesh with n vertices (options: see
 * ps_build_options; NULL for the defaults) into *out, with the scratch
 * work of work_bytes bytes (ps_laplacian_work_size).
 * Self-edges (repeated vertex in a face) are dropped; repeated faces count
 * as separate faces.  Vertices no face uses get empty rows.
 * The outputs (col and val: as many entries as ps_faces_entry_bound) and
 * the scratch must not overlap each other or the faces and options' arrays.
 * Errors: PS_ENULL, PS_EINVAL, PS_EINDEX, PS_ENONFINITE, PS_ENOTTRI,
 * PS_ECAPACITY, PS_EDEGENERATE (zero-length edge with INVERSE_LENGTH, or a
 * cotangent row whose weights sum to <= 0 or cancel to <= 1e-6 of the sum of
 * their absolute values).
 */
int ps_laplacian_from_faces(int64_t n, const ps_faces *faces,
                            const ps_build_options *opt, void *work,
                            size_t work_bytes, ps_build_output *out);

/*
 * Builds the operator of a graph with n vertices and ne undirected edges
 * edges[2e], edges[2e+1].  opt->weights: UNIFORM or INVERSE_LENGTH (vertices
 * n x 3 needed).  opt->boundary GRAPH or FIXED (FIXED: vertices of degree
 * one, such as the ends of an open curve, do not move).  Duplicate edges and
 * self-edges are dropped.  out->capacity >= 2 * ne.  Otherwise as
 * ps_laplacian_from_faces.
 */
int ps_laplacian_from_edges(int64_t n, int64_t ne, const int32_t *edges,
                            const ps_build_options *opt, void *work,
                            size_t work_bytes, ps_build_output *out);

/* --------------------------------------------------------------- creases */

/*
 * The crease-preserving uniform Laplacian of a polygon mesh (docs/domains.md,
 * "Creases").  An edge is a feature edge when it is not in exactly two faces
 * (boundary, non-manifold), or when the angle between the unit normals of its
 * two faces (one flipped when both faces run the edge the same way, so the
 * faces need not be consistently oriented) exceeds angle degrees; next to a
 * face of zero normal an edge of two faces is not a feature edge.  Counting
 * the feature edges at each vertex: 0, the vertex averages all its
 * neighbours (PS_CREASE_FREE); 2, it averages its two neighbours along them
 * (PS_CREASE_CURVE); 1 or 3 and more, its row is empty (PS_CREASE_CORNER).
 */
#define PS_CREASE_FREE 0
#define PS_CREASE_CURVE 1
#define PS_CREASE_CORNER 2

/*
 *  angle     the feature angle in degrees, in [0, 180) (else PS_EINVAL).
 *  vertices  n x 3 coordinates: the face normals are their Newell area
 *            vectors (sum over the corners of cross(v_c, v_next)).
 *  normals   nfaces x 3 face normals of any length (e.g. filtered ones: the
 *            Python layer detects creases on a denoised copy), or NULL to use
 *            vertices.  One of the two must be given; normals wins.
 *  fixed     n flags or NULL; a non-zero flag empties row i.
 *  flags     reserved: must be 0.
 */
typedef struct ps_crease_options {
    double angle;
    const double *vertices;
    const double *normals;
    const unsigned char *fixed;
    unsigned int flags;
} ps_crease_options;

/* Sets *opt to the defaults: angle 45, no arrays, flags 0.  Errors: PS_ENULL. */
int ps_crease_options_init(ps_crease_options *opt);

/*
 * Bytes of scratch ps_crease_laplacian needs for n vertices, nfaces faces and
 * ncorners face vertices (fstart[nfaces], or nfaces * arity):
 * 32 ncorners + 8 (n + 1) + n (rounded up to 8) + 24 nfaces.  0 for a
 * negative count; SIZE_MAX when it does not fit in size_t.
 */
size_t ps_crease_work_size(int64_t n, int64_t nfaces, int64_t ncorners);

/*
 * Builds the crease-preserving operator into *out (see ps_build_output):
 * rows with uniform weights (rowscale 1/|row|, diag 1; empty rows 0), each
 * row's columns in increasing order, out->uniform = 1; val, when not NULL, is
 * filled with the rows' weights; mass, when not NULL, gets each row's number
 * of entries (the row sums of the 0/1 matrix A; K is self-adjoint in it only
 * when no vertex is a curve, corner or fixed vertex); boundary_flag marks the
 * vertices on an edge of one face.  vertex_class: n entries or NULL, each
 * vertex's PS_CREASE_* kind.  The capacity must hold the entries written
 * (ps_faces_entry_bound always suffices).  Self-edges are dropped; repeated
 * faces count as separate faces.  O(n + ncorners), one thread; the result
 * is that of pysmooth.operator.creases bit for bit (the same arithmetic in
 * the same order).
 * Errors: PS_ENULL, PS_EINVAL (angle, n, flags, overlapping buffers),
 * PS_EINDEX, PS_ENONFINITE (a non-finite vertex, or normal when given),
 * PS_ECAPACITY (work or capacity too small).
 */
int ps_crease_laplacian(int64_t n, const ps_faces *faces, const ps_crease_options *opt,
                        void *work, size_t work_bytes, ps_build_output *out,
                        unsigned char *vertex_class);

/*
 * Bytes of scratch ps_crease_normals needs to run on all the threads the
 * calling thread would use (T <= 8, see ps_set_num_threads):
 * 8 (n + 1) + 4 ncorners (rounded up to 8) + 56 nfaces + T * 8 nfaces.  A
 * smaller buffer makes it use fewer threads; one thread needs T = 1 (less is
 * PS_ECAPACITY).  The result is bitwise the same for every thread count.
 * 0 for a negative count; SIZE_MAX when it does not fit in size_t.
 */
size_t ps_crease_normals_work_size(int64_t n, int64_t nfaces, int64_t ncorners);

/*
 * Bilateral filtering of the face normals of a polygon mesh (the crease
 * detection of docs/domains.md, "Creases"), into normals (nfaces x 3).
 * Starts from the unit Newell normals of the faces; each of the iterations
 * replaces the unit normal n_i of face i by the normalised sum over the faces
 * j sharing a vertex with i (i included), in increasing j, of
 *   area_j exp(-|c_i - c_j|^2 / (2 h^2)) exp((n_i . n_j - 1) / sigma_normal^2) n_j
 * (area_j: the length of face j's Newell vector, c: the face centroids); a
 * sum of zero length keeps the normal it had.  After the last iteration the
 * normals of zero-area faces are set to zero (with iterations == 0 they are
 * zero already).  h > 0 and sigma_normal > 0 finite, iterations >= 0,
 * nfaces <= INT32_MAX (else PS_EINVAL).  O(iterations * the number of such
 * face pairs), on up to 8 threads (above 65536 faces); the same arithmetic
 * in the same order as pysmooth.operator.creases's numpy filter.
 * Errors: PS_ENULL, PS_EINVAL, PS_EINDEX, PS_ECAPACITY (work too small),
 * PS_ENONFINITE: a vertex, or coordinates so large that a face's area or
 * centroid overflows (normals untouched), or the weighted sums of an
 * iteration overflow (normals are then undefined).
 */
int ps_crease_normals(int64_t n, const ps_faces *faces, const double *vertices,
                      int64_t iterations, double h, double sigma_normal, void *work,
                      size_t work_bytes, double *normals);

/*
 * Bytes of scratch ps_operator_check needs for n rows: n * 4 (a marker per
 * column, 40 MB for 10^7 rows).  0 for negative n; SIZE_MAX when it does not
 * fit in size_t.
 */
size_t ps_operator_check_work_size(int64_t n);

/*
 * Checks everything the operator comment above promises: sizes, rowptr
 * starting at 0 and monotone, column indices in range, distinct within a
 * row and different from the row, finite weights and diagonal.  One pass,
 * O(n + entries) time; work (work_bytes >= ps_operator_check_work_size(n),
 * may be NULL when that is 0, must not overlap K's arrays) holds the
 * per-column markers that find repeated columns without sorting.
 * Returns PS_OK or the first error found: PS_ENULL, PS_EINVAL (sizes,
 * rowptr, a repeated column or one equal to its row), PS_EINDEX (a column
 * out of range), PS_ENONFINITE, PS_ECAPACITY (work too small).
 */
int ps_operator_check(const ps_operator *K, void *work, size_t work_bytes);

/*
 * A breadth-first (Cuthill-McKee) vertex order of the graph (rowptr, col)
 * with n vertices, for cache locality: order[new] = old and
 * inverse[old] = new (both n entries, written).  Components are numbered
 * one after the other, each from its lowest-numbered vertex.
 * Errors: PS_EINVAL (n out of range, rowptr not starting at 0 or
 * decreasing), PS_ENULL, PS_EINDEX (a column outside 0 .. n-1).  The graph
 * is checked before order and inverse are written.
 */
int ps_bfs_order(int64_t n, const int64_t *rowptr, const int32_t *col,
                 int32_t *order, int32_t *inverse);

/*
 * Writes K renumbered by order / inverse (as from ps_bfs_order): row r of
 * the result is row order[r] of K with its columns mapped through inverse,
 * entries kept in their order, so filters give bitwise equal results in
 * either numbering.  Outputs: rowptr (n + 1), col and val (K's entry count;
 * val must be NULL exactly when K->val is), rowscale (n), diag (n).
 * order must be a permutation of 0 .. n-1 and inverse its inverse
 * (inverse[order[r]] = r), checked in O(n); K's rowptr and columns are
 * checked as by ps_bfs_order, all before anything is written.
 * Errors: PS_ENULL, PS_EINVAL (n, val, rowptr, order not a permutation or
 * inverse not its inverse), PS_EINDEX (an order entry or a column outside
 * 0 .. n-1).
 */
int ps_operator_permute(const ps_operator *K, const int32_t *order,
                        const int32_t *inverse, int64_t *rowptr, int32_t *col,
                        double *val, double *rowscale, double *diag);

/*
 * ps_bfs_order and ps_operator_permute in one sweep over K: writes the
 * same order and inverse (n entries each) and the same renumbered operator
 * (outputs as ps_operator_permute), reading each row of K once (after a
 * check of K's rowptr and columns as by ps_bfs_order).
 * Errors: PS_ENULL, PS_EINVAL, PS_EINDEX.
 */
int ps_operator_bfs_renumber(const ps_operator *K, int32_t *order,
                             int32_t *inverse, int64_t *rowptr, int32_t *col,
                             double *val, double *rowscale, double *diag);

/*
 * The rows of K sorted by their number of entries within each window of
 * PS_ORDER_WINDOW consecutive rows (the last window may be shorter), rows
 * of equal length kept in their order, written as ps_operator_permute
 * writes K renumbered by that sort (rowptr n + 1; col and val K's entry
 * count, val NULL exactly when K->val is; rowscale, diag n).  Every row
 * stays within its window, so the locality of K's numbering is kept, and
 * a row loop meets runs of rows of one length, whose loop exits the
 * processor predicts: where row lengths vary in no pattern (a subdivided
 * mesh), a filter pass is about a sixth faster.  Entries keep their order,
 * so filters give bitwise the same results.  order and inverse (n entries
 * each; row r of K belongs to vertex order[r], inverse its inverse, as
 * from ps_operator_bfs_renumber) are rewritten in place for the sorted
 * rows.  work: n int32 entries of scratch.  Errors, all found before
 * anything is written: as ps_operator_permute, PS_ENULL (work),
 * PS_ECAPACITY (work_bytes below 4 n), PS_EINVAL (order, inverse or work
 * overlapping each other or an output).
 */
int ps_operator_sort_windows(const ps_operator *K, int32_t *order, int32_t *inverse,
                             int64_t *rowptr, int32_t *col, double *val, double *rowscale,
                             double *diag, void *work, size_t work_bytes);

/*
 * A mesh's vertices in two halves, for numbering each by its own thread
 * (ps_operator_bfs_renumber_parts): part[v] = 0 for the vertices in the
 * lower half along the longest side of their bounding box, 1 for the
 * others (the first of equally long sides).  The split lies between two
 * of 1024 equal bins of that side: part 0 holds at least half the
 * vertices, and no vertex of part 1 lies below one of part 0 along the
 * side.  vertices: n x 3 doubles; part: n bytes.
 * Errors: PS_EINVAL (n out of range, part overlapping vertices), PS_ENULL,
 * PS_ENONFINITE (a coordinate not finite; part is then not written).
 */
int ps_split_vertices(int64_t n, const double *vertices, unsigned char *part);

/*
 * ps_operator_bfs_renumber in parts: the vertices v with part[v] == 0
 * numbered first, then those of part 1, and so on in increasing part
 * value, each part in breadth-first order over the edges between two of
 * its own vertices (components from their lowest-numbered vertex); K
 * renumbered so written as by ps_operator_bfs_renumber (outputs as
 * ps_operator_permute).  Each part is swept by one thread (on the
 * 10^6-vertex subdivided bunny split by ps_split_vertices, two threads
 * took about two thirds of the time of one sweep); the result does not
 * depend on the thread count.  With one part value for all vertices it
 * is ps_operator_bfs_renumber's.  part: n bytes.
 * Errors: as ps_operator_bfs_renumber, PS_ENULL (part), PS_EINVAL (part
 * overlapping an output).
 */
int ps_operator_bfs_renumber_parts(const ps_operator *K, const unsigned char *part,
                                   int32_t *order, int32_t *inverse, int64_t *rowptr,
                                   int32_t *col, double *val, double *rowscale, double *diag);

/* The window of ps_operator_sort_windows. */
#define PS_ORDER_WINDOW 16

/*
 * y[r] = x[index[r]] for rows of row_bytes bytes, r = 0 .. n-1: moves a
 * signal between the vertex numbering and an operator's internal one.
 * y must not overlap x (x == y included) or index.  Errors: PS_EINVAL (n,
 * n * row_bytes beyond PTRDIFF_MAX, an overlap), PS_ENULL, PS_EINDEX (an
 * index outside 0 .. n-1, found before y is written).
 */
int ps_gather_rows(int64_t n, size_t row_bytes, const int32_t *index,
                   const void *x, void *y);

/* ----------------------------------------------------------------- apply */

/*
 * Common contract of the kernels below: K must be a valid operator (built
 * by the functions above or accepted once by ps_operator_check; only its
 * pointers and sizes are checked again).  K and the coefficients are only
 * read, so one operator may serve any number of threads at once; each call
 * needs its own y and work.  work must not overlap x or y, and y and work
 * must not overlap the arrays of K (PS_EINVAL); y may equal x but not
 * overlap it otherwise.  x is never written unless it is also y.  On an
 * argument error (PS_ENULL, PS_EINVAL, PS_ENONFINITE for a coefficient or
 * alpha) nothing is written; the signal values themselves are not checked
 * (NaN in, NaN out).
 *
 * Empty rows: a row with no entries and diag 0 (a fixed vertex, a vertex
 * no face uses) is an eigenvector of K for k = 0, so the filters give it
 * f(0) x_i.  When f(0) = 1, which the product form always has and a
 * Chebyshev series has when |c[0] + ... + c[degree] - 1| < 1e-12 (summed in
 * that order), such rows of y are the bits of x exactly, whatever rounding
 * the recurrence would add (for a normalised low-pass the running sum of
 * c_j x_i can miss x_i by an ulp).  Otherwise they get the computed f(0)
 * x_i.  Either way the other rows are unaffected.
 */

/* y = K x for (n, d) signals.  x and y must not overlap. */
int ps_matvec(const ps_operator *K, int64_t d, const double *x, double *y);

/*
 * Product form (the lambda-mu algorithm, Fig. 3 of the paper):
 *   y = prod_{j=0}^{nsteps-1} (I - s[j] K) x
 * x (n, d) is read, y (n, d) receives the result, work is a third (n, d)
 * signal.  x may equal y.  Empty rows come out as they went in.  progress
 * may be NULL; it is called about every `chunk` factors (chunk <= 0: never).
 */
int ps_filter_product(const ps_operator *K, int64_t d, int64_t nsteps,
                      const double *s, const double *x, double *y,
                      double *work, ps_progress_fn progress, void *ctx,
                      int64_t chunk);

/*
 * Chebyshev series with the three-term recurrence (Fig. 9 of the paper):
 *   y = sum_{j=0}^{degree} c[j] T_j(I - alpha K) x
 * alpha = 2 / kmax maps k in [0, kmax] onto t = 1 - alpha k in [-1, 1];
 * alpha = 1/2 is the paper's convention T_j(1 - k/2).
 * Each degree is one fused pass over memory.  x is read, y receives the
 * result (x may equal y), work holds two (n, d) signals.  Progress as above.
 */
int ps_filter_chebyshev(const ps_operator *K, int64_t d, int64_t degree,
                        const double *c, double alpha, const double *x,
                        double *y, double *work, ps_progress_fn progress,
                        void *ctx, int64_t chunk);

/*
 * One step of the Chebyshev recurrence that spectral moments are made of
 * (paper section 6; mu_j = <x, T_j(S) x>_M with S = I - alpha K):
 *   t_new = 2 S t1 - t0, written over t0, and for every column c
 *   dots[c]     = sum_i mass_i t_new[i, c] t1[i, c]
 *   dots[d + c] = sum_i mass_i t_new[i, c]^2
 * (mass NULL: all ones).  The sums are taken over blocks of
 * PS_MOMENT_BLOCK rows, then over the blocks in order, so they are bitwise
 * the same for every thread count.  work is a scratch of work_bytes >=
 * ps_moment_work_size(n, d) bytes (2 d doubles per block; 0 for n = 0, when
 * work may be NULL; SIZE_MAX when it does not fit in size_t).  t1, t0 (n, d
 * each), dots and work must not overlap, and mass (n) must not overlap
 * what is written (t0, dots, work): PS_EINVAL.
 * Errors: PS_ENULL, PS_EINVAL, PS_ENONFINITE (alpha), PS_ECAPACITY (work).
 */
#define PS_MOMENT_BLOCK 2048
size_t ps_moment_work_size(int64_t n, int64_t d);
int ps_chebyshev_moment_step(const ps_operator *K, int64_t d, double alpha,
                             const double *t1, double *t0, const double *mass,
                             double *dots, void *work, size_t work_bytes);

/*
 * The same step for vertex coordinates (d = 3), with each row's component
 * along a direction instead of the sums:
 *   t_new = 2 S t1 - t0, written over t0 (n x 3, the bits of
 *   ps_chebyshev_moment_step), and
 *   comp[i] = (t_new[i,0] dirs[i,0] + t_new[i,2] dirs[i,2]) + t_new[i,1] dirs[i,1]
 * in that order (numpy's einsum("ni,ni->n") order on AVX-512 machines,
 * which pysmooth's Python layer keeps on every machine).  Rows are
 * independent: the same bits for every thread count.  t0 and comp must not
 * overlap each other, t1, dirs or the arrays of K: PS_EINVAL.
 * Errors: PS_ENULL, PS_EINVAL, PS_ENONFINITE (alpha).
 */
int ps_chebyshev_normal_step(const ps_operator *K, double alpha, const double *t1,
                             double *t0, const double *dirs, double *comp);

/*
 * One step of the Lanczos recurrence for the largest eigenvalues of K,
 * self-adjoint in <x, y>_M = sum_i mass_i x_i y_i (mass NULL: all ones),
 * fused into one sweep over the rows (about the cost of ps_matvec on a
 * three-column signal):
 *   r_next = coef[0] z + coef[1] r + coef[2] r_prev    (n values each)
 *   z_next = K r_next   ((K x)_i as ps_matvec, 0 for an empty row)
 *   dots[0] = <r_next, r_next>_M,   dots[1] = <r_next, z_next>_M
 * The values r_next gathers at a row's neighbours are computed from z, r
 * and r_prev there, so no sweep waits for a norm: the Lanczos vectors are
 * kept unnormalised, v_j = r_j / s_j with s_j = ||r_j||_M.  From a start
 * r_0 (given as z with coef {1, 0, 0}, r and r_prev NULL; z_next = K r_0):
 *   alpha_j = <r_j, K r_j>_M / s_j^2,   beta_j = s_{j+1}, and
 *   coef = {1 / s_j, -alpha_j / s_j, -s_j / s_{j-1}} with z = z_j, r = r_j,
 *   r_prev = r_{j-1} (NULL for j = 0) give r_next = r_{j+1} = K v_j -
 *   alpha_j v_j - beta_{j-1} v_{j-1} and its norm.
 * z_next may be NULL: r_next and dots[0] only (dots[1] = 0), one streaming
 * sweep (the last residual's norm).  coef holds 3 values; r and r_prev
 * may be NULL (zero vectors; their coefficients are then not read).  The
 * sums are taken over blocks of PS_MOMENT_BLOCK rows in row order, then
 * over the blocks in order, so they are bitwise the same for every thread
 * count.  work is a
 * scratch of work_bytes >= ps_moment_work_size(n, 1) bytes (0 for n = 0,
 * when work may be NULL).  r_next, z_next, dots and work (written) must
 * not overlap each other, z, r, r_prev, mass (n each) or the arrays of K:
 * PS_EINVAL.
 * Errors: PS_ENULL (K, coef, z, r_next, dots, work), PS_EINVAL,
 * PS_ENONFINITE (a coefficient of a given vector), PS_ECAPACITY (work).
 */
int ps_lanczos_step(const ps_operator *K, const double *mass, const double *coef,
                    const double *z, const double *r, const double *r_prev,
                    double *r_next, double *z_next, double *dots, void *work,
                    size_t work_bytes);

/*
 * A weighted Gram matrix: gram[p k + q] = sum_i w_i x_p[i] x_q[i] for the
 * k rows x_p = rows + p stride (n values each, stride >= n) and weights w
 * (n values; NULL: all 1), a full symmetric k x k result.  Each sum runs
 * over blocks of PS_MOMENT_BLOCK columns i in order, adding
 * (w_i x_p[i]) x_q[i], then over the blocks in order: bitwise the same for
 * every thread count (a BLAS product's bits depend on its thread count).
 * work is a scratch of work_bytes >= ps_weighted_gram_work_size(n, k)
 * bytes (k (k + 1) / 2 doubles per block; 0 for n = 0, when work may be
 * NULL).  gram and work (written) must not overlap each other, the rows
 * (the (k - 1) stride + n values from rows) or the weights: PS_EINVAL.
 * Values are not checked (a non-finite one propagates).  On error nothing
 * is written.  Errors: PS_ENULL (rows, gram, work), PS_EINVAL (n < 0,
 * k < 1, stride < n, sizes that cannot be held), PS_ECAPACITY (work).
 */
size_t ps_weighted_gram_work_size(int64_t n, int64_t k);
int ps_weighted_gram(int64_t n, int64_t k, const double *rows, int64_t stride,
                     const double *weights, double *gram, void *work, size_t work_bytes);

/*
 * PCA vertex normals: normals[3 i .. 3 i + 2] is the unit eigenvector of
 * the least eigenvalue of the covariance of the points of row i and of its
 * neighbours (points: n x 3 row-major, in K's row order), centred on their
 * mean.  The neighbours of row i are its entries k with col[k] != i and a
 * non-zero weight (val[k], or rowscale[i] when val is NULL): the graph of
 * K, as pysmooth's Laplacian.internal_pattern.  A row with fewer than two
 * neighbours (an empty row, say) gets (0, 0, 1).  The covariance is that
 * of the points scaled by a power of two (no overflow, the same bits
 * otherwise).  When its least eigenvalue is apart from the middle one by at
 * least 1/64 of the trace (a surface, the usual case) the eigenvalue comes
 * from Newton's steps on the characteristic cubic and the eigenvector from
 * cross products; else from cyclic Jacobi rotations.  Either is accurate to
 * about DBL_EPSILON times the norm over that gap, and also when the two
 * larger eigenvalues are close.  Its sign makes its largest-magnitude
 * component (the first of equal ones) positive.  Coincident points (a zero
 * covariance) give (1, 0, 0).  Rows are independent: bitwise the same for
 * every thread count.  normals must not overlap points or the arrays of K
 * (PS_EINVAL); a non-finite coordinate anywhere in points is PS_ENONFINITE.
 * On error nothing is written.  Errors: PS_ENULL, PS_EINVAL, PS_ENONFINITE.
 */
int ps_vertex_normals(const ps_operator *K, const double *points, double *normals);

/*
 * Threads.  Built with OpenMP (the default of the Makefile, CMake and the
 * Python build when the compiler supports it), the row loops of the filter
 * kernels, ps_matvec, ps_chebyshev_moment_step, ps_chebyshev_normal_step,
 * ps_lanczos_step, ps_weighted_gram (its blocks of columns),
 * ps_vertex_normals, ps_operator_permute, ps_operator_sort_windows and
 * ps_gather_rows run on several threads for more than PS_PARALLEL_ROWS =
 * 65536 rows (smaller ones run serially: a pass then takes well under a
 * millisecond, and on a machine whose cores are busy waiting for a
 * descheduled thread at the end of every pass would cost more than the
 * parallel loop saves).  Results are
 * bitwise identical for every thread count: each row is computed by one
 * thread in the serial order, and the sums of the moment and Lanczos steps
 * add their fixed row blocks in block order.
 * ps_set_num_threads sets the number of threads for later calls made from
 * the calling thread only (OpenMP's per-thread setting; the default comes
 * from OMP_NUM_THREADS, else the number of cores); it returns PS_EINVAL for
 * nthreads < 1 and is a no-op without OpenMP.  ps_get_num_threads returns
 * the number the calling thread would use (1 without OpenMP).
 * Memory limits: libgomp ends the process ("libgomp: Thread creation
 * failed") when it cannot start a thread, which under an address-space
 * limit (ulimit -v) or strict overcommit happens when less than a thread's
 * stack (OMP_STACKSIZE, else 8 MB) is left.  So before a parallel call the
 * library maps and unmaps the stacks of the threads it may start (a few
 * microseconds) and runs the call on one thread when they cannot be had:
 * the same result, no exit.  Memory another thread takes between that
 * check and the loop can still run out; OMP_NUM_THREADS=1 (or
 * ps_set_num_threads(1)) rules libgomp's exit out entirely.
 */
#define PS_PARALLEL_ROWS 65536
int ps_set_num_threads(int nthreads);
int ps_get_num_threads(void);

/* float32 signals, same contracts (operator weights stay double, sums are
 * accumulated in float). */
int ps_filter_product_f32(const ps_operator *K, int64_t d, int64_t nsteps,
                          const double *s, const float *x, float *y,
                          float *work, ps_progress_fn progress, void *ctx,
                          int64_t chunk);
int ps_filter_chebyshev_f32(const ps_operator *K, int64_t d, int64_t degree,
                            const double *c, double alpha, const float *x,
                            float *y, float *work, ps_progress_fn progress,
                            void *ctx, int64_t chunk);

/*
 * y[j] = x[j] rounded to the nearest float (ties to even) and widened back
 * to double, j = 0 .. count-1; x may equal y (other overlaps: PS_EINVAL).
 * MeshLab's Taubin filter takes
 * lambda and mu as C floats (pymeshlab passes them so), so its results need
 * the factors of ps_filter_product rounded this way first.  With the
 * PS_BOUNDARY_MESHLAB operator that is the MeshLab rule of pysmooth's
 * Python layer bit for bit, and MeshLab itself to about 1e-15 of the
 * bounding box (docs/core.md).
 * Errors: PS_EINVAL (count < 0 or too large), PS_ENULL, PS_ENONFINITE (a value is NaN or
 * infinite or rounds to a float infinity; nothing is written then).
 */
int ps_round_to_float(int64_t count, const double *x, double *y);

/* ---- fft ---- */

/*
 * Exact discrete Fourier transforms of any length n >= 1 (mixed radix
 * 2/3/4/5/odd up to 53, Bluestein's chirp-z with a 5-smooth inner length for
 * larger prime factors; never a zero padding that changes the period).
 * Complex arrays are interleaved (re, im) doubles.  sign = -1 is the forward
 * transform X_k = sum_j x_j exp(-2 pi i j k / n), sign = +1 the backward
 * one without the 1/n; every transform multiplies its output by `scale`.
 * A plan holds the twiddles, is made once and is read-only afterwards, so
 * one plan may be executed by several threads at once, each with its own
 * scratch of ps_fft_work_size(plan) bytes.
 *
 * Batches: the transforms run along one axis of a strided array viewed as
 * (outer, n, inner); element (o, j, i) is at o*s_outer + j*s_axis + i*s_inner
 * (strides in elements: complex elements for complex arrays, doubles for
 * real ones; they may be negative).  Any axis of any n-D array is such a
 * view.  Every offset must fit in memory (PS_EINVAL otherwise); the
 * scratch must not overlap the data, and an output not its input, where
 * a view spans from its lowest to its highest element (PS_EINVAL).
 */
#define PS_FFT_COMPLEX 0   /* plan for complex-to-complex transforms      */
#define PS_FFT_REAL 1      /* plan for real-to-complex and back           */

typedef struct ps_fft_plan ps_fft_plan;

/* Makes a plan of length n (1 <= n <= 2^40) and kind PS_FFT_*; *plan is
 * NULL on error.  Errors: PS_ENULL, PS_EINVAL, PS_ENOMEM. */
int ps_fft_plan_create(int64_t n, int kind, ps_fft_plan **plan);

/* Frees a plan (NULL is accepted). */
void ps_fft_plan_destroy(ps_fft_plan *plan);

/* The length n of a plan (0 for NULL). */
int64_t ps_fft_plan_length(const ps_fft_plan *plan);

/* Bytes of scratch every transform with this plan needs (0 for NULL). */
size_t ps_fft_work_size(const ps_fft_plan *plan);

/* In-place complex transform of outer * inner lines of length n (COMPLEX
 * plan).  Errors: PS_ENULL, PS_EINVAL (kind, sign, negative counts,
 * offsets beyond memory, overlaps), PS_ECAPACITY (work_bytes too small). */
int ps_fft_c2c(const ps_fft_plan *plan, int64_t outer, int64_t inner,
               int64_t s_outer, int64_t s_axis, int64_t s_inner,
               double *data, int sign, double scale, void *work,
               size_t work_bytes);

/* Out-of-place ps_fft_c2c: transforms the lines of in into out, both laid
 * out with the same strides; in is not modified and must not overlap out.
 * Errors as ps_fft_c2c. */
int ps_fft_c2c_out(const ps_fft_plan *plan, int64_t outer, int64_t inner,
                   int64_t s_outer, int64_t s_axis, int64_t s_inner,
                   const double *in, double *out, int sign, double scale,
                   void *work, size_t work_bytes);

/* Forward transform of real lines of length n (REAL plan) into their first
 * n/2 + 1 complex coefficients (as numpy.fft.rfft).  in and out must not
 * overlap.  Errors as ps_fft_c2c. */
int ps_fft_r2c(const ps_fft_plan *plan, int64_t outer, int64_t inner,
               int64_t is_outer, int64_t is_axis, int64_t is_inner,
               const double *in, int64_t os_outer, int64_t os_axis,
               int64_t os_inner, double *out, double scale, void *work,
               size_t work_bytes);

/* Backward transform of n/2 + 1 Hermitian coefficients per line into n
 * real values (REAL plan), without 1/n (scale = 1/n gives numpy.fft.irfft).
 * The imaginary parts of X_0 and, for even n, X_{n/2} are ignored.  in and
 * out must not overlap.  Errors as ps_fft_c2c. */
int ps_fft_c2r(const ps_fft_plan *plan, int64_t outer, int64_t inner,
               int64_t is_outer, int64_t is_axis, int64_t is_inner,
               const double *in, int64_t os_outer, int64_t os_axis,
               int64_t os_inner, double *out, double scale, void *work,
               size_t work_bytes);

/* ---- spline ---- */

/*
 * Cardinal (uniform, unit knot spacing) B-splines of degree 1..15, centred:
 * s(u) = sum_i c_i beta^n(u - i), so knot i carries coefficient c_i and the
 * data sample f_i = s(i).  Boundary rules of the coefficient sequence:
 *   PERIODIC  c_{i+N} = c_i                      (scipy mode "grid-wrap")
 *   MIRROR    c_{-i} = c_i, c_{N-1+i} = c_{N-1-i} (scipy mode "mirror")
 * Every axis a spline is computed along needs N >= degree + 1 samples.
 * Arrays are C-contiguous (outer, N, inner) views: one axis of an n-D
 * array with the product of the earlier axes as outer, of the later ones
 * as inner.
 */
#define PS_BSPLINE_MAX_DEGREE 15
#define PS_SPLINE_PERIODIC 0
#define PS_SPLINE_MIRROR 1

/* Exact integer samples beta^n(k) = num[k] / *den for k = 0 .. degree/2
 * (beta^n(-k) = beta^n(k), zero beyond); *den = degree! * 2^degree.
 * Errors: PS_ENULL, PS_EINVAL (degree out of 1..15). */
int ps_bspline_samples(int degree, int64_t *num, int64_t *den);

/* The symbol Phi_D(f) = beta(0) + 2 sum_k beta(k) cos(2 pi k f) (eq. 17),
 * the eigenvalues of the periodic interpolation matrix at f = p/N, for nf
 * frequencies f (cycles per knot); f may equal out.  Errors: PS_ENULL,
 * PS_EINVAL. */
int ps_bspline_symbol(int degree, int64_t nf, const double *f, double *out);

/* Condition number of the interpolation matrix, Phi_D(0) / Phi_D(1/2)
 * (Table 1), to double precision from the exact samples. */
int ps_bspline_condition_number(int degree, double *kappa);

/* The degree/2 poles of 1 / Phi_D(z) inside the unit circle, in (-1, 0),
 * ordered by decreasing magnitude, into poles (capacity >= degree/2);
 * *npoles receives degree/2.  Errors: PS_ENULL, PS_EINVAL. */
int ps_bspline_poles(int degree, double *poles, int *npoles);

/* In-place interpolation prefilter (data samples -> coefficients) along
 * the middle axis of a C-contiguous (outer, n, inner) array by the
 * recursive causal / anti-causal filters of the poles: O(n) per line, exact
 * initial values for PERIODIC and MIRROR boundaries (the truncated sums stop
 * where |z|^k < 1e-19).  Errors: PS_ENULL, PS_EINVAL (degree, boundary,
 * negative counts, n < degree + 1), PS_ENONFINITE (data untouched then). */
int ps_bspline_prefilter(int degree, int boundary, int64_t outer, int64_t n,
                         int64_t inner, double *data);

/* Bytes of scratch ps_bspline_prefilter_fft needs with this plan (0 for
 * NULL). */
size_t ps_bspline_prefilter_fft_work_size(const ps_fft_plan *plan);

/* The same prefilter for PERIODIC data by the Fourier route of section 3.3:
 * each line is transformed, divided by Phi_D(p / n) and transformed back.
 * plan: a PS_FFT_REAL plan of length n.  work must not overlap data.
 * Errors as ps_bspline_prefilter, plus PS_ECAPACITY for a short work
 * buffer. */
int ps_bspline_prefilter_fft(const ps_fft_plan *plan, int degree,
                             int64_t outer, int64_t inner, double *data,
                             void *work, size_t work_bytes);

/* Evaluates the spline of the coefficients (outer, n, inner) along the
 * middle axis at m parameters u (any real values; knots at 0 .. n-1, the
 * boundary rule extends the coefficients outside), writing out
 * (outer, m, inner), which must not overlap coeffs or u.  Separable:
 * applying it along each axis in turn evaluates a tensor-product spline on
 * a grid of parameters (resampling).
 * Errors: PS_ENULL, PS_EINVAL, PS_ENONFINITE (a parameter). */
int ps_bspline_eval_axis(int degree, int boundary, int64_t outer, int64_t n,
                         int64_t inner, const double *coeffs, int64_t m,
                         const double *u, double *out);

/* Evaluates an ndim-variate (1 <= ndim <= 4) tensor-product spline with
 * coefficients of shape (shape[0], .., shape[ndim-1], nchan) (C order) at
 * npts scattered points u (npts, ndim), writing out (npts, nchan), which
 * must not overlap coeffs or u; boundary[d] is the rule of axis d.
 * Errors as ps_bspline_eval_axis. */
int ps_bspline_evaluate(int degree, const int *boundary, int ndim,
                        const int64_t *shape, int64_t nchan,
                        const double *coeffs, int64_t npts, const double *u,
                        double *out);

/* PS_CDEF_END */

#ifdef __cplusplus
}
#endif

#endif /* PYSMOOTH_H */
