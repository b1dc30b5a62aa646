"""The interactive 3D view of the report page: the clean mesh, the input and
every result on one decimated topology, drawn in the browser by a small
software renderer written for this page (a z-buffer rasteriser on a 2D
canvas: no WebGL, no network, no library).  Drag to orbit, shift-drag or
right-drag to pan, wheel to zoom, buttons (or the keys 1-9, left/right) to
switch between meshes under the same camera.

The page's address selects what is shown: ``report.html#method=ml_taubin``
shows MeshLab's Taubin result in every view that has it,
``#mesh=bunny&method=noisy&full=1`` the noisy bunny filling the window
(``&colour=1``: coloured by displacement from the input, ``&flat=1``: flat
shading with the normals of the drawn faces).
After each drawing the view's element carries ``data-drawn="KEY PIXELS"``
(the mesh shown and how many pixels it covers), ``data-canvas`` (the canvas
rectangle in CSS pixels) and ``data-camera="YAW PITCH DISTANCE"`` (radians,
and the distance in radii of the mesh), for tests and scripts.

Vertices and normals (little-endian float32) and faces (int32) are embedded
as base64 in a JSON script element, one per view."""

import base64
import html as _html
import json

import numpy as np

from .render import view_rotation


def _b64(array, dtype):
    return base64.b64encode(np.ascontiguousarray(array, dtype=dtype).tobytes()).decode("ascii")


def mesh_keys(res):
    """(key, label, vertices) of the meshes the view switches between: the
    clean mesh and the noisy input (or the input), then every result."""
    out = []
    if res["noise"]:
        out.append(("clean", "clean", res["V_clean"]))
        out.append(("noisy", "noisy input", res["V_input"]))
    else:
        out.append(("input", "input", res["V_input"]))
    for m in res["methods"]:
        if res["results"].get(m.key) is not None:
            out.append((m.key, m.label, res["results"][m.key]))
    return out


def vertex_normals(V, F):
    """Unit vertex normals of the mesh (V, F): the sum of the normals of the
    faces around each vertex, weighted by their areas."""
    t = V[F]
    fn = np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0])  # length: twice the area
    n = np.zeros_like(V, dtype=float)
    for k in range(3):
        np.add.at(n, F[:, k], fn)
    return n / np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-300)


def viewer_data(res, topology):
    """The JSON-able data of one view: faces of the decimated ``topology``
    (vertex_index, faces) as ``picture_topology`` returns it, the vertices
    of every mesh on it with their normals on the full-resolution mesh (so
    that the shading shows the smoothness of the full result, not the
    decimation's facets), the initial view (the static pictures' view) and
    the displacement colour scale (10^-3 of the bounding-box diagonal)."""
    idx, F = topology
    take = (lambda A: A) if idx is None else (lambda A: A[idx])
    meshes = mesh_keys(res)
    X = take(res["V_input"])
    disp = [
        np.linalg.norm(take(V) - X, axis=1) for key, _, V in meshes if key not in ("clean", "noisy", "input")
    ]
    vmax = float(np.percentile(np.concatenate(disp), 99)) / res["diag"] * 1e3 if disp else 1.0
    V0 = take(res["V_clean"])
    R = view_rotation(V0)
    yaw = float(np.degrees(np.arctan2(R[0, 2], R[0, 0])))
    pitch = float(np.degrees(np.arctan2(R[2, 1], R[1, 1])))
    return {
        "name": res["name"],
        "faces": _b64(F, "<i4"),
        "n_faces": int(len(F)),
        "n_vertices": int(len(X)),
        "diag": float(res["diag"]),
        "vmax": vmax or 1.0,
        "yaw": yaw,
        "pitch": pitch,
        "input": "noisy" if res["noise"] else "input",
        "meshes": [
            {
                "key": key,
                "label": label,
                "pos": _b64(take(V), "<f4"),
                "nrm": _b64(take(vertex_normals(V, res["F"])), "<f4"),
            }
            for key, label, V in meshes
        ],
    }


def viewer_html(data):
    """The view's HTML: a container the script fills and the data."""
    name = _html.escape(data["name"])
    payload = json.dumps(data, separators=(",", ":")).replace("<", "\\u003c")
    return (
        f"<div class='mesh3d' tabindex='0' data-mesh3d='mesh3d-data-{name}' data-name='{name}'>"
        "<noscript>The 3D view needs JavaScript.</noscript></div>"
        f"<script type='application/json' id='mesh3d-data-{name}'>{payload}</script>"
    )


