"""Load a report page in headless Chromium and say whether it is self-contained.

A validation report must open offline from its folder alone: every figure embedded
(data: URI, inline SVG) or a file beside the page, nothing fetched from the network.
`check_page` loads the page as a reader's browser would and reports what it saw; tests
assert on the result.

Chromium is driven by Playwright, given the installed browser (Debian's chromium, in
headless mode) rather than a downloaded one. The page on disk is never touched: the
probe runs in the loaded page.

The network is blocked at two levels, so that a page which references it fails at once
instead of waiting for a connection that never comes:

- in the page's browser context, every http(s)/ftp request is aborted
  (`blockedbyclient`) and every WebSocket closed before it connects; each URL is
  recorded;
- on the command line, every host name resolves to NOTFOUND and every proxied connection
  (IP literals included) goes to a closed loopback port, which also covers whatever the
  browser itself might try outside the page.
"""

from __future__ import annotations

import atexit
import os
import re
import shutil
import time
from dataclasses import dataclass, field
from html.parser import HTMLParser
from pathlib import Path
from urllib.parse import unquote, urljoin, urlsplit

from playwright.sync_api import Error as PlaywrightError
from playwright.sync_api import TimeoutError as PlaywrightTimeoutError
from playwright.sync_api import sync_playwright

# Playwright adds --headless, --no-sandbox (chromium_sandbox=False: the tests may run
# as root, where Chromium's sandbox refuses to start) and switches that stop background
# traffic. There is no GPU on a build machine.
CHROMIUM_ARGS = ["--disable-gpu", "--disable-quic"]

# Every host name fails to resolve and every connection, IP literals too, is sent to a
# proxy on a loopback port where nothing listens: the request fails at once.
NETWORK_BLOCKING_ARGS = [
    "--host-resolver-rules=MAP * ~NOTFOUND",
    "--proxy-server=127.0.0.1:9",
    "--proxy-bypass-list=<-loopback>",
]

# Requests aborted before they leave the browser. Matched in Playwright's driver, so
# file: and data: loads go on without a round trip to Python per request.
NETWORK_URL = re.compile(r"^(https?|ftp):", re.IGNORECASE)
WEBSOCKET_URL = re.compile(r"^wss?:", re.IGNORECASE)

# Schemes that never leave the page: embedded content and browser-internal pages.
EMBEDDED_SCHEMES = {"data", "blob", "about", "javascript"}

# Link targets that are not documents a reader would need to have offline.
NON_DOCUMENT_LINK_SCHEMES = {"mailto", "tel"}

# <link rel=...> values whose href is only a reference, never loaded by the browser.
REFERENCE_ONLY_LINK_RELS = {"canonical", "alternate", "author", "license", "help",
                            "next", "prev", "search", "bookmark", "me"}

