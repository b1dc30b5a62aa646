"""The report page: in a real browser, headless Chromium opens report.html
from disk (no network), the page's own 3D view draws the mesh on its canvas,
and the address (``#method=KEY``) switches between the meshes (skipped
without Chromium; Debian: ``apt-get install chromium``).  The page is self
contained and small, and equal numbers are ties, not wins."""

import os
import re
import shutil
import subprocess

import numpy as np
import pytest
from conftest import sample_path

from pysmooth import report

CHROMIUM = next(
    (
        p
        for p in (
            os.environ.get("CHROMIUM"),
            shutil.which("chromium"),
            shutil.which("chromium-browser"),
            shutil.which("google-chrome"),
        )
        if p
    ),
    None,
)
needs_chromium = pytest.mark.skipif(
    CHROMIUM is None, reason="Chromium is not installed (Debian: apt-get install chromium; or set CHROMIUM)"
)

WIDTH, HEIGHT = 1200, 900
FLAGS = [
    "--headless",
    "--no-sandbox",  # needed as root (CI); harmless otherwise
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--hide-scrollbars",
    f"--window-size={WIDTH},{HEIGHT}",
    "--virtual-time-budget=5000",
]


def chromium(tmp_path, url, *args):
    """Run headless Chromium on ``url`` with a fresh profile."""
    profile = tmp_path / f"profile-{len(list(tmp_path.glob('profile-*')))}"
    profile.mkdir()
    r = subprocess.run(
        [CHROMIUM, *FLAGS, f"--user-data-dir={profile}", *args, url],
        capture_output=True,
        text=True,
        timeout=180,
    )
    shutil.rmtree(profile, ignore_errors=True)
    return r


@pytest.fixture(scope="module")
def page(tmp_path_factory):
    """One small report (the cow, noisy, 1500 faces in the 3D view)."""
    out = tmp_path_factory.mktemp("page") / "rep"
    report.compare([sample_path("cow.obj")], str(out), noise=0.002, seed=0, render_faces=1500)
    return out / "report.html"


def screenshot(page, tmp_path, fragment, name):
    """The page opened at ``#fragment``: (screenshot (HEIGHT, WIDTH, 3),
    floats in [0, 1], kept as tmp_path/NAME.png; the key of the mesh the 3D
    view drew and the fraction of its canvas the mesh covers, as the page
    reports them in its DOM)."""
    import matplotlib.image

    url = page.as_uri() + "#" + fragment
    png = tmp_path / f"{name}.png"
    r = chromium(tmp_path, url, f"--screenshot={png}")
    assert png.exists(), f"no screenshot: {r.stderr[-2000:]}"
    img = matplotlib.image.imread(str(png))[..., :3].astype(float)
    assert img.shape == (HEIGHT, WIDTH, 3)
    # the DOM after the scripts ran (--dump-dom lays the page out in a
    # window of another height: only the state is compared, not positions)
    dom = chromium(tmp_path, url, "--dump-dom").stdout
    error = re.search(r'data-error="([^"]*)"', dom)
    assert error is None, error.group(1)
    drawn = re.search(r'data-drawn="(\S+) (\d+)"', dom)
    rect = re.search(r'data-canvas="-?\d+ -?\d+ (\d+) (\d+)"', dom)
    assert drawn and rect, "the 3D view did not draw"
    return img, drawn.group(1), int(drawn.group(2)) / (int(rect.group(1)) * int(rect.group(2)))


def canvas_area(img):
    """The canvas of a view filling the window (``full=1``): below its bar
    of buttons (grey, then a white canvas at the left edge), above the line
    of help at the bottom."""
    edge = img[:, 2].min(axis=1)  # the bar's padding, then the white canvas
    top = int(np.argmax(edge[:200] > 0.999))
    assert 20 < top < 200, top
    return img[top : HEIGHT - 30]


def test_page_is_self_contained_and_small(page):
    html = page.read_text()
    assert "<script src" not in html and "<link" not in html
    assert "http://" not in html and "https://" not in html  # nothing to fetch
    assert html.count("class='mesh3d'") == 1
    assert os.path.getsize(page) < 5e6


