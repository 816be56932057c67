"""A report as a browser shows it: headless Chromium checks the page and takes its picture.

:func:`check_page` opens an HTML report in headless Chromium (Debian's ``chromium``; ``make setup``
installs it) with every ``<details>`` opened, and returns what the page did: each image and whether it
loaded (decoded with a size), and each element whose content does not fit — wider than the page, or
wider than its own box without scrolling (code that is cut off, a path that runs out of its cell).
:func:`screenshot` writes a PNG of the page. Both leave the report itself untouched (they work on a copy).
"""

from __future__ import annotations

import html
import json
import re
import shutil
import subprocess
import tempfile
from pathlib import Path

from ..model import ProbeplanError

#: Where Debian and other systems put the browser.
BROWSERS = ("chromium", "chromium-browser", "google-chrome", "google-chrome-stable")

#: Runs once the page has loaded: opens every <details>, then reports the images and what does not fit.
_CHECK_SCRIPT = """
<script>
window.addEventListener("load", () => {
  document.querySelectorAll("details").forEach(d => { d.open = true; });
  const page = document.documentElement.clientWidth;
  const images = [...document.images].map(i => ({
    alt: i.alt, loaded: i.complete && i.naturalWidth > 0, width: i.naturalWidth, height: i.naturalHeight,
    kind: i.src.slice(0, 24)}));
  const overflowing = [];
  for (const el of document.querySelectorAll("body *")) {
    const style = getComputedStyle(el);
    if (style.display === "inline" || style.display === "none") continue;
    const box = el.getBoundingClientRect();
    if (box.width === 0 && box.height === 0) continue;
    const scrolls = ["auto", "scroll"].includes(style.overflowX);
    const what = el.tagName.toLowerCase() + (el.className ? "." + el.className : "");
    const text = (el.textContent || "").trim().slice(0, 60);
    if (box.right > page + 1 && !el.closest(".scroll, pre"))
      overflowing.push({element: what, problem: "extends past the page", right: box.right, page, text});
    else if (!scrolls && el.scrollWidth > el.clientWidth + 1 && el.clientWidth > 0 && !el.closest(".scroll, pre"))
      overflowing.push({element: what, problem: "content wider than its box", content: el.scrollWidth,
                        box: el.clientWidth, text});
  }
  const out = document.createElement("pre");
  out.id = "probeplan-check";
  out.style.display = "none";
  out.textContent = JSON.stringify({images, overflowing, page, document: document.documentElement.scrollWidth});
  document.body.appendChild(out);
});
</script>
"""


def find_browser() -> str:
    """The headless browser's executable, or one clear error."""
    for name in BROWSERS:
        path = shutil.which(name)
        if path:
            return path
    raise ProbeplanError("no Chromium found (looked for chromium, chromium-browser, google-chrome); "
                         "`make setup` installs Debian's chromium")


def _chromium(args: list[str], timeout: float) -> subprocess.CompletedProcess:
    with tempfile.TemporaryDirectory(prefix="probeplan-chromium-") as profile:
        cmd = [find_browser(), "--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars",
               "--no-first-run", "--disable-extensions", f"--user-data-dir={profile}", *args]
        try:
            return subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
        except subprocess.TimeoutExpired:
            raise ProbeplanError(f"the browser did not finish within {timeout:g} s") from None


def check_page(report: Path, width: int = 1280, height: int = 900, timeout: float = 120.0) -> dict:
    """Open ``report`` in headless Chromium at ``width`` × ``height`` and return
    ``{images: [{alt, loaded, width, height, kind}], overflowing: [{element, problem, …}], page, document}``."""
    report = Path(report).resolve()
    source = report.read_text(encoding="utf-8")
    checked = source.replace("</body>", _CHECK_SCRIPT + "</body>", 1)
    # the copy sits beside the report, so links and relative paths resolve as they do for the report
    with tempfile.NamedTemporaryFile("w", suffix=".html", dir=report.parent, prefix=".check-", delete=False,
                                     encoding="utf-8") as f:
        f.write(checked)
        copy = Path(f.name)
    try:
        run = _chromium([f"--window-size={width},{height}", "--virtual-time-budget=10000", "--dump-dom",
                         copy.as_uri()], timeout)
    finally:
        copy.unlink(missing_ok=True)
    found = re.search(r'<pre id="probeplan-check"[^>]*>(.*?)</pre>', run.stdout, re.S)
    if not found:
        raise ProbeplanError(f"the browser gave no result for {report} (exit {run.returncode}): "
                             f"{(run.stderr.strip().splitlines() or ['no message'])[-1]}")
    return json.loads(html.unescape(found.group(1)))


def screenshot(page: Path, png: Path, width: int = 1280, height: int = 1800, timeout: float = 120.0) -> Path:
    """A PNG of the top ``height`` pixels of ``page`` as headless Chromium shows it at ``width``."""
    png = Path(png).resolve()
    png.parent.mkdir(parents=True, exist_ok=True)
    run = _chromium([f"--window-size={width},{height}", "--virtual-time-budget=10000", f"--screenshot={png}",
                     Path(page).resolve().as_uri()], timeout)
    if not png.is_file():
        raise ProbeplanError(f"the browser wrote no screenshot of {page} (exit {run.returncode})")
    return png