VIEWER_CSS = """
.mesh3d{position:relative;border:1px solid #ddd;background:#fff;margin:8px 0 16px;outline:none}
.mesh3d .bar{display:flex;flex-wrap:wrap;gap:4px;align-items:center;padding:6px;border-bottom:1px solid #eee;
background:#fafafa;font-size:13px}
.mesh3d button{font:inherit;font-size:12px;padding:3px 8px;border:1px solid #bbb;border-radius:3px;
background:#fff;cursor:pointer}
.mesh3d button.on{background:#337ab7;border-color:#2e6da4;color:#fff}
.mesh3d button.ml{border-left:4px solid #d9534f}.mesh3d button.ps{border-left:4px solid #337ab7}
.mesh3d label{margin-left:8px;white-space:nowrap}
.mesh3d canvas{display:block;width:100%;height:560px;cursor:grab;touch-action:none}
.mesh3d .help{position:absolute;left:8px;bottom:6px;font-size:11px;color:#777;pointer-events:none}
.mesh3d .title{position:absolute;right:10px;bottom:6px;font-size:14px;color:#333;pointer-events:none}
.mesh3d .scale{position:absolute;right:10px;bottom:28px;font-size:11px;color:#555;pointer-events:none}
.mesh3d.full{position:fixed;left:0;top:0;right:0;bottom:0;margin:0;z-index:1000;border:0;
display:flex;flex-direction:column}
.mesh3d.full canvas{flex:1;height:auto;min-height:0}
"""

