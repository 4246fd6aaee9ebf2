"""Check the built documentation site: its links and files, then every page in Chromium.

Usage: python docs/tools/check_site.py SITE_DIR [--chromium /usr/bin/chromium] [--screenshots DIR]

1. Files: every href/src/srcset of every HTML file of SITE_DIR that points into the
   site resolves to a file that exists, and a #fragment to an element of that page with
   that id (or a named anchor). No page loads a resource from outside the site.
2. Browser: the site is served on 127.0.0.1 and Debian's Chromium (driven by
   playwright, never a downloaded browser) opens every Sphinx page reached from the home
   page plus every other Sphinx HTML file of the build. Of the rustdoc output (rust/,
   some 500 pages) it opens only rust/index.html and each crate's index page; the rest
   of rustdoc's pages are checked by step 1 alone (every reference they make resolves
   to a file). A page fails on a console error, an uncaught exception, a failed request
   or an HTTP status >= 400, a request to any other host (blocked), an image that did
   not load, or math that MathJax did not render.
3. The site's search finds "eccentric"; the screenshots of the home page and of a
   gallery page are not blank.

Prints every failure and exits with 1 if there was any.
"""

from __future__ import annotations

import argparse
import asyncio
import functools
import http.server
import re
import sys
import threading
import time
from dataclasses import dataclass, field
from html.parser import HTMLParser
from io import BytesIO
from pathlib import Path
from typing import Any
from urllib.parse import unquote, urljoin, urlsplit

SEARCH_TERM = "eccentric"
RUSTDOC_DIR = "rust"  # where scripts/docs copies cargo doc's output
GALLERY_PAGE = "gallery/fig5_arm.html"
MIN_COLOURS = 64  # a blank page or a lone error message has far fewer
MIN_CONTENT = 0.03  # fraction of pixels that are not the background colour
LAUNCH_ARGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]


# -- 1. Files ---------------------------------------------------------------------------


@dataclass
class Page:
    """What one HTML file holds: its anchors and the URLs it refers to."""

    anchors: set[str] = field(default_factory=set)
    links: list[tuple[str, str]] = field(default_factory=list)  # (tag.attribute, url)
    redirect: str | None = None  # the target of <meta http-equiv="refresh" content="0; url=...">


class _PageParser(HTMLParser):
    """Collect ids, named anchors and every href/src/srcset of one HTML file."""

    def __init__(self) -> None:
        super().__init__(convert_charrefs=True)
        self.page = Page()

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        a = {k: v for k, v in attrs if v is not None}
        if "id" in a:
            self.page.anchors.add(a["id"])
        if tag == "a" and "name" in a:
            self.page.anchors.add(a["name"])
        for attr in ("href", "src"):
            if attr in a:
                self.page.links.append((f"{tag}.{attr}", a[attr]))
        if tag == "meta" and a.get("http-equiv", "").lower() == "refresh":
            match = re.search(r"url\s*=\s*['\"]?([^'\"]+)", a.get("content", ""), re.I)
            if match:
                self.page.redirect = match.group(1).strip()
                self.page.links.append(("meta.refresh", self.page.redirect))
        if "srcset" in a:
            for part in a["srcset"].split(","):
                if part.strip():
                    self.page.links.append((f"{tag}.srcset", part.strip().split()[0]))


def parse_page(path: Path) -> Page:
    parser = _PageParser()
    parser.feed(path.read_text(encoding="utf-8", errors="replace"))
    return parser.page


#: Elements whose URL the browser loads with the page (an <a href> is only followed).
LOADED = {
    "img.src",
    "img.srcset",
    "script.src",
    "link.href",
    "source.src",
    "source.srcset",
    "iframe.src",
    "video.src",
    "audio.src",
    "embed.src",
    "object.data",
}


