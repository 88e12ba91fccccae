"""The viewer in a real browser: Debian's chromium, headless, driven by Playwright, against a live `droplab serve`."""
import io
import time
from pathlib import Path

import numpy as np
import pytest

from tests.server.conftest import LiveServer, free_port

CHROMIUM = "/usr/bin/chromium"


@pytest.fixture(scope="module")
def browser():
    assert Path(CHROMIUM).exists(), "chromium is missing: .ci/run installs Debian's chromium"
    from playwright.sync_api import sync_playwright
    with sync_playwright() as playwright:
        browser = playwright.chromium.launch(executable_path=CHROMIUM, args=[
            "--no-sandbox", "--use-angle=swiftshader", "--enable-unsafe-swiftshader"])
        yield browser
        browser.close()


@pytest.fixture(scope="module")
def service(tmp_path_factory):
    viewer_port = free_port()
    live = LiveServer(tmp_path_factory.mktemp("viewer") / "data", "--workers", "1", "--viewer-port",
                      str(viewer_port))
    live.viewer_url = f"http://127.0.0.1:{viewer_port}"
    live.start()
    yield live
    live.stop()


def open_viewer(browser, service):
    page = browser.new_page(viewport={"width": 1280, "height": 800})
    page.goto(service.viewer_url)
    page.get_by_role("tab", name="Runs").wait_for(timeout=30_000)
    return page


def choose(page, label, option):
    page.get_by_label(label, exact=True).click()
    page.get_by_role("option", name=option).click()


def scene_pixels(page):
    """The 3D canvas as an (H, W, 3) array (the control panel is cut off: it lies over the right side)."""
    from PIL import Image
    canvas = page.locator("canvas").first
    image = np.asarray(Image.open(io.BytesIO(canvas.screenshot())).convert("RGB")).astype(int)
    return image[:, : int(image.shape[1] * 0.6)]


def coloured(pixels):
    """Fraction of pixels that are clearly coloured (not the white, grey background)."""
    spread = pixels.max(axis=2) - pixels.min(axis=2)
    return float((spread > 60).mean())


def wait_for_text(page, text, timeout=120):
    page.get_by_text(text).first.wait_for(timeout=timeout * 1000)


@pytest.fixture(scope="module")
def dam_break(service):
    """A finished 2D dam break of 16 frames: the column collapses between the first and the last."""
    job = service.submit("dam_break_2d", **{"numerics.end_time": 0.3, "numerics.output_interval": 0.02})
    return service.wait(job["id"], timeout=300)


def show_dam_break(browser, service, dam_break):
    page = open_viewer(browser, service)
    choose(page, "run", f"{dam_break['id']} dam_break_2d")
    wait_for_text(page, "frame 16/16")
    return page


def test_the_page_loads_shows_the_job_and_the_canvas_is_not_blank(browser, service, dam_break):
    # twice: a browser whose camera reached the server before its view was made used to be left looking at the
    # scene from viser's default camera, where the run is a speck below the threshold (a later page, not the first)
    for _ in range(2):
        page = show_dam_break(browser, service, dam_break)
        try:
            time.sleep(1.5)
            assert coloured(scene_pixels(page)) > 0.005      # the liquid is drawn (orange) and framed
        finally:
            page.close()


def picture_change(page, before, timeout=10.0):
    """The canvas once it differs from ``before`` (or after ``timeout`` s, under load the redraw can lag the
    label) and the fraction of its pixels that changed."""
    deadline = time.monotonic() + timeout
    while True:
        time.sleep(0.5)
        now = scene_pixels(page)
        changed = float((np.abs(before - now).sum(axis=2) > 90).mean())
        if changed > 0.005 or time.monotonic() > deadline:
            return now, changed


def test_replay_moves_the_scene_when_the_slider_moves(browser, service, dam_break):
    page = show_dam_break(browser, service, dam_break)
    try:
        time.sleep(1.5)
        collapsed = scene_pixels(page)          # frame 16, shown on opening
        slider = page.get_by_role("slider")
        slider.focus()
        slider.press("Home")
        wait_for_text(page, "frame 1/16")
        standing, changed = picture_change(page, collapsed)
        assert changed > 0.005, changed         # back to the standing column: another picture
        slider.press("End")
        wait_for_text(page, "frame 16/16")
        _, changed = picture_change(page, standing)
        assert changed > 0.005, changed         # the column has collapsed again
    finally:
        page.close()


def test_every_resolution_preset_is_a_valid_case_with_an_estimate():
    from web.viewer import PRESETS, _estimate_text
    for preset in PRESETS:
        text = _estimate_text(preset)
        assert "estimated run time" in text and PRESETS[preset] in text, text


def test_the_drop_plot_shows_a_single_tiny_volume():
    """Plotly's own range for one point is +-1 around it, which hides a volume of 1e-8 m^3 on a flat line."""
    from web.viewer import _drop_figure
    figure = _drop_figure([{"time_s": 0.165, "volume_m3": 3.5e-8}])
    assert figure.layout.yaxis.range[0] == 0 and 3.5e-8 < figure.layout.yaxis.range[1] < 5e-8
    assert figure.layout.xaxis.range[1] > 0.165 and figure.layout.yaxis2.range[1] > 0.165