# The renderer (written for this report; no library code).  Coordinates:
# p = Rx(pitch) Ry(yaw) (v - centre) as in render.view_rotation, then the
# camera sits at z = dist looking down -z; perspective projection, 1/depth
# interpolated in screen space for the z-buffer; flat shading from face
# normals with the static pictures' lights (fixed to the camera).
VIEWER_JS = r"""
(function () {
  "use strict";
  var KEY = norm([-0.45, 0.55, 0.70]), FILL = norm([0.60, -0.25, 0.45]);
  var BASE = [0.84, 0.81, 0.76], AMBIENT = 0.14, KD = 0.75, KF = 0.30, KS = 0.20, SHINE = 40;
  var VIRIDIS = [[68, 1, 84], [72, 40, 120], [62, 74, 137], [49, 104, 142], [38, 130, 142],
                 [31, 158, 137], [53, 183, 121], [109, 205, 89], [180, 222, 44], [253, 231, 37]];
  var FOV = 30 * Math.PI / 180, BACKGROUND = 0xffffffff;
  var views = [];

  function norm(v) { var n = Math.hypot(v[0], v[1], v[2]); return [v[0] / n, v[1] / n, v[2] / n]; }
  function decode(text, Type) {
    var s = atob(text), bytes = new Uint8Array(s.length);
    for (var i = 0; i < s.length; i++) bytes[i] = s.charCodeAt(i);
    return new Type(bytes.buffer);
  }
  function viridis(t) {
    t = Math.min(Math.max(t, 0), 1) * (VIRIDIS.length - 1);
    var i = Math.min(Math.floor(t), VIRIDIS.length - 2), f = t - i, a = VIRIDIS[i], b = VIRIDIS[i + 1];
    return [(a[0] + f * (b[0] - a[0])) / 255, (a[1] + f * (b[1] - a[1])) / 255, (a[2] + f * (b[2] - a[2])) / 255];
  }
  function el(tag, cls, text) {
    var e = document.createElement(tag);
    if (cls) e.className = cls;
    if (text) e.textContent = text;
    return e;
  }
  function parseHash() {
    var out = {};
    location.hash.replace(/^#/, "").split("&").forEach(function (kv) {
      if (!kv) return;
      var i = kv.indexOf("=");
      if (i < 0) out[decodeURIComponent(kv)] = "1";
      else out[decodeURIComponent(kv.slice(0, i))] = decodeURIComponent(kv.slice(i + 1));
    });
    return out;
  }

  function View(root) {
    var self = this, data = JSON.parse(document.getElementById(root.getAttribute("data-mesh3d")).textContent);
    this.root = root;
    this.data = data;
    this.name = data.name;
    this.faces = decode(data.faces, Int32Array);
    this.meshes = data.meshes.map(function (m) {
      return {key: m.key, label: m.label, pos: decode(m.pos, Float32Array), nrm: decode(m.nrm, Float32Array)};
    });
    this.index = {};
    this.meshes.forEach(function (m, i) { self.index[m.key] = i; });
    var input = this.meshes[this.index[data.input]].pos, n = input.length / 3;
    this.meshes.forEach(function (m) {  // displacement from the input, 1e-3 of the diagonal
      var d = new Float32Array(n);
      for (var i = 0; i < n; i++) {
        var dx = m.pos[3 * i] - input[3 * i], dy = m.pos[3 * i + 1] - input[3 * i + 1], dz = m.pos[3 * i + 2] - input[3 * i + 2];
        d[i] = Math.sqrt(dx * dx + dy * dy + dz * dz) / data.diag * 1e3;
      }
      m.disp = d;
    });
    // centre and radius of the first mesh (the clean one, or the input)
    var p = this.meshes[0].pos, lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
    for (var i = 0; i < p.length; i++) { lo[i % 3] = Math.min(lo[i % 3], p[i]); hi[i % 3] = Math.max(hi[i % 3], p[i]); }
    this.centre = [(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, (lo[2] + hi[2]) / 2];
    this.radius = 0;
    for (i = 0; i < p.length; i += 3) {
      this.radius = Math.max(this.radius, Math.hypot(p[i] - this.centre[0], p[i + 1] - this.centre[1], p[i + 2] - this.centre[2]));
    }
    this.current = 0;
    this.colour = false;
    this.flat = false;
    this.reset();
    this.build();
  }

  View.prototype.reset = function () {
    this.yaw = this.data.yaw * Math.PI / 180;
    this.pitch = this.data.pitch * Math.PI / 180;
    // the nearest camera distance at which the first mesh fits (margin 5 %)
    var P = this.meshes[0].pos, c0 = this.centre, t = Math.tan(FOV / 2), need = 0;
    var cy = Math.cos(this.yaw), sy = Math.sin(this.yaw), cp = Math.cos(this.pitch), sp = Math.sin(this.pitch);
    for (var i = 0; i < P.length; i += 3) {
      var x = P[i] - c0[0], y = P[i + 1] - c0[1], z = P[i + 2] - c0[2];
      var x1 = cy * x + sy * z, z1 = -sy * x + cy * z, y2 = cp * y - sp * z1, z2 = sp * y + cp * z1;
      need = Math.max(need, z2 + Math.max(Math.abs(x1), Math.abs(y2)) * 1.05 / t);
    }
    this.dist = need;
    this.panX = 0;
    this.panY = 0;
  };

  View.prototype.build = function () {
    var self = this, root = this.root;
    root.innerHTML = "";
    var bar = el("div", "bar");
    this.buttons = this.meshes.map(function (m, i) {
      var b = el("button", m.key.indexOf("ml_") === 0 ? "ml" : m.key.indexOf("ps_") === 0 ? "ps" : "", m.label);
      b.type = "button";
      b.title = "show " + m.label + " (key " + (i + 1) + ")";
      b.setAttribute("data-key", m.key);
      b.addEventListener("click", function () { self.show(i, true); });
      bar.appendChild(b);
      return b;
    });
    var box = el("input");
    box.type = "checkbox";
    box.addEventListener("change", function () { self.setOption("colour", box.checked, true); });
    var lab = el("label");
    lab.appendChild(box);
    lab.appendChild(document.createTextNode(" colour: displacement from the input"));
    bar.appendChild(lab);
    this.colourBox = box;
    var flat = el("input");
    flat.type = "checkbox";
    flat.addEventListener("change", function () { self.setOption("flat", flat.checked, true); });
    this.flatBox = flat;
    lab = el("label");
    lab.title = "unticked: the normals of the full-resolution mesh at the drawn vertices, interpolated";
    lab.appendChild(flat);
    lab.appendChild(document.createTextNode(" flat: normals of the " + this.data.n_faces + " drawn faces"));
    bar.appendChild(lab);
    var reset = el("button", "", "reset view");
    reset.type = "button";
    reset.addEventListener("click", function () { self.reset(); self.redraw(); });
    bar.appendChild(reset);
    var full = el("button", "", "full window");
    full.type = "button";
    full.addEventListener("click", function () { self.setFull(!root.classList.contains("full"), true); });
    bar.appendChild(full);
    root.appendChild(bar);
    this.canvas = el("canvas");
    root.appendChild(this.canvas);
    this.titleEl = el("div", "title");
    this.scaleEl = el("div", "scale");
    root.appendChild(this.titleEl);
    root.appendChild(this.scaleEl);
    root.appendChild(el("div", "help", "drag: orbit \u00b7 shift-drag or right-drag: pan \u00b7 wheel: zoom \u00b7 " +
      "double-click: reset \u00b7 keys 1\u20139, \u2190 \u2192: switch mesh \u00b7 " + this.data.n_faces + " faces"));
    this.ctx = this.canvas.getContext("2d");
    this.targets = {};
    this.events();
  };

  View.prototype.events = function () {
    var self = this, c = this.canvas, drag = null;
    c.addEventListener("contextmenu", function (e) { e.preventDefault(); });
    c.addEventListener("pointerdown", function (e) {
      drag = {x: e.clientX, y: e.clientY, pan: e.button === 2 || e.shiftKey};
      try { c.setPointerCapture(e.pointerId); } catch (err) { /* a synthetic event's pointer */ }
      c.style.cursor = "grabbing";
      self.root.focus({preventScroll: true});
    });
    c.addEventListener("pointermove", function (e) {
      if (!drag) return;
      var dx = e.clientX - drag.x, dy = e.clientY - drag.y;
      drag.x = e.clientX;
      drag.y = e.clientY;
      if (drag.pan) {
        var s = 2 * self.dist * Math.tan(FOV / 2) / Math.min(c.clientWidth, c.clientHeight);
        self.panX -= dx * s;
        self.panY += dy * s;
      } else {
        self.yaw += dx * 0.01;
        self.pitch = Math.max(-Math.PI / 2, Math.min(Math.PI / 2, self.pitch + dy * 0.01));
      }
      self.redraw();
    });
    function up() { drag = null; c.style.cursor = "grab"; }
    c.addEventListener("pointerup", up);
    c.addEventListener("pointercancel", up);
    c.addEventListener("wheel", function (e) {
      e.preventDefault();
      var k = e.deltaMode === 1 ? 0.05 : e.deltaMode === 2 ? 1 : 0.0015;
      self.dist = Math.max(self.radius * 0.3, Math.min(self.radius * 30, self.dist * Math.exp(e.deltaY * k)));
      self.redraw();
    }, {passive: false});
    c.addEventListener("dblclick", function () { self.reset(); self.redraw(); });
    this.root.addEventListener("keydown", function (e) {
      var n = self.meshes.length;
      if (e.key === "ArrowRight") self.show((self.current + 1) % n, true);
      else if (e.key === "ArrowLeft") self.show((self.current + n - 1) % n, true);
      else if (e.key >= "1" && e.key <= "9" && +e.key <= n) self.show(+e.key - 1, true);
      else if (e.key === "Escape") self.setFull(false, true);
      else return;
      e.preventDefault();
    });
  };

  View.prototype.setFull = function (on, user) {
    this.root.classList.toggle("full", on);
    if (user) this.remember();
    this.redraw(true);
  };

  View.prototype.show = function (i, user) {
    this.current = i;
    this.buttons.forEach(function (b, j) { b.classList.toggle("on", i === j); });
    if (user) this.remember();
    this.redraw(true);
  };

  View.prototype.setOption = function (name, on, user) {
    this[name] = on;
    (name === "colour" ? this.colourBox : this.flatBox).checked = on;
    if (user) this.remember();
    this.redraw(true);
  };

  // what the user chose, in the address (without a new history entry)
  View.prototype.remember = function () {
    if (!history.replaceState) return;
    var h = "#mesh=" + encodeURIComponent(this.name) + "&method=" + encodeURIComponent(this.meshes[this.current].key);
    if (this.colour) h += "&colour=1";
    if (this.flat) h += "&flat=1";
    if (this.root.classList.contains("full")) h += "&full=1";
    history.replaceState(null, "", h);
  };

  // draw now at 1 sample per pixel, and 2 x 2 samples when the user pauses
  View.prototype.redraw = function (now) {
    var self = this;
    clearTimeout(this.fine);
    if (now) { this.draw(2); return; }
    if (!this.pending) {
      this.pending = true;
      requestAnimationFrame(function () { self.pending = false; self.draw(1); });
    }
    this.fine = setTimeout(function () { self.draw(2); }, 180);
  };

  View.prototype.draw = function (ss) {
    var c = this.canvas, dpr = window.devicePixelRatio || 1;
    var cw = Math.max(1, Math.round(c.clientWidth * dpr)), ch = Math.max(1, Math.round(c.clientHeight * dpr));
    if (c.width !== cw || c.height !== ch) { c.width = cw; c.height = ch; }
    var W = cw * ss, H = ch * ss, t = this.targets[ss];
    if (!t || t.W !== W || t.H !== H) {  // one image and depth buffer per sampling rate
      t = this.targets[ss] = {W: W, H: H, off: document.createElement("canvas"), depth: new Float32Array(W * H)};
      t.off.width = W;
      t.off.height = H;
      t.offCtx = t.off.getContext("2d");
      t.img = t.offCtx.createImageData(W, H);
    }
    var covered = this.raster(t.img, t.depth, W, H);
    if (ss === 1) {
      this.ctx.putImageData(t.img, 0, 0);
    } else {
      t.offCtx.putImageData(t.img, 0, 0);
      this.ctx.imageSmoothingEnabled = true;
      this.ctx.imageSmoothingQuality = "high";
      this.ctx.clearRect(0, 0, cw, ch);
      this.ctx.drawImage(t.off, 0, 0, W, H, 0, 0, cw, ch);
    }
    var m = this.meshes[this.current];
    this.titleEl.textContent = m.label;
    this.scaleEl.textContent = this.colour ? "colour: displacement 0 \u2013 " + this.data.vmax.toPrecision(3) +
      " \u00d7 10\u207b\u00b3 of the diagonal (yellow)" : "";
    var r = c.getBoundingClientRect();
    this.root.setAttribute("data-drawn", m.key + " " + Math.round(covered / (ss * ss)));
    this.root.setAttribute("data-canvas", [r.left, r.top, r.width, r.height].map(Math.round).join(" "));
    this.root.setAttribute("data-camera", [this.yaw, this.pitch, this.dist / this.radius].map(function (x) {
      return x.toFixed(4);
    }).join(" "));
  };

  // the software renderer: returns the number of covered samples
  View.prototype.raster = function (img, depth, W, H) {
    var buf = new Uint32Array(img.data.buffer), F = this.faces, m = this.meshes[this.current], P = m.pos, N = m.nrm;
    var n = P.length / 3, cy = Math.cos(this.yaw), sy = Math.sin(this.yaw);
    var cp = Math.cos(this.pitch), sp = Math.sin(this.pitch), c0 = this.centre;
    if (!this.qx || this.qx.length !== n) {
      var names = ["qx", "qy", "qz", "sx", "sy", "iz", "nx", "ny", "nz"];
      for (var j = 0; j < names.length; j++) this[names[j]] = new Float32Array(n);
    }
    var qx = this.qx, qy = this.qy, qz = this.qz, X = this.sx, Y = this.sy, Z = this.iz;
    var NX = this.nx, NY = this.ny, NZ = this.nz;
    var k = Math.min(W, H) / 2 / Math.tan(FOV / 2), hw = W / 2, hh = H / 2, near = this.radius * 0.01;
    for (var i = 0; i < n; i++) {
      var x = P[3 * i] - c0[0], y = P[3 * i + 1] - c0[1], z = P[3 * i + 2] - c0[2];
      var x1 = cy * x + sy * z, z1 = -sy * x + cy * z;  // yaw about y
      var y2 = cp * y - sp * z1, z2 = sp * y + cp * z1;  // pitch about x
      var a = x1 - this.panX, b = y2 - this.panY, d = this.dist - z2;  // d: depth in front of the camera
      qx[i] = a; qy[i] = b; qz[i] = -d;
      var iz = d > near ? 1 / d : 0;
      X[i] = hw + k * a * iz; Y[i] = hh - k * b * iz; Z[i] = iz;
      var u = N[3 * i], v = N[3 * i + 1], w = N[3 * i + 2], u1 = cy * u + sy * w, w1 = -sy * u + cy * w;
      NX[i] = u1; NY[i] = cp * v - sp * w1; NZ[i] = sp * v + cp * w1;
    }
    buf.fill(BACKGROUND);
    depth.fill(0);
    var covered = 0, colour = this.colour, flat = this.flat, disp = m.disp, vmax = this.data.vmax;
    var half = norm([KEY[0], KEY[1], KEY[2] + 1]);
    // colour of a normal (unit, facing the camera) on the base colour
    function shade(nx, ny, nz, base) {
      var dif = KD * Math.max(0, nx * KEY[0] + ny * KEY[1] + nz * KEY[2]) + KF * Math.max(0, nx * FILL[0] + ny * FILL[1] + nz * FILL[2]);
      var r, g, b;
      if (base) {  // displacement colours: shading as in the static pictures
        var s = 0.35 + 0.65 * Math.min(1, AMBIENT + dif);
        r = base[0] * s; g = base[1] * s; b = base[2] * s;
      } else {
        var spec = KS * Math.pow(Math.max(0, nx * half[0] + ny * half[1] + nz * half[2]), SHINE), l = AMBIENT + dif;
        r = BASE[0] * l + spec; g = BASE[1] * l + spec; b = BASE[2] * l + spec;
      }
      return (255 << 24 | Math.min(255, b * 255 + 0.5) << 16 | Math.min(255, g * 255 + 0.5) << 8 | Math.min(255, r * 255 + 0.5)) >>> 0;
    }
    for (var f = 0; f < F.length; f += 3) {
      var ia = F[f], ib = F[f + 1], ic = F[f + 2];
      if (Z[ia] === 0 || Z[ib] === 0 || Z[ic] === 0) continue;  // behind the near plane
      var xa = X[ia], ya = Y[ia], xb = X[ib], yb = Y[ib], xc = X[ic], yc = Y[ic];
      var area = (xb - xa) * (yc - ya) - (xc - xa) * (yb - ya);
      if (area === 0) continue;
      var minX = Math.max(0, Math.ceil(Math.min(xa, xb, xc) - 0.5)), maxX = Math.min(W - 1, Math.floor(Math.max(xa, xb, xc) - 0.5));
      var minY = Math.max(0, Math.ceil(Math.min(ya, yb, yc) - 0.5)), maxY = Math.min(H - 1, Math.floor(Math.max(ya, yb, yc) - 0.5));
      if (minX > maxX || minY > maxY) continue;
      // the face's normal in camera space (the mesh's winding); normals seen from
      // behind are turned round (two-sided lighting: scans are not always oriented).
      // Smooth shading asks the vertex normals, and turns them only when they
      // clearly point away (mean cosine > 0.3): at a silhouette, where they are
      // sideways, and on a face folded over by the decimation they stay as they are.
      var ux = qx[ib] - qx[ia], uy = qy[ib] - qy[ia], uz = qz[ib] - qz[ia];
      var vx = qx[ic] - qx[ia], vy = qy[ic] - qy[ia], vz = qz[ic] - qz[ia];
      var fx = uy * vz - uz * vy, fy = uz * vx - ux * vz, fz = ux * vy - uy * vx;
      var gx = qx[ia] + qx[ib] + qx[ic], gy = qy[ia] + qy[ib] + qy[ic], gz = qz[ia] + qz[ib] + qz[ic];
      var gl = 1 / (Math.sqrt(gx * gx + gy * gy + gz * gz) || 1), hx = gx * gl, hy = gy * gl, hz = gz * gl;
      var back = flat ? fx * gx + fy * gy + fz * gz > 0  // the face is seen from behind
        : (NX[ia] + NX[ib] + NX[ic]) * hx + (NY[ia] + NY[ib] + NY[ic]) * hy + (NZ[ia] + NZ[ib] + NZ[ic]) * hz > 0.9;
      if (area < 0) {  // make the triangle counter-clockwise on screen for the edge functions
        var t = ib; ib = ic; ic = t;
        xb = X[ib]; yb = Y[ib]; xc = X[ic]; yc = Y[ic];
        area = -area;
      }
      var sgn = back ? -1 : 1, len = sgn / (Math.sqrt(fx * fx + fy * fy + fz * fz) || 1);
      var base = colour ? viridis((disp[ia] + disp[ib] + disp[ic]) / 3 / vmax) : null;
      var col = flat ? shade(fx * len, fy * len, fz * len, base) : 0;
      // vertex normals (of the full-resolution mesh), turned round with the face
      var nax = sgn * NX[ia], nay = sgn * NY[ia], naz = sgn * NZ[ia], nbx = sgn * NX[ib], nby = sgn * NY[ib], nbz = sgn * NZ[ib];
      var ncx = sgn * NX[ic], ncy = sgn * NY[ic], ncz = sgn * NZ[ic];
      // edge functions e_k(p) = A_k px + B_k py + C_k (zero on the edge opposite vertex k)
      var A0 = -(yc - yb), B0 = xc - xb, C0 = -(A0 * xb + B0 * yb);
      var A1 = -(ya - yc), B1 = xa - xc, C1 = -(A1 * xc + B1 * yc);
      var A2 = -(yb - ya), B2 = xb - xa, C2 = -(A2 * xa + B2 * ya);
      var inv = 1 / area, za = Z[ia] * inv, zb = Z[ib] * inv, zc = Z[ic] * inv;
      for (var py = minY; py <= maxY; py++) {
        var pcx = minX + 0.5, pcy = py + 0.5;
        var e0 = A0 * pcx + B0 * pcy + C0, e1 = A1 * pcx + B1 * pcy + C1, e2 = A2 * pcx + B2 * pcy + C2;
        var row = py * W;
        for (var px = minX; px <= maxX; px++, e0 += A0, e1 += A1, e2 += A2) {
          if (e0 < 0 || e1 < 0 || e2 < 0) continue;
          var zz = e0 * za + e1 * zb + e2 * zc, at = row + px;
          if (zz <= depth[at]) continue;
          if (depth[at] === 0) covered++;
          depth[at] = zz;
          if (flat) { buf[at] = col; continue; }
          var w0 = e0 * inv, w1 = e1 * inv, w2 = e2 * inv;  // Phong: the normal interpolated per pixel
          var mx = w0 * nax + w1 * nbx + w2 * ncx, my = w0 * nay + w1 * nby + w2 * ncy, mz = w0 * naz + w1 * nbz + w2 * ncz;
          var away = mx * hx + my * hy + mz * hz;
          if (away > 0) { mx -= away * hx; my -= away * hy; mz -= away * hz; }  // at a silhouette: sideways
          var ml = 1 / (Math.sqrt(mx * mx + my * my + mz * mz) || 1);
          buf[at] = shade(mx * ml, my * ml, mz * ml, base);
        }
      }
    }
    return covered;
  };

  // #mesh=NAME&method=KEY&colour=1&flat=1&full=1 (every part optional; without
  // mesh=, method, colour and flat apply to every view and full to the first)
  function applyHash() {
    var h = parseHash(), yes = function (x) { return x === "1" || x === "true"; };
    views.forEach(function (v, n) {
      if (h.mesh && h.mesh !== v.name) return;
      if (h.method && h.method in v.index) v.show(v.index[h.method], false);
      if (yes(h.colour) !== v.colour) v.setOption("colour", yes(h.colour), false);
      if (yes(h.flat) !== v.flat) v.setOption("flat", yes(h.flat), false);
      var full = yes(h.full) && (h.mesh ? true : n === 0);
      if (full !== v.root.classList.contains("full")) v.setFull(full, false);
    });
  }

  function start() {
    var roots = document.querySelectorAll(".mesh3d[data-mesh3d]");
    for (var i = 0; i < roots.length; i++) {
      try {
        var v = new View(roots[i]);
        views.push(v);
        v.show(0, false);
      } catch (err) {
        roots[i].textContent = "The 3D view could not start: " + err;
        roots[i].setAttribute("data-error", String(err));
      }
    }
    applyHash();
    window.addEventListener("hashchange", applyHash);
    window.addEventListener("resize", function () { views.forEach(function (v) { v.redraw(true); }); });
  }

  if (document.readyState === "loading") document.addEventListener("DOMContentLoaded", start);
  else start();
})();
"""


def viewer_script():
    """The ``<script>`` element with the renderer (once per page, after
    the views)."""
    return "<script>" + VIEWER_JS + "</script>"