# Runs in the page after its load event. Lazy images are switched to eager and every
# image gets until the deadline to finish, so "failed" means failed, not "not yet".
# SVG <image> elements have no `complete`/`naturalWidth`, so their URL is decoded
# through a detached Image instead. An inline SVG figure must take up space: one that
# lays out to nothing (zero size, display:none, a broken viewBox) shows the reader nothing.
PROBE_SCRIPT = r"""
async (budgetMs) => {
  const deadline = Date.now() + budgetMs;
  const untilDeadline = (promise) => Promise.race([
    promise,
    new Promise((resolve) => setTimeout(resolve, Math.max(0, deadline - Date.now()))),
  ]);
  const settled = (img) => new Promise((resolve) => {
    if (img.complete) { resolve(); return; }
    img.addEventListener('load', resolve, {once: true});
    img.addEventListener('error', resolve, {once: true});
  });
  const shorten = (url) => url.startsWith('data:') && url.length > 80 ? url.slice(0, 77) + '...' : url;

  const imgs = Array.from(document.querySelectorAll('img'));
  for (const img of imgs) { if (img.loading === 'lazy') img.loading = 'eager'; }
  await untilDeadline(Promise.all(imgs.map(settled)));
  const failed = [];
  for (const img of imgs) {
    const url = shorten(img.currentSrc || img.getAttribute('src') || '');
    if (!img.complete) failed.push(`<img> ${url}: not loaded`);
    else if (img.naturalWidth === 0) failed.push(`<img> ${url}: broken (naturalWidth 0)`);
  }

  const inlineSvgs = Array.from(document.querySelectorAll('svg')).filter((s) => !s.ownerSVGElement);
  inlineSvgs.forEach((svg, i) => {
    const box = svg.getBoundingClientRect();
    const name = svg.id ? `#${svg.id}` : `${i + 1} of ${inlineSvgs.length}`;
    if (!(box.width > 0 && box.height > 0)) failed.push(`inline <svg> ${name}: empty (${box.width} x ${box.height})`);
  });

  const svgImages = Array.from(document.querySelectorAll('svg image'));
  const decodes = svgImages.map(async (el) => {
    const href = el.href ? el.href.baseVal : (el.getAttribute('href') || el.getAttribute('xlink:href') || '');
    if (!href) return `<svg image> without href`;
    const url = new URL(href, document.baseURI).href;
    const probe = new Image();
    probe.src = url;
    try { await probe.decode(); return null; }
    catch (error) { return `<svg image> ${shorten(url)}: broken`; }
  });
  const svgResults = await untilDeadline(Promise.all(decodes));
  if (svgResults === undefined) failed.push('<svg image> elements: not decoded before the deadline');
  else for (const r of svgResults) if (r) failed.push(r);

  return {
    imgCount: imgs.length,
    svgImageCount: svgImages.length,
    inlineSvgCount: inlineSvgs.length,
    failed: failed,
    resources: performance.getEntriesByType('resource').map((entry) => entry.name),
    title: document.title,
  };
}
"""


@dataclass
class PageCheck:
    """What Chromium saw when it loaded one page.

    `ok` is the verdict for a self-contained report page: every figure rendered, nothing
    requested from outside the report folder, every link to a page of the report leads
    to a file that exists, no JavaScript error. External links (`<a href="https://...">`)
    do not make a page fail, since nothing is loaded through them (a reference to the
    paper is fine); they are listed so that a test can require none.

    - `external_resources`: every URL the page loaded or would load that is neither
      embedded (data:, blob:, about:) nor a file under the report folder, from three
      sources: the requests Chromium saw, `performance.getEntriesByType('resource')`,
      and a scan of the HTML source (src, href, srcset, CSS url() and @import). A
      protocol-relative `//host/x` counts as `https://host/x`.
    - `failed_images`: `<img>` elements not complete or with naturalWidth 0 once loaded,
      SVG `<image>` elements whose URL does not decode, each with its URL, and
      outermost inline `<svg>` elements with an empty bounding box.
    - `js_errors`: uncaught exceptions and console.error() calls.
    """

    path: Path
    title: str = ""
    img_elements: int = 0
    svg_image_elements: int = 0
    inline_svgs: int = 0
    failed_images: list[str] = field(default_factory=list)
    external_resources: list[str] = field(default_factory=list)
    external_links: list[str] = field(default_factory=list)
    broken_links: list[str] = field(default_factory=list)
    js_errors: list[str] = field(default_factory=list)
    seconds: float = 0.0

    @property
    def images(self) -> int:
        """Raster or vector images loaded by URL: `<img>` plus SVG `<image>` elements."""
        return self.img_elements + self.svg_image_elements

    @property
    def figures(self) -> int:
        """Figures a reader sees: `<img>` elements plus outermost inline `<svg>` elements."""
        return self.img_elements + self.inline_svgs

    @property
    def ok(self) -> bool:
        """No failed figure, outside resource, broken link or JavaScript error."""
        return not (self.failed_images or self.external_resources or self.broken_links
                    or self.js_errors)

    def problems(self) -> list[str]:
        """One line per problem, for an assertion message."""
        return ([f"figure failed: {x}" for x in self.failed_images]
                + [f"outside the report folder: {x}" for x in self.external_resources]
                + [f"link to a missing page: {x}" for x in self.broken_links]
                + [f"JavaScript error: {x}" for x in self.js_errors])