def check_files(site: Path) -> tuple[list[str], list[Path], dict[Path, str]]:
    """Check every internal reference of every HTML file.

    Returns the failures, the HTML files and the redirect pages with their targets.
    """
    failures: list[str] = []
    # The theme leaves a Jinja macro file (_static/webpack-macros.html) among the static
    # files: no page of the site, and not valid HTML on its own.
    html_files = sorted(p for p in site.rglob("*.html") if p.relative_to(site).parts[0] != "_static")
    pages: dict[Path, Page] = {}

    def page_of(path: Path) -> Page:
        if path not in pages:
            pages[path] = parse_page(path)
        return pages[path]

    for path in html_files:
        page = page_of(path)
        rel = path.relative_to(site).as_posix()
        for kind, url in page.links:
            parts = urlsplit(url)
            if parts.scheme in ("mailto", "javascript", "data", "tel"):
                continue
            if parts.scheme or parts.netloc:
                if kind in LOADED:
                    failures.append(f"{rel}: {kind} loads {url} from outside the site")
                continue
            if not parts.path and not parts.fragment:
                continue  # "?query" or "" only
            target = (path.parent / unquote(parts.path)).resolve() if parts.path else path
            if parts.path.endswith("/") or target.is_dir():
                target = target / "index.html"
            try:
                target.relative_to(site.resolve())
            except ValueError:
                failures.append(f"{rel}: {kind} {url} points outside the site")
                continue
            if not target.is_file():
                failures.append(f"{rel}: {kind} {url}: {target.relative_to(site.resolve())} does not exist")
                continue
            fragment = parts.fragment
            if fragment and target.suffix == ".html" and kind == "a.href":
                anchors = page_of(target).anchors
                # A browser tries the fragment as written, then percent-decoded (rustdoc's ids
                # keep the escapes, e.g. impl-From%3CT%3E-for-T).
                if (
                    fragment not in anchors
                    and unquote(fragment) not in anchors
                    and not _script_anchor(target, fragment)
                ):
                    failures.append(
                        f"{rel}: {url}: no element with id {fragment!r} in {target.relative_to(site.resolve())}"
                    )
    redirects = {p: str(pages[p].redirect) for p in html_files if pages[p].redirect}
    return failures, html_files, redirects


def _script_anchor(target: Path, fragment: str) -> bool:
    """rustdoc's source pages number their lines with JavaScript (#12 or #12-34)."""
    return "/src/" in target.as_posix() and re.fullmatch(r"\d+(-\d+)?", fragment) is not None


# -- 2. Browser -------------------------------------------------------------------------


def opened_in_browser(relative: str) -> bool:
    """Whether the browser pass opens this page (a path relative to the site, with /).

    Every Sphinx page; of rustdoc's pages only rust/index.html and rust/<crate>/index.html.
    """
    parts = relative.split("/")
    if parts[0] != RUSTDOC_DIR:
        return True
    crate_index = len(parts) == 3 and parts[1] not in ("src", "static.files") and parts[2] == "index.html"
    return parts[1:] == ["index.html"] or crate_index


class _Handler(http.server.SimpleHTTPRequestHandler):
    """Serve the site quietly; remember every request answered with an error status.

    The server's own record also catches what the browser fetches for itself (e.g.
    /favicon.ico), which a page's events do not show.
    """

    errors: list[str]

    def log_message(self, format: str, *args: object) -> None:  # noqa: A002 - the base class's name
        pass

    def end_headers(self) -> None:
        # The files do not change while the check runs: let the browser cache them
        # instead of asking again for every page (rustdoc's fonts and scripts, the theme's).
        self.send_header("Cache-Control", "max-age=3600")
        super().end_headers()

    def log_request(self, code: int | str = "-", size: int | str = "-") -> None:
        try:
            status = int(code)
        except (TypeError, ValueError):
            return
        if status >= 400:
            self.errors.append(f"HTTP {status} from the server: {self.path}")


class _Server(http.server.ThreadingHTTPServer):
    daemon_threads = True

    def handle_error(self, request: Any, client_address: Any) -> None:
        """A browser that cancels a request (it navigated on) closes the connection: not an error."""
        if not isinstance(sys.exc_info()[1], (BrokenPipeError, ConnectionResetError)):
            super().handle_error(request, client_address)


def serve(site: Path, errors: list[str]) -> tuple[http.server.ThreadingHTTPServer, str]:
    """Serve SITE on 127.0.0.1 (a free port) in a daemon thread; return the server and its URL.

    Requests answered with an error status are appended to errors.
    """
    handler_class = type("Handler", (_Handler,), {"errors": errors})
    handler = functools.partial(handler_class, directory=str(site))
    server = _Server(("127.0.0.1", 0), handler)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    return server, f"http://127.0.0.1:{server.server_address[1]}/"


_WAIT_FOR_MATH = """async () => {
  if (window.MathJax && MathJax.startup && MathJax.startup.promise) { await MathJax.startup.promise; }
  return true;
}"""