def test_a_drop_event_of_the_quick_preview_appears_in_the_list(browser, service):
    """The quick preset's scene (catheter_preview_3d) with a drop that falls at once (``cases.FALLING_PREFILL``: the
    preview itself grows its drop for about two seconds, three minutes here), followed live: the viewer's event
    list is under test, not the drop."""
    from cases import FALLING_PREFILL
    from web.viewer import PRESETS
    status, job = service.call("POST", "/jobs", {"case": PRESETS["quick"], "overrides": FALLING_PREFILL})
    assert status == 201
    page = open_viewer(browser, service)
    try:
        service.wait(job["id"], states=("running", "succeeded"), timeout=120)
        choose(page, "run", next(label for label in _labels(service) if label.startswith(job["id"])))
        wait_for_text(page, "drop detached", timeout=600)       # the notification
        page.get_by_role("tab", name="Drops").click()
        wait_for_text(page, "volume (m^3)")
        assert page.get_by_role("cell", name="1", exact=True).count() >= 1
    finally:
        page.close()


def test_a_job_submitted_from_the_form_appears_and_produces_frames(browser, service):
    page = open_viewer(browser, service)
    try:
        page.get_by_role("tab", name="Submit").click()
        wait_for_text(page, "estimated run time")
        page.get_by_role("button", name="submit").click()
        wait_for_text(page, "queued as job", timeout=60)
        job_id = page.get_by_text("queued as job").first.inner_text().split()[-1]
        page.get_by_role("tab", name="Runs").click()
        page.locator(f"input[type=hidden][value^='{job_id}']").wait_for(state="attached", timeout=30_000)
        page.get_by_text("frame 2/").first.wait_for(timeout=240_000)      # frames arrive as they are written
    finally:
        page.close()
    service.call("POST", f"/jobs/{job_id}/cancel")
    service.wait(job_id, timeout=120)


def test_bad_form_values_get_the_api_message(browser, service):
    page = open_viewer(browser, service)
    try:
        page.get_by_role("tab", name="Submit").click()
        field = page.get_by_label("tube outer diameter (m)")
        field.fill("0.0004")          # thinner than the bore
        field.press("Tab")
        time.sleep(0.5)
        page.get_by_role("button", name="submit").click()
        wait_for_text(page, "refused", timeout=30)
        wait_for_text(page, "outer_diameter")
    finally:
        page.close()


def test_two_browsers_keep_their_own_view(browser, service):
    first, second = open_viewer(browser, service), open_viewer(browser, service)
    try:
        choose(first, "colour by", "speed")
        wait_for_text(first, "m/s")
        time.sleep(1.0)
        assert second.locator("input[type=hidden][value=phase]").count() == 1
        assert first.locator("input[type=hidden][value=speed]").count() == 1
    finally:
        first.close()
        second.close()


def _labels(service):
    jobs = service.call("GET", "/jobs?limit=200")[1]["items"]
    return [f"{j['id']} {j['case']}" for j in jobs]


def test_the_html_replay_is_self_contained_and_draws(browser, service, tmp_path):
    job = service.submit("dam_break_2d", **{"numerics.end_time": 0.1, "numerics.output_interval": 0.02})
    service.wait(job["id"], timeout=300)
    from tests.conftest import droplab
    out = tmp_path / "replay.html"
    process = droplab("export", service.data_dir / "results" / f"{job['id']}.h5", "-o", out)
    assert process.returncode == 0, process.stderr
    html = out.read_text()
    assert "http://" not in html and "https://" not in html and "<script src" not in html   # nothing fetched
    page = browser.new_page(viewport={"width": 800, "height": 800})
    try:
        page.goto(out.as_uri())
        page.get_by_text("frame 1/6").wait_for(timeout=10_000)
        from PIL import Image
        image = np.asarray(Image.open(io.BytesIO(page.locator("canvas").screenshot())).convert("RGB")).astype(int)
        assert coloured(image) > 0.01
        page.locator("#slider").fill("5")
        page.get_by_text("frame 6/6").wait_for(timeout=10_000)
    finally:
        page.close()


def test_droplab_view_serves_one_file_and_refuses_a_missing_one(service, tmp_path):
    import subprocess
    import urllib.request
    from tests.conftest import droplab, droplab_command
    assert droplab("view", tmp_path / "nothing.h5").returncode == 2
    job = service.submit("hydrostatic_2d", **{"numerics.end_time": 0.1})
    service.wait(job["id"])
    port = free_port()
    process = subprocess.Popen([*droplab_command(), "view", str(service.data_dir / "results" / f"{job['id']}.h5"),
                                "--port", str(port)], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    try:
        for _ in range(100):
            try:
                with urllib.request.urlopen(f"http://127.0.0.1:{port}/", timeout=5) as response:
                    assert response.status == 200 and b"<html" in response.read().lower()
                    break
            except OSError:
                time.sleep(0.2)
        else:
            raise AssertionError("droplab view did not answer")
    finally:
        process.terminate()
        process.wait(30)
