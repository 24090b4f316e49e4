"""The headless-Chromium page check (tests/browser.py) on hand-made pages: each kind of
fault a report page can have is made once, and the check must catch it."""

import base64
import struct
import time
import zlib

import pytest

from browser import (Chromium, check_page, check_pages, chromium_path, scan_html_references,
                     srcset_urls)

needs_chromium = pytest.mark.skipif(
    chromium_path() is None,
    reason="no Chromium: the page check needs Debian's chromium (apt-get install chromium), "
           "which .ci/run installs")


@pytest.fixture(scope="module")
def browser():
    """One Chromium for the module: a check in a running browser takes one or two tenths
    of a second, a fresh start about a second more."""
    with Chromium() as running:
        yield running


def png_bytes(width=3, height=2):
    """A valid RGB PNG, made without an imaging library."""
    def chunk(kind, data):
        return (struct.pack(">I", len(data)) + kind + data
                + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF))
    rows = b"".join(b"\x00" + b"\x20\x60\xa0" * width for _ in range(height))
    return (b"\x89PNG\r\n\x1a\n"
            + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0))
            + chunk(b"IDAT", zlib.compress(rows)) + chunk(b"IEND", b""))


PNG_URI = "data:image/png;base64," + base64.b64encode(png_bytes()).decode()

INLINE_SVG_FIGURE = """<figure><svg xmlns="http://www.w3.org/2000/svg" width="200" height="100"
  viewBox="0 0 200 100"><polyline points="0,90 50,40 100,60 200,10" fill="none" stroke="black"/>
  <text x="5" y="15">tip deflection</text></svg><figcaption>Figure 1</figcaption></figure>"""


def write_page(folder, body, name="index.html", title="page"):
    path = folder / name
    path.write_text(f"<!doctype html><html><head><meta charset='utf-8'><title>{title}</title>"
                    f"</head><body>{body}</body></html>", encoding="utf-8")
    return path


@needs_chromium
def test_two_embedded_png_images_pass(tmp_path, browser):
    page = write_page(tmp_path, f'<img src="{PNG_URI}" alt="a"><img src="{PNG_URI}" alt="b">',
                      title="two figures")
    check = check_page(page, browser=browser)
    assert check.ok, check.problems()
    assert check.images == 2 and check.figures == 2
    assert check.failed_images == [] and check.external_resources == []
    assert check.title == "two figures"


@needs_chromium
def test_missing_image_file_is_a_failed_image(tmp_path, browser):
    page = write_page(tmp_path, f'<img src="{PNG_URI}"><img src="missing.png">')
    check = check_page(page, browser=browser)
    assert not check.ok
    assert check.images == 2
    assert len(check.failed_images) == 1 and "missing.png" in check.failed_images[0]
    # A file of the report folder, even a missing one, is not an outside reference.
    assert check.external_resources == []


@needs_chromium
def test_image_file_beside_the_page_loads(tmp_path, browser):
    (tmp_path / "figure.png").write_bytes(png_bytes())
    page = write_page(tmp_path, '<img src="figure.png">')
    check = check_page(page, browser=browser)
    assert check.ok, check.problems()
    assert check.images == 1
    # The browser's tab is reused from page to page: nothing of the first load may hide
    # that the file is gone now.
    (tmp_path / "figure.png").unlink()
    assert check_page(page, browser=browser).failed_images


@needs_chromium
def test_network_references_are_caught_quickly(tmp_path, browser):
    # example.com and 192.0.2.7 (a documentation address) are never reached: a check that
    # let them out would wait for a connection timeout instead of failing at once.
    page = write_page(tmp_path, '<script src="https://example.com/x.js"></script>'
                                '<img src="http://example.com/a.png">'
                                '<img src="http://192.0.2.7/b.png">'
                                '<script>new WebSocket("wss://example.com/live");'
                                'fetch("http://192.0.2.7/data.json").catch(() => {});</script>')
    started = time.monotonic()
    check = check_page(page, browser=browser)
    assert time.monotonic() - started < 5
    assert not check.ok
    # The WebSocket and the fetch are not in the HTML source: only the browser sees them.
    assert {"https://example.com/x.js", "http://example.com/a.png", "http://192.0.2.7/b.png",
            "wss://example.com/live", "http://192.0.2.7/data.json"} <= set(check.external_resources)
    assert len(check.failed_images) == 2


@needs_chromium
def test_references_only_in_css_or_protocol_relative_are_caught(tmp_path, browser):
    page = write_page(tmp_path, '<style>@import "//cdn.example.org/style.css";'
                                'body { background: url(https://example.org/bg.png) }</style>'
                                '<link rel="stylesheet" href="https://example.org/plot.css">')
    check = check_page(page, browser=browser)
    assert not check.ok
    assert {"https://cdn.example.org/style.css", "https://example.org/bg.png",
            "https://example.org/plot.css"} <= set(check.external_resources)


@needs_chromium
def test_file_outside_the_report_folder_is_an_outside_reference(tmp_path, browser):
    (tmp_path / "elsewhere.png").write_bytes(png_bytes())
    report = tmp_path / "report"
    report.mkdir()
    check = check_page(write_page(report, '<img src="../elsewhere.png">'), browser=browser)
    assert check.failed_images == []
    assert check.external_resources == [(tmp_path / "elsewhere.png").as_uri()]
    # The same page is self-contained when the report's root is the folder above.
    assert check_page(report / "index.html", report_root=tmp_path, browser=browser).ok