@needs_chromium
def test_canvas_draws_the_mesh(page, tmp_path):
    img, key, fraction = screenshot(page, tmp_path, "method=ml_taubin&full=1", "ml_taubin")
    assert key == "ml_taubin" and 0.05 < fraction < 0.9
    area = canvas_area(img)
    grey = area.mean(axis=2)
    mesh = grey < 0.97  # the background is white
    assert 0.05 < mesh.mean() < 0.9, mesh.mean()
    # shaded, not a silhouette: many grey levels, lit and shadowed parts
    levels = np.unique(np.round(grey[mesh] * 255))
    assert len(levels) > 40 and np.ptp(grey[mesh]) > 0.4
    assert area[mesh].std() > 0.05


@needs_chromium
def test_address_selects_the_method(page, tmp_path):
    shots = {
        k: screenshot(page, tmp_path, f"method={k}&full=1", k) for k in ("noisy", "ml_taubin", "ps_lambda_mu")
    }
    for k, (_, key, fraction) in shots.items():
        assert key == k and fraction > 0.05
    area = {k: canvas_area(img) for k, (img, _, _) in shots.items()}
    assert len({a.shape for a in area.values()}) == 1
    # the noisy input and MeshLab's Taubin result look different ...
    differ = np.abs(area["noisy"] - area["ml_taubin"]).mean()
    assert differ > 0.002
    # ... while pysmooth's lambda|mu, the same mesh to rounding, looks the same
    assert np.abs(area["ps_lambda_mu"] - area["ml_taubin"]).mean() < 0.1 * differ


@needs_chromium
def test_page_without_address_shows_the_clean_mesh(page, tmp_path):
    _, key, fraction = screenshot(page, tmp_path, "", "default")
    assert key == "clean" and fraction > 0.05


# ------------------------------------------------------------------ ties
def _rows(**ml_taubin):
    """Rows of a made-up noisy comparison; MeshLab Taubin's values replaced
    by ``ml_taubin``."""
    base = dict(matvecs=20, parameters="", mapping="", input_mean=1e-3, input_rms=1e-3, input_max=3e-3)
    rows = [
        dict(
            base,
            method="MeshLab Taubin",
            family="MeshLab",
            time_s=0.0500,
            volume_change_pct=0.047,
            area_change_pct=0.690,
            clean_mean=6.2e-4,
            clean_rms=7.78e-4,
            clean_max=3.2e-3,
        ),
        dict(
            base,
            method="MeshLab HC Laplacian",
            family="MeshLab",
            time_s=0.0200,
            volume_change_pct=-0.211,
            area_change_pct=6.15,
            clean_mean=9.6e-4,
            clean_rms=1.2e-3,
            clean_max=4.8e-3,
        ),
        dict(
            base,
            method="pysmooth lambda|mu",
            family="pysmooth",
            time_s=0.0480,
            volume_change_pct=0.047,
            area_change_pct=0.690,
            clean_mean=6.2e-4,
            clean_rms=7.78e-4,
            clean_max=3.2e-3,
        ),
        dict(
            base,
            method="pysmooth Hamming N=20",
            family="pysmooth",
            time_s=0.0500,
            volume_change_pct=-0.038,
            area_change_pct=-0.217,
            clean_mean=5.2e-4,
            clean_rms=6.52e-4,
            clean_max=2.89e-3,
        ),
    ]
    rows[0].update(ml_taubin)
    return rows


def test_ties_are_not_wins():
    from pysmooth.report.html import meshlab_outcomes, meshlab_wins, tied

    assert tied("time_s", 0.050, 0.046) and not tied("time_s", 0.050, 0.040)  # 10 %
    assert tied("time_s", 0.0004, 0.0012) and not tied("time_s", 0.0004, 0.0016)  # 1 ms
    assert tied("area_change_pct", 0.690, 0.6904) and not tied("area_change_pct", 0.690, 0.692)  # 1e-3
    assert tied("clean_rms", 0.0, 0.0004) and not tied("clean_rms", 0.0, 0.0006)  # half the printed digit
    res = {"rows": _rows(), "noise": 0.002, "diag": 1.0}
    out = meshlab_outcomes(res)
    # HC Laplacian is faster by far than every pysmooth method: a win
    assert out["wins"] == meshlab_wins(res)
    assert any(w.startswith("MeshLab HC Laplacian: wall time") for w in out["wins"])
    # Taubin's time, 0.050 s against lambda|mu's 0.048 s, is within 10 %: a tie, said so
    assert not any(w.startswith("MeshLab Taubin") for w in out["wins"])
    assert any(t.startswith("MeshLab Taubin ties with pysmooth lambda|mu on wall time") for t in out["ties"])
    # a difference of 1e-14 is a tie, not a win, however it falls
    res = {"rows": _rows(clean_rms=6.52e-4 - 1e-14), "noise": 0.002, "diag": 1.0}
    out = meshlab_outcomes(res)
    assert not any("RMS distance" in w for w in out["wins"])
    assert any("RMS distance" in t and "ties with pysmooth Hamming N=20" in t for t in out["ties"])


