"""Load a report page in headless Chromium and say whether it is self-contained.

A validation report must open offline from its folder alone: every figure embedded
(data: URI, inline SVG) or a file beside the page, nothing fetched from the network.
`check_page` loads the page as a reader's browser would and reports what it saw; tests
assert on the result.

Chromium is driven through the DevTools protocol over `--remote-debugging-pipe`
(NUL-terminated JSON on file descriptors 3 and 4), so nothing beyond the standard
library is needed and the page on disk is never touched: the probe runs in the loaded
page through `Runtime.evaluate`.

Network blocking, on by default, works at two levels so that a page which references
the network fails at once instead of waiting for a connection that never comes:

- in the page's session, `Fetch` intercepts every http(s)/ws(s)/ftp request and fails it
  (`BlockedByClient`), and the URL is recorded;
- on the command line, every host name resolves to NOTFOUND and every proxied connection
  (IP literals included) goes to a closed loopback port, which also covers whatever the
  browser itself might try outside the page.
"""

from __future__ import annotations

import fcntl
import json
import os
import re
import select
import shutil
import signal
import subprocess
import tempfile
import time
from dataclasses import dataclass, field
from html.parser import HTMLParser
from pathlib import Path
from urllib.parse import unquote, urljoin, urlsplit

# Quiet, reproducible start on a machine without network or display.
CHROMIUM_FLAGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--no-default-browser-check",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--disable-extensions",
    "--disable-default-apps",
    "--mute-audio",
    "--remote-debugging-pipe",
]

# Every host name fails to resolve and every connection, IP literals too, is sent to a
# proxy on a loopback port where nothing listens: the request fails at once.
NETWORK_BLOCKING_FLAGS = [
    "--host-resolver-rules=MAP * ~NOTFOUND",
    "--proxy-server=127.0.0.1:9",
    "--proxy-bypass-list=<-loopback>",
]

# Requests that the page session fails before they leave the browser.
BLOCKED_URL_PATTERNS = ["http://*", "https://*", "ws://*", "wss://*", "ftp://*"]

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
# through a detached Image instead.
PROBE_SCRIPT = r"""
(async (budgetMs) => {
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
    inlineSvgCount: Array.from(document.querySelectorAll('svg')).filter((s) => !s.ownerSVGElement).length,
    failed: failed,
    resources: performance.getEntriesByType('resource').map((entry) => entry.name),
    title: document.title,
  };
})
"""