_PAGE_CHECKS = """async () => {
  if (window.MathJax && MathJax.startup && MathJax.startup.promise) { await MathJax.startup.promise; }
  const problems = [];
  for (const img of document.images) {
    if (img.loading === "lazy" && !img.complete) continue;   // checked as a file instead
    if (!img.complete || img.naturalWidth === 0) problems.push("image did not load: " + img.src);
  }
  const math = document.querySelectorAll(".math, div.math, span.math").length;
  if (math > 0) {
    if (!window.MathJax) problems.push("the page has math but MathJax did not load");
    else if (document.querySelectorAll("mjx-container").length === 0) problems.push("MathJax rendered no math");
    if (document.querySelectorAll("mjx-merror").length > 0) problems.push("MathJax reported a TeX error");
  }
  const links = Array.from(document.querySelectorAll("a[href]"), a => a.href);
  return {problems, links};
}"""


class Tab:
    """One Chromium tab; records the console errors and failed requests of the page it shows."""

    def __init__(self, page: Any, origin: str) -> None:
        self.page, self.origin = page, origin
        self.problems: list[str] = []
        page.on("console", self._console)
        page.on("pageerror", lambda e: self.problems.append(f"uncaught exception: {e}"))
        page.on("requestfailed", self._failed)
        page.on("response", lambda r: r.status >= 400 and self.problems.append(f"HTTP {r.status}: {r.url}"))

    def _console(self, message: Any) -> None:
        if message.type == "error":
            self.problems.append(f"console error: {message.text}")

    def _failed(self, request: Any) -> None:
        reason = request.failure or ""
        # Cancelled (the next navigation, a redirect page) is no failure; blocked requests
        # to other hosts are reported by the route handler.
        if "ERR_ABORTED" not in reason and "ERR_BLOCKED_BY_CLIENT" not in reason:
            self.problems.append(f"request failed: {request.url} ({reason})")

    async def visit(self, url: str, redirect: str | None = None) -> tuple[list[str], list[str]]:
        """Open url (a redirect page: and wait for its target); return (problems, same-site links)."""
        self.problems = []
        page = self.page
        links: list[str] = []
        try:
            response = await page.goto(url, wait_until="load", timeout=60_000)
            if response is None or not response.ok:
                status = "no response" if response is None else f"HTTP {response.status}"
                self.problems.append(f"page did not load: {status}")
            if redirect is not None:
                target = urljoin(url, redirect).split("#")[0]
                await page.wait_for_url(lambda u: u.split("#")[0] == target, wait_until="load", timeout=60_000)
            found = await page.evaluate(_PAGE_CHECKS)  # one round trip: math, images, links
            self.problems.extend(found["problems"])
            links = found["links"]
        except Exception as err:  # noqa: BLE001 - playwright's errors: time-outs, a destroyed context
            if "Execution context was destroyed" not in str(err):
                self.problems.append(f"{type(err).__name__}: {err}")
        return list(self.problems), [u for u in links if u.startswith(self.origin)]


def page_url(origin: str, url: str) -> str | None:
    """The page part of a same-site URL (no fragment or query), or None for non-pages."""
    path = urlsplit(url).path
    if path.endswith("/"):
        path += "index.html"
    if not path.endswith(".html"):
        return None
    return urljoin(origin, path.lstrip("/"))


def check_in_browser(
    site: Path, html_files: list[Path], redirects: dict[Path, str], chromium: str, shots: Path, tabs: int
) -> tuple[list[str], int]:
    """Visit every page in `tabs` parallel tabs; check search and screenshots."""
    return asyncio.run(_check_in_browser(site, html_files, redirects, chromium, shots, tabs))