@needs_chromium
def test_inline_svg_figure_counts(tmp_path, browser):
    check = check_page(write_page(tmp_path, INLINE_SVG_FIGURE), browser=browser)
    assert check.ok, check.problems()
    assert check.inline_svgs == 1 and check.figures == 1
    assert check.images == 0


@needs_chromium
def test_svg_image_elements_count_and_a_broken_one_is_caught(tmp_path, browser):
    svg = (f'<svg width="50" height="50"><image href="{PNG_URI}" width="10" height="10"/>'
           f'<image href="absent.png" width="10" height="10"/></svg>')
    check = check_page(write_page(tmp_path, svg), browser=browser)
    assert check.inline_svgs == 1 and check.svg_image_elements == 2 and check.images == 2
    assert len(check.failed_images) == 1 and "absent.png" in check.failed_images[0]


@needs_chromium
def test_inline_svg_that_lays_out_to_nothing_is_caught(tmp_path, browser):
    # A figure with no size, or hidden, shows the reader nothing although it is in the page.
    body = (INLINE_SVG_FIGURE + '<svg id="empty" width="0" height="0"></svg>'
            + INLINE_SVG_FIGURE.replace("<svg ", '<svg style="display:none" ', 1))
    check = check_page(write_page(tmp_path, body), browser=browser)
    assert check.inline_svgs == 3
    assert len(check.failed_images) == 2, check.failed_images
    assert "#empty" in check.failed_images[0] and "3 of 3" in check.failed_images[1]
    assert not check.ok


@needs_chromium
def test_links_external_sibling_and_missing(tmp_path, browser):
    write_page(tmp_path, "scene page", name="scene_a.html")
    page = write_page(tmp_path, '<a href="scene_a.html">scene a</a>'
                                '<a href="https://doi.org/10.0/paper">the paper</a>'
                                '<a href="mailto:someone@example.org">mail</a>')
    check = check_page(page, browser=browser)
    # An external link loads nothing: reported, not a failure.
    assert check.ok, check.problems()
    assert check.external_links == ["https://doi.org/10.0/paper"]

    missing = write_page(tmp_path, '<a href="scene_b.html">scene b</a>', name="other.html")
    check = check_page(missing, browser=browser)
    assert not check.ok
    assert check.broken_links == [(tmp_path / "scene_b.html").as_uri()]


@needs_chromium
def test_javascript_errors_are_reported(tmp_path, browser):
    page = write_page(tmp_path, "<script>drawFigure();</script>"
                                "<script>console.error('figure data missing')</script>")
    check = check_page(page, browser=browser)
    assert not check.ok
    assert any("drawFigure" in error for error in check.js_errors)
    assert any("figure data missing" in error for error in check.js_errors)


@needs_chromium
def test_page_on_disk_is_not_modified(tmp_path, browser):
    page = write_page(tmp_path, f'<img src="{PNG_URI}">' + INLINE_SVG_FIGURE)
    before = (page.read_bytes(), page.stat().st_mtime_ns, sorted(tmp_path.iterdir()))
    check_page(page, browser=browser)
    assert (page.read_bytes(), page.stat().st_mtime_ns, sorted(tmp_path.iterdir())) == before


@needs_chromium
def test_several_pages_in_one_browser(tmp_path):
    good = write_page(tmp_path, f'<img src="{PNG_URI}">', name="a.html")
    bad = write_page(tmp_path, '<img src="nothing.png">', name="b.html")
    checks = check_pages([good, bad, good])
    assert [check.ok for check in checks] == [True, False, True]
    assert [check.images for check in checks] == [1, 1, 1]


@needs_chromium
def test_a_hanging_page_times_out_and_the_browser_stays_usable(tmp_path, browser):
    stuck = write_page(tmp_path, "<script>while (true) {}</script>", name="stuck.html")
    late = write_page(tmp_path, "<script>addEventListener('load', () => setTimeout(() => "
                                "{ while (true) {} }))</script>", name="late.html")
    for page in (stuck, late):
        started = time.monotonic()
        with pytest.raises(TimeoutError):
            check_page(page, timeout=0.5, browser=browser)
        assert time.monotonic() - started < 3
    good = write_page(tmp_path, f'<img src="{PNG_URI}">', name="good.html")
    assert check_page(good, browser=browser).ok


def test_static_scan_sorts_resources_from_links(tmp_path):
    html = ('<img srcset="a.png 1x, https://x.org/b.png 2x">'
            '<div style="background-image: url(\'http://x.org/c.png\')"></div>'
            '<a href="https://x.org/page">p</a><a href="#top">t</a>'
            '<link rel="canonical" href="https://x.org/report">'
            f'<img src="{PNG_URI}"><script src="//x.org/d.js"></script>')
    found = scan_html_references(html, (tmp_path / "index.html").as_uri(), tmp_path)
    assert sorted(found["resources"]) == ["http://x.org/c.png", "https://x.org/b.png",
                                          "https://x.org/d.js"]
    assert sorted(found["links"]) == ["https://x.org/page", "https://x.org/report"]


def test_srcset_keeps_data_urls_whole():
    srcset = f"{PNG_URI} 1x, small.png 480w,large.png"
    assert srcset_urls(srcset) == [PNG_URI, "small.png", "large.png"]