def chromium_path() -> str | None:
    """The Chromium executable to use, or None when none is installed.

    `BEAMVAL_CHROMIUM` names another binary (e.g. Chrome); otherwise Debian's `chromium`.
    """
    override = os.environ.get("BEAMVAL_CHROMIUM")
    if override:
        return shutil.which(override)
    for name in ("chromium", "chromium-browser", "google-chrome", "google-chrome-stable"):
        found = shutil.which(name)
        if found:
            return found
    return None


def check_page(html_path, timeout: float = 30, *, report_root=None,
               browser: Chromium | None = None) -> PageCheck:
    """Load `html_path` in headless Chromium and report figures, outside references and errors.

    `report_root` is the folder whose files count as part of the report (default: the
    page's own folder). The check must finish within `timeout` seconds, Chromium's
    start-up included when it starts one; otherwise the page is closed and TimeoutError
    is raised.

    `browser`, a running `Chromium`, is used instead of starting one, which saves its
    start-up (about a second) per page.
    """
    started = time.monotonic()
    page = Path(html_path).resolve()
    if not page.is_file():
        raise FileNotFoundError(page)
    if browser is None:
        with Chromium(startup_timeout=timeout) as own_browser:
            return _check_in(own_browser, page, report_root, started, timeout)
    return _check_in(browser, page, report_root, started, timeout)


def check_pages(html_paths, timeout: float = 30, *, report_root=None) -> list[PageCheck]:
    """`check_page` for several pages in one Chromium, `timeout` seconds each."""
    with Chromium(startup_timeout=timeout) as browser:
        return [check_page(path, timeout, report_root=report_root, browser=browser)
                for path in html_paths]


def _check_in(browser: Chromium, page: Path, report_root, started: float,
              timeout: float) -> PageCheck:
    root = Path(report_root).resolve() if report_root is not None else page.parent
    static = scan_html_references(page.read_text(encoding="utf-8", errors="replace"),
                                  page.as_uri(), root)
    seen = browser.load(page.as_uri(), deadline=started + timeout)
    probe = seen["probe"]
    requested = set(seen["requested"]) | set(probe["resources"])
    outside = {url for url in requested if not is_inside_report(url, root)}
    outside |= set(static["resources"])
    return PageCheck(
        path=page,
        title=probe["title"],
        img_elements=probe["imgCount"],
        svg_image_elements=probe["svgImageCount"],
        inline_svgs=probe["inlineSvgCount"],
        failed_images=probe["failed"],
        external_resources=sorted(outside),
        external_links=sorted(set(static["links"])),
        broken_links=sorted(set(static["broken_links"])),
        js_errors=seen["errors"],
        seconds=time.monotonic() - started,
    )


_driver = None


def _playwright():
    """Playwright's driver (a Node process), started once per Python process.

    Playwright's synchronous API allows one running instance per thread: a check that
    starts its own browser while a test module holds one must share the driver.
    """
    global _driver
    if _driver is None:
        _driver = sync_playwright().start()
        atexit.register(_driver.stop)
    return _driver