def test_table_marks_ties_as_ties(tmp_path):
    from pysmooth.report.html import write_html

    (tmp_path / "transfer_functions.png").write_bytes(b"\x89PNG\r\n\x1a\n")
    rows = _rows(clean_rms=6.52e-4 + 1e-12)
    res = {
        "name": "m",
        "n_vertices": 3,
        "n_faces": 1,
        "diag": 1.0,
        "lambda_mu_gap": 0.0,
        "noise": 0.002,
        "rows": [dict(r, mesh="m") for r in rows],
    }
    meths, mapping = report.methods()
    write_html(str(tmp_path), [res], mapping, meths, {"pymeshlab": "x", "noise": 0.002, "seed": 0}, {})
    html = (tmp_path / "report.html").read_text()
    # clean RMS: Taubin and Hamming share the best (0.652): both marked, as a tie
    assert html.count("<td class='best tie'") == 2
    assert "0.652<sup>=</sup>" in html
    # clean max: Hamming alone is best
    assert "<td class=best>2.890</td>" in html
    assert "Ties (" in html and "a tie is not a win" in html


# a script added to a copy of the page: drag across the canvas, turn the wheel
# and press a button, as a user would (synthetic DOM events)
INTERACT = """<script>
window.addEventListener("load", function () {
  var c = document.querySelector(".mesh3d canvas"), r = c.getBoundingClientRect();
  var x = r.left + r.width / 2, y = r.top + r.height / 2;
  function pointer(type, dx) {
    c.dispatchEvent(new PointerEvent(type, {clientX: x + dx, clientY: y, button: 0, pointerId: 7, bubbles: true}));
  }
  pointer("pointerdown", 0);
  pointer("pointermove", 100);
  pointer("pointermove", 157);
  pointer("pointerup", 157);
  c.dispatchEvent(new WheelEvent("wheel", {deltaY: -200, deltaMode: 0, bubbles: true, cancelable: true}));
  document.querySelector(".mesh3d button[data-key=ml_hc]").click();
});
</script>"""


@needs_chromium
def test_drag_wheel_and_buttons(page, tmp_path):
    copy = page.with_name("interact.html")
    copy.write_text(page.read_text().replace("</body>", INTERACT + "</body>"))
    try:
        before = chromium(tmp_path, page.as_uri() + "#full=1", "--dump-dom").stdout
        after = chromium(tmp_path, copy.as_uri() + "#full=1", "--dump-dom").stdout
        img, key, fraction = screenshot(copy, tmp_path, "full=1", "interact")
    finally:
        copy.unlink()
    camera = [re.search(r'data-camera="([^"]+)"', d).group(1).split() for d in (before, after)]
    (yaw0, pitch0, dist0), (yaw1, pitch1, dist1) = ([float(v) for v in c] for c in camera)
    assert yaw1 - yaw0 == pytest.approx(1.57, abs=1e-3)  # 157 px to the right: 0.01 rad per px
    assert pitch1 == pitch0
    assert dist1 / dist0 == pytest.approx(np.exp(-200 * 0.0015), rel=1e-3)  # zoomed in
    assert key == "ml_hc" and fraction > 0.05  # the button switched the mesh
    assert re.search(r'data-drawn="ml_hc \d+"', after)
    # and the picture is the new view: not the one of the unchanged camera
    start, _, _ = screenshot(page, tmp_path, "method=ml_hc&full=1", "ml_hc")
    assert np.abs(canvas_area(img) - canvas_area(start)).mean() > 0.01