async def _check_in_browser(
    site: Path, html_files: list[Path], redirects: dict[Path, str], chromium: str, shots: Path, tabs: int
) -> tuple[list[str], int]:
    from playwright.async_api import async_playwright

    failures: list[str] = []
    server_errors: list[str] = []
    server, origin = serve(site, server_errors)
    try:
        async with async_playwright() as pw:
            browser = await pw.chromium.launch(executable_path=chromium, args=LAUNCH_ARGS, headless=True)
            context = await browser.new_context(viewport={"width": 1280, "height": 900}, service_workers="block")

            async def only_this_site(route: Any) -> None:
                url = route.request.url
                if url.startswith((origin, "data:")):
                    await route.continue_()
                else:
                    failures.append(f"request to another host blocked: {url}")
                    await route.abort("blockedbyclient")

            await context.route("**/*", only_this_site)
            redirect_of = {urljoin(origin, p.relative_to(site).as_posix()): t for p, t in redirects.items()}
            home = urljoin(origin, "index.html")
            seen: set[str] = {home}
            queue: asyncio.Queue[tuple[str, bool]] = asyncio.Queue()
            queue.put_nowait((home, True))
            opened = 0

            async def work(tab: Tab) -> None:
                nonlocal opened
                while True:
                    url, crawl = await queue.get()
                    problems, links = await tab.visit(url, redirect_of.get(url))
                    opened += 1
                    failures.extend(f"{url[len(origin) :]}: {p}" for p in problems)
                    for link in links if crawl else ():
                        target = page_url(origin, link)
                        if target and target not in seen and opened_in_browser(target[len(origin) :]):
                            seen.add(target)
                            queue.put_nowait((target, True))
                    queue.task_done()

            workers = [asyncio.create_task(work(Tab(await context.new_page(), origin))) for _ in range(tabs)]
            await queue.join()
            reached = len(seen)
            for path in html_files:
                url = urljoin(origin, path.relative_to(site).as_posix())
                if url not in seen and opened_in_browser(path.relative_to(site).as_posix()):
                    seen.add(url)
                    queue.put_nowait((url, False))
            await queue.join()
            files_only = sum(not opened_in_browser(p.relative_to(site).as_posix()) for p in html_files)
            for w in workers:
                w.cancel()
            print(
                f"browser: {opened} pages opened ({reached} reached from the home page, "
                f"{opened - reached} more files of the build); "
                f"{files_only} rustdoc pages checked as files only"
            )

            page = await context.new_page()
            failures.extend(await check_search(page, origin))
            failures.extend(await check_screenshots(page, origin, shots))
            await browser.close()
    finally:
        server.shutdown()
    failures.extend(sorted(set(server_errors)))
    return failures, opened


async def check_search(page: Any, origin: str) -> list[str]:
    """The search page lists at least one result for SEARCH_TERM."""
    await page.goto(urljoin(origin, f"search.html?q={SEARCH_TERM}"), wait_until="load")
    count = 0
    for _ in range(150):  # Sphinx's search fills the list from searchindex.js: up to 30 s
        count = await page.locator("#search-results li, ul.search li").count()
        if count:
            break
        await page.wait_for_timeout(200)
    print(f"search: {count} results for {SEARCH_TERM!r}")
    return [] if count else [f"search.html?q={SEARCH_TERM}: no results"]


async def check_screenshots(page: Any, origin: str, shots: Path) -> list[str]:
    """Screenshots of the home page and a gallery page have content (not one flat colour)."""
    from PIL import Image

    failures = []
    shots.mkdir(parents=True, exist_ok=True)
    for name, path in (("home", "index.html"), ("gallery", GALLERY_PAGE)):
        await page.goto(urljoin(origin, path), wait_until="load")
        await page.evaluate(_WAIT_FOR_MATH)
        png = await page.screenshot(full_page=False)
        (shots / f"{name}.png").write_bytes(png)
        image = Image.open(BytesIO(png)).convert("RGB")
        counts = image.getcolors(maxcolors=1 << 24) or []
        pixels = image.width * image.height
        content = 1.0 - max(n for n, _ in counts) / pixels
        print(
            f"screenshot {name}: {image.width}x{image.height}, {len(counts)} colours, "
            f"{content:.1%} of the pixels differ from the background colour ({shots / (name + '.png')})"
        )
        if len(counts) < MIN_COLOURS or content < MIN_CONTENT:
            failures.append(f"screenshot of {path} looks blank: {len(counts)} colours, {content:.1%} content")
    return failures


# -- main -------------------------------------------------------------------------------


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("site", type=Path, help="the built site (docs/_build/html)")
    parser.add_argument("--chromium", default="/usr/bin/chromium")
    parser.add_argument("--screenshots", type=Path, default=None, help="where to write the PNGs")
    parser.add_argument("--tabs", type=int, default=4, help="pages open at once (default 4)")
    args = parser.parse_args(argv)
    site = args.site.resolve()
    if not (site / "index.html").is_file():
        print(f"check_site: {site / 'index.html'} does not exist", file=sys.stderr)
        return 1
    start = time.monotonic()
    failures, html_files, redirects = check_files(site)
    print(
        f"files: {len(html_files)} HTML files ({len(redirects)} of them redirects), {len(failures)} broken references"
    )
    shots = args.screenshots or site.parent / "screenshots"
    browser_failures, opened = check_in_browser(site, html_files, redirects, args.chromium, shots, args.tabs)
    failures += browser_failures
    print(f"checked in {time.monotonic() - start:.0f} s")
    if failures:
        print(f"\n{len(failures)} failures:", file=sys.stderr)
        for failure in failures:
            print(f"  {failure}", file=sys.stderr)
        return 1
    print(f"site OK: {len(html_files)} HTML files, {opened} pages opened in Chromium")
    return 0


if __name__ == "__main__":
    sys.exit(main())