@dataclass
class PageCheck:
    """What Chromium saw when it loaded one page.

    `ok` is the verdict for a self-contained report page: every image loaded, nothing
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
      and SVG `<image>` elements whose URL does not decode, each with its URL.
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
        """No failed image, outside resource, broken link or JavaScript error."""
        return not (self.failed_images or self.external_resources or self.broken_links
                    or self.js_errors)

    def problems(self) -> list[str]:
        """One line per problem, for an assertion message."""
        return ([f"image failed: {x}" for x in self.failed_images]
                + [f"outside the report folder: {x}" for x in self.external_resources]
                + [f"link to a missing page: {x}" for x in self.broken_links]
                + [f"JavaScript error: {x}" for x in self.js_errors])


def chromium_path() -> str | None:
    """The Chromium executable to use, or None when none is installed.

    `BEAMVAL_CHROMIUM` names another binary (e.g. Chrome); otherwise Debian's `chromium`.
    """
    override = os.environ.get("BEAMVAL_CHROMIUM")
    if override:
        return override if shutil.which(override) else None
    for name in ("chromium", "chromium-browser", "google-chrome", "google-chrome-stable"):
        found = shutil.which(name)
        if found:
            return found
    return None


def check_page(html_path, timeout: float = 30, *, report_root=None,
               block_network: bool = True, browser: Chromium | None = None) -> PageCheck:
    """Load `html_path` in headless Chromium and report images, outside references and errors.

    `report_root` is the folder whose files count as part of the report (default: the
    page's own folder). The check must finish within `timeout` seconds, Chromium's
    start-up included when it starts one; otherwise Chromium is killed and TimeoutError
    is raised. `block_network=False` lets requests out (they are still reported).

    `browser`, a running `Chromium`, is used instead of starting one: the page gets a
    fresh tab of its own, which saves the start-up (about a second) per page.
    """
    started = time.monotonic()
    page = Path(html_path).resolve()
    if not page.is_file():
        raise FileNotFoundError(page)
    if browser is None:
        with Chromium(block_network=block_network, startup_timeout=timeout) as own_browser:
            return _check_in(own_browser, page, report_root, started, timeout)
    if browser.block_network != block_network:
        raise ValueError(f"the browser was started with block_network={browser.block_network}")
    return _check_in(browser, page, report_root, started, timeout)


def check_pages(html_paths, timeout: float = 30, *, report_root=None,
                block_network: bool = True) -> list[PageCheck]:
    """`check_page` for several pages in one Chromium, `timeout` seconds each."""
    with Chromium(block_network=block_network, startup_timeout=timeout) as browser:
        return [check_page(path, timeout, report_root=report_root,
                           block_network=block_network, browser=browser)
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


class Chromium:
    """One headless Chromium driven over a DevTools pipe.

    Use it as a context manager: on leaving, whatever happened, Chromium is killed with
    its whole process group and its temporary profile removed. Raises RuntimeError when
    no Chromium is installed or it does not come up. Any wait for Chromium past the
    current deadline (`startup_timeout` seconds for the start, then the one given to
    `load`) kills it and raises TimeoutError; the object is closed from then on.
    """

    def __init__(self, block_network: bool = True, startup_timeout: float = 30,
                 executable: str | None = None):
        executable = executable or chromium_path()
        if executable is None:
            raise RuntimeError("no Chromium found (install Debian's chromium)")
        self.block_network = block_network
        self.deadline = time.monotonic() + startup_timeout
        self.profile = tempfile.mkdtemp(prefix="beamval-chromium-")
        self.log = tempfile.TemporaryFile()
        self._buffer = b""
        self._next_id = 0
        self._events: list[dict] = []
        flags = CHROMIUM_FLAGS + (NETWORK_BLOCKING_FLAGS if block_network else [])
        to_browser_read, self._to_browser = os.pipe()
        self._from_browser, from_browser_write = os.pipe()

        def put_pipe_on_fds_3_and_4():
            # Chromium reads commands from fd 3 and writes replies to fd 4. Lift both
            # ends above 4 first so that neither dup2 overwrites the other.
            commands = fcntl.fcntl(to_browser_read, fcntl.F_DUPFD, 10)
            replies = fcntl.fcntl(from_browser_write, fcntl.F_DUPFD, 10)
            os.dup2(commands, 3)
            os.dup2(replies, 4)

        try:
            # A session of its own, so that the renderer and helper processes can be
            # killed together with the browser. close_fds=False keeps fds 3 and 4 open
            # across exec; Python's own descriptors are not inheritable anyway.
            self.process = subprocess.Popen(
                [executable, *flags, f"--user-data-dir={self.profile}", "about:blank"],
                stdin=subprocess.DEVNULL, stdout=self.log, stderr=self.log,
                preexec_fn=put_pipe_on_fds_3_and_4, close_fds=False, start_new_session=True)
        except BaseException:
            os.close(self._to_browser)
            os.close(self._from_browser)
            self.log.close()
            shutil.rmtree(self.profile, ignore_errors=True)
            raise
        finally:
            os.close(to_browser_read)
            os.close(from_browser_write)
        self.closed = False
        try:
            self.command("Browser.getVersion")
        except BaseException:
            self.close()
            raise

    def __enter__(self):
        return self

    def __exit__(self, *exc_info):
        self.close()

    def close(self):
        """Kill Chromium and everything it started; safe to call more than once."""
        if self.closed:
            return
        self.closed = True
        try:
            os.killpg(self.process.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
        self.process.wait()
        for fd in (self._to_browser, self._from_browser):
            try:
                os.close(fd)
            except OSError:
                pass
        self.log.close()
        shutil.rmtree(self.profile, ignore_errors=True)

    def load(self, url: str, deadline: float) -> dict:
        """Navigate a fresh tab to `url`, wait for its load event, run the probe, close
        the tab; all by `deadline` (time.monotonic()) or TimeoutError.

        Returns the probe's result, every URL the page requested, and its errors.
        """
        if self.closed:
            raise RuntimeError("this Chromium has been closed")
        self.deadline = deadline
        # The tab Chromium opens at start-up has its renderer running already, which
        # saves a few tenths of a second; later pages get a tab of their own.
        blank_tabs = [t["targetId"] for t in self.command("Target.getTargets")["targetInfos"]
                      if t["type"] == "page" and t["url"] == "about:blank" and not t["attached"]]
        target = blank_tabs[0] if blank_tabs else \
            self.command("Target.createTarget", {"url": "about:blank"})["targetId"]
        session = self.command("Target.attachToTarget",
                               {"targetId": target, "flatten": True})["sessionId"]
        for domain in ("Page", "Runtime", "Network"):
            self.command(f"{domain}.enable", session=session)
        if self.block_network:
            self.command("Fetch.enable", {"patterns": [{"urlPattern": p} for p in BLOCKED_URL_PATTERNS]},
                         session=session)
        self._events.clear()
        navigation = self.command("Page.navigate", {"url": url}, session=session)
        if navigation.get("errorText"):
            raise RuntimeError(f"Chromium could not open {url}: {navigation['errorText']}")
        self.wait_for_event("Page.loadEventFired", session)
        # Leave a second for Chromium's reply after the probe's own deadline.
        budget_ms = max(0, int((self.deadline - time.monotonic() - 1.0) * 1000))
        reply = self.command("Runtime.evaluate", {
            "expression": f"({PROBE_SCRIPT})({budget_ms})",
            "awaitPromise": True, "returnByValue": True}, session=session)
        if "exceptionDetails" in reply:
            raise RuntimeError(f"page probe failed: {describe_exception(reply['exceptionDetails'])}")
        self.command("Target.closeTarget", {"targetId": target})
        requested, errors = [], []
        for event in self._events:
            if event.get("sessionId") != session:
                continue
            method, params = event["method"], event.get("params", {})
            if method == "Network.requestWillBeSent":
                requested.append(params["request"]["url"])
            elif method == "Network.webSocketCreated":
                requested.append(params["url"])
            elif method == "Runtime.exceptionThrown":
                errors.append(describe_exception(params["exceptionDetails"]))
            elif method == "Runtime.consoleAPICalled" and params.get("type") in ("error", "assert"):
                errors.append("console.error: " + " ".join(
                    str(arg.get("value", arg.get("description", ""))) for arg in params.get("args", [])))
        return {"probe": reply["result"]["value"], "requested": requested, "errors": errors}

    def command(self, method: str, params: dict | None = None, session: str | None = None) -> dict:
        """Send one DevTools command and return its result; events meanwhile are kept."""
        self._next_id += 1
        message = {"id": self._next_id, "method": method, "params": params or {}}
        if session:
            message["sessionId"] = session
        os.write(self._to_browser, json.dumps(message).encode() + b"\0")
        while True:
            reply = self._receive()
            if reply.get("id") == message["id"]:
                if "error" in reply:
                    raise RuntimeError(f"{method}: {reply['error'].get('message')}")
                return reply.get("result", {})

    def wait_for_event(self, method: str, session: str) -> dict:
        """The first event `method` of `session` since the last navigation, waiting for it."""
        while True:
            for event in self._events:
                if event["method"] == method and event.get("sessionId") == session:
                    return event
            self._receive()

    def _receive(self) -> dict:
        """The next message from Chromium. Events are handled or kept on the way."""
        while b"\0" not in self._buffer:
            remaining = self.deadline - time.monotonic()
            if remaining <= 0:
                # The tab may be stuck in a script and the pipe mid-message: this browser
                # is of no use any more, and a check must leave no Chromium running.
                self.close()
                raise TimeoutError("Chromium did not finish in time; it was killed")
            ready, _, _ = select.select([self._from_browser], [], [], remaining)
            if not ready:
                continue
            chunk = os.read(self._from_browser, 1 << 16)
            if not chunk:
                raise RuntimeError("Chromium exited during the page check:\n" + self._log_tail())
            self._buffer += chunk
        raw, _, self._buffer = self._buffer.partition(b"\0")
        message = json.loads(raw)
        if "method" in message:
            self._handle_event(message)
        return message

    def _handle_event(self, event: dict):
        self._events.append(event)
        session = event.get("sessionId")
        # Answer without waiting for the reply: the reply is just an empty result.
        if event["method"] == "Fetch.requestPaused":
            self._send_without_reply("Fetch.failRequest", {
                "requestId": event["params"]["requestId"], "errorReason": "BlockedByClient"}, session)
        elif event["method"] == "Page.javascriptDialogOpening":
            # alert()/confirm() would stop the page until someone clicks.
            self._send_without_reply("Page.handleJavaScriptDialog", {"accept": True}, session)

    def _send_without_reply(self, method, params, session):
        self._next_id += 1
        message = {"id": self._next_id, "method": method, "params": params, "sessionId": session}
        os.write(self._to_browser, json.dumps(message).encode() + b"\0")

    def _log_tail(self, size: int = 4000) -> str:
        self.log.seek(0)
        return self.log.read().decode(errors="replace")[-size:]


def describe_exception(details: dict) -> str:
    """A one-line description of a DevTools ExceptionDetails."""
    exception = details.get("exception") or {}
    text = exception.get("description") or details.get("text", "exception")
    return f"{text.splitlines()[0]} (line {details.get('lineNumber', 0) + 1})"