class Chromium:
    """One headless Chromium, started through Playwright, with one tab that checks pages
    one after another.

    Use it as a context manager: on leaving, whatever happened, the browser is closed.
    Raises RuntimeError when no Chromium is installed or it does not start within
    `startup_timeout` seconds.
    """

    def __init__(self, startup_timeout: float = 30, executable: str | None = None):
        executable = executable or chromium_path()
        if executable is None:
            raise RuntimeError("no Chromium found (install Debian's chromium)")
        try:
            self.browser = _playwright().chromium.launch(
                executable_path=executable, headless=True, chromium_sandbox=False,
                args=CHROMIUM_ARGS + NETWORK_BLOCKING_ARGS, timeout=startup_timeout * 1000)
        except PlaywrightError as error:
            raise RuntimeError(f"Chromium ({executable}) did not start: {error.message}") from None
        self._requested: list[str] = []
        self._errors: list[str] = []
        self._tab = None
        # Opening a tab starts a renderer, a few tenths of a second; one tab navigated
        # from page to page pays that once.
        try:
            self._open_tab()
        except BaseException:
            self.browser.close()
            raise

    def __enter__(self):
        return self

    def __exit__(self, *exc_info):
        self.close()

    def close(self):
        """Close the browser and everything it started; safe to call more than once."""
        self.browser.close()

    def _open_tab(self):
        # A CSP in the page could forbid the evaluation the probe relies on; bypassing
        # it also lets every reference the page makes show up as a request. While
        # requests are intercepted Playwright turns the cache off, so each check loads
        # the report's files as they are on disk now.
        context = self.browser.new_context(bypass_csp=True)
        context.on("request", lambda request: self._requested.append(request.url))
        context.route(NETWORK_URL, lambda route: route.abort("blockedbyclient"))

        def block_websocket(websocket):
            self._requested.append(websocket.url)
            websocket.close()

        context.route_web_socket(WEBSOCKET_URL, block_websocket)
        tab = context.new_page()
        tab.on("pageerror", lambda error: self._errors.append(f"{error.name}: {error.message}"))

        def console_error(message):
            # Chromium logs every failed load as a console error of its own, without
            # arguments; the probe reports those images. Only the page's calls count.
            if message.type in ("error", "assert") and message.args:
                self._errors.append(f"console.{message.type}: {message.text}")

        tab.on("console", console_error)
        # alert()/confirm() would stop the page; Playwright dismisses dialogs that no
        # handler is registered for.
        self._tab = tab

    def load(self, url: str, deadline: float) -> dict:
        """Open `url`, wait for its load event, run the probe and leave the page; all by
        `deadline` (time.monotonic()) or TimeoutError.

        Returns the probe's result, every URL the page requested, and its errors.
        """
        if self._tab is None:
            self._open_tab()
        self._requested.clear()
        self._errors.clear()
        try:
            self._tab.goto(url, wait_until="load", timeout=_milliseconds_until(deadline))
            # Leave a second for the reply after the probe's own deadline. Waiting for a
            # function, unlike evaluate(), is bounded by a timeout even if the page hangs.
            budget_ms = max(0, _milliseconds_until(deadline) - 1000)
            probe = self._tab.wait_for_function(PROBE_SCRIPT, arg=budget_ms,
                                                timeout=_milliseconds_until(deadline)).json_value()
            # Leaving the page stops its scripts, and its last events arrive before the
            # navigation is done, so none of them is counted for the next page.
            self._tab.goto("about:blank", timeout=_milliseconds_until(deadline))
        except PlaywrightTimeoutError:
            self._discard_tab()
            raise TimeoutError(f"Chromium did not finish {url} in time") from None
        except PlaywrightError as error:
            self._discard_tab()
            raise RuntimeError(f"Chromium could not check {url}: {error.message}") from None
        return {"probe": probe, "requested": list(self._requested), "errors": list(self._errors)}

    def _discard_tab(self):
        """Close a tab that may be stuck in a script (its renderer goes with it)."""
        tab, self._tab = self._tab, None
        tab.context.close()


def _milliseconds_until(deadline: float) -> int:
    """Time left until `deadline` for a Playwright timeout; at least 1 ms, since 0 means none."""
    return max(1, int((deadline - time.monotonic()) * 1000))


def is_inside_report(url: str, root: Path) -> bool:
    """True for URLs that need nothing beyond the report folder: embedded content or a
    local file under `root`."""
    parts = urlsplit(url)
    scheme = parts.scheme.lower()
    if scheme in EMBEDDED_SCHEMES:
        return True
    if scheme != "file" or parts.netloc not in ("", "localhost"):
        return False
    path = Path(unquote(parts.path)).resolve()
    return path == root or root in path.parents


def scan_html_references(html: str, page_url: str, root: Path) -> dict[str, list[str]]:
    """References in the page source that reach outside the report folder.

    Returns `resources` (what a browser would load: src, href of <link>, srcset, CSS
    url() and @import, ...), `links` (hrefs of <a>/<area>, only followed on a click) and
    `broken_links` (links to files of the report folder that do not exist).
    The source is scanned as well as the loaded page because a request that fails early
    or sits in markup not rendered (a <noscript>, a blocked stylesheet's @import) may
    never show up at run time.
    """
    scanner = _ReferenceScanner()
    scanner.feed(html)
    scanner.close()
    outside = {"resources": [], "links": [], "broken_links": []}
    for kind, raw in scanner.references:
        value = raw.strip()
        if not value or value.startswith("#"):
            continue
        if kind == "links" and urlsplit(value).scheme.lower() in NON_DOCUMENT_LINK_SCHEMES:
            continue
        # On a file: page "//host/x" would resolve to a file URL, but served over
        # http(s) it is a network request: it is never part of a self-contained report.
        absolute = "https:" + value if value.startswith("//") else urljoin(page_url, value)
        if not is_inside_report(absolute, root):
            outside[kind].append(absolute)
        elif kind == "links" and urlsplit(absolute).scheme == "file":
            target = Path(unquote(urlsplit(absolute).path))
            if not target.exists():
                outside["broken_links"].append(absolute)
    return outside


class _ReferenceScanner(HTMLParser):
    """Collects (kind, url) pairs from tags, style attributes and <style> blocks."""

    LINK_TAGS = {"a", "area"}
    URL_ATTRIBUTES = {"src", "href", "xlink:href", "poster", "data", "background", "action",
                      "formaction", "manifest", "icon", "longdesc"}

    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.references: list[tuple[str, str]] = []
        self._in_style = False

    def handle_starttag(self, tag, attrs):
        rel = ""
        for name, value in attrs:
            if name == "rel" and value:
                rel = value.lower()
        for name, value in attrs:
            if value is None:
                continue
            if name == "style":
                self.references += [("resources", url) for url in css_references(value)]
            elif name in ("srcset", "imagesrcset"):
                self.references += [("resources", url) for url in srcset_urls(value)]
            elif name in self.URL_ATTRIBUTES:
                self.references.append((self._kind(tag, name, rel), value))
        if tag == "style":
            self._in_style = True

    handle_startendtag = handle_starttag

    def handle_endtag(self, tag):
        if tag == "style":
            self._in_style = False

    def handle_data(self, data):
        if self._in_style:
            self.references += [("resources", url) for url in css_references(data)]

    def _kind(self, tag, attribute, rel):
        if tag in self.LINK_TAGS and attribute in ("href", "xlink:href"):
            return "links"
        if tag in ("form", "button", "input") and attribute in ("action", "formaction"):
            return "links"
        if tag == "link" and set(rel.split()) and set(rel.split()) <= REFERENCE_ONLY_LINK_RELS:
            return "links"
        return "resources"


_CSS_URL = re.compile(r"""url\(\s*(?:"([^"]*)"|'([^']*)'|([^)'"\s]*))\s*\)""", re.IGNORECASE)
_CSS_IMPORT = re.compile(r"""@import\s+(?:"([^"]*)"|'([^']*)')""", re.IGNORECASE)
_SRCSET_CANDIDATE = re.compile(r"[\s,]*(\S+)")


def css_references(css: str) -> list[str]:
    """URLs named by url(...) and @import "..." in a style sheet or style attribute."""
    found = []
    for pattern in (_CSS_URL, _CSS_IMPORT):
        for match in pattern.finditer(css):
            found.append(next(group for group in match.groups() if group is not None))
    return found


def srcset_urls(srcset: str) -> list[str]:
    """The URLs of a srcset, parsed as the HTML standard does.

    Each candidate is a run of non-space characters (trailing commas dropped), then
    optional descriptors up to the next comma. Splitting on commas would cut data: URLs.
    """
    urls, position = [], 0
    while True:
        match = _SRCSET_CANDIDATE.match(srcset, position)
        if not match:
            return urls
        url, position = match.group(1), match.end()
        if url.endswith(","):
            urls.append(url.rstrip(","))
            continue
        urls.append(url)
        comma = srcset.find(",", position)
        if comma < 0:
            return urls
        position = comma + 1
