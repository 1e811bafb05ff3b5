"""`tridem report` opened in headless Chromium at 1400 px and at 390 px wide: the page is
self-contained (no reference outside it); the first screen (1400 x 900) holds the question, the
p/s figure and table and the verdict counts; every figure is laid out (inline SVG or PNG image,
every image loaded); nothing but the scroll boxes (.table, .scroll, pre) is wider than the page;
no markup reads as text (an escaped <br>, a `code` span left in backticks, an entity escaped
twice); the browser logs no console message. The first-screen screenshots
(OUT_DIR/report-1400.png, OUT_DIR/report-390.png) are kept for a person to look at.

    /usr/bin/python3 report_chromium.py TRIDEM STUDY_FOLDER OUT_DIR
Exit 77 (ctest: skipped) when chromium is missing.
"""
import html
import json
import os
import re
import shutil
import subprocess
import sys

chromium = shutil.which("chromium") or shutil.which("chromium-browser")
if chromium is None:
    print("skipped: chromium not found (Debian package chromium; scripts/install-deps.sh)")
    sys.exit(77)

tridem, study, out = sys.argv[1:4]
report = os.path.abspath(os.path.join(out, "report.html"))
widths = {1400: 900, 390: 844}  # a desktop window and a phone's
shots = {w: os.path.join(out, f"report-{w}.png") for w in widths}
for stale in [report] + list(shots.values()):
    if os.path.exists(stale):
        os.remove(stale)
failures = []

made = subprocess.run([tridem, "report", study, "-o", report], capture_output=True, text=True, timeout=300)
if made.returncode != 0:
    sys.exit(f"tridem report exited with {made.returncode}: {made.stderr}")
page = open(report, encoding="utf-8").read()

# Self-contained: nothing is fetched (the favicon and the images are data: URLs).
for ref in re.findall(r'(?:src|href)="([^"#][^"]*)"', page):
    if not ref.startswith("data:"):
        failures.append(f"the page refers to {ref[:80]}")
figures = int(re.search(r"<p>(\d+) figures \(\d+ PNG at \d+ dpi\)\.</p>", page).group(1))
if figures < 5:  # the study's p/s figure; per case its frames, fit overlay, misfit map, vectors
    failures.append(f"{figures} figures drawn, expected at least 5")
for section in ("ps", "verdicts", "cases", "statements", "tables", "configs", "versions"):
    if f'<h2 id="{section}">' not in page:
        failures.append(f"no section #{section}")
# Markup escaped into the page shows as text ("&lt;br&gt;" reads "<br>" in the browser).
escaped = re.findall(r"&lt;/?[A-Za-z][^&\n]{0,40}&gt;", page)
if escaped:
    failures.append(f"{len(escaped)} escaped tags in the page, e.g. {escaped[:3]}")
if "<tr id=\"S1\"" not in page or 'href="#S1"' not in page:
    failures.append("no statement S1 in the page, or no link to it from the verdict counts")

base = [chromium, "--headless", "--no-sandbox", "--disable-gpu", "--enable-logging=stderr", "--v=0",
        "--hide-scrollbars"]


def console_messages(stderr):
    return [line for line in stderr.splitlines() if ":CONSOLE" in line]


# The rendered DOM at each width, read by a page beside the report that loads it in frames of
# those sizes and writes what it finds into its own DOM.
probe = os.path.join(out, "report-probe.html")
frames = "".join(f'<iframe id="w{w}" src="{os.path.basename(report)}" width="{w}" height="{h}"></iframe>'
                 for w, h in widths.items())
with open(probe, "w", encoding="utf-8") as f:
    f.write(f"""<!DOCTYPE html><html><body>{frames}<pre id="probe"></pre>
<script>
window.addEventListener("load", () => {{
  const found = {{}};
  for (const frame of document.querySelectorAll("iframe")) {{
    const doc = frame.contentDocument, win = frame.contentWindow;
    const figs = [...doc.querySelectorAll("figure svg, figure img")];
    const laid = figs.filter(s => {{ const b = s.getBoundingClientRect(); return b.width > 100 && b.height > 100; }});
    const imgs = [...doc.images];
    const broken = imgs.filter(i => !(i.complete && i.naturalWidth > 0)).length;
    // Wider than the page: any element outside the scroll boxes whose box ends past the edge.
    const width = doc.documentElement.clientWidth;
    const wide = [...doc.body.querySelectorAll("*")].filter(e =>
        !e.closest(".table, .scroll, pre") && e.getBoundingClientRect().right > width + 1)
      .slice(0, 3).map(e => e.tagName + (e.id ? "#" + e.id : "") + " " + (e.textContent || "").slice(0, 40));
    // The first screen: the question, the p/s figure and table, the verdict counts start in it.
    const top = sel => {{ const e = doc.querySelector(sel); return e ? e.getBoundingClientRect().top : 1e9; }};
    const text = doc.body.textContent;
    const marks = (text.match(/<\\/?[A-Za-z][^>]{{0,40}}>|`|&(lt|gt|amp|quot);/g) || []);
    found[frame.id] = {{figures: figs.length, laid: laid.length, images: imgs.length, broken,
      scroll_width: doc.documentElement.scrollWidth, width, wide,
      question: top(".question"), figure: top("#answer figure"), table: top("#ps"),
      verdicts: top("#verdicts"), height: win.innerHeight, marks: marks.length,
      mark_examples: marks.slice(0, 3)}};
  }}
  document.getElementById("probe").textContent = JSON.stringify(found);
}});
</script></body></html>""")
dom = subprocess.run(base + ["--allow-file-access-from-files", "--virtual-time-budget=10000", "--dump-dom",
                             "file://" + os.path.abspath(probe)], capture_output=True, text=True, timeout=120)
found = re.search(r'<pre id="probe">(.*)</pre>', dom.stdout)
if found is None or not found.group(1):
    failures.append("the probe page found nothing (Chromium did not load the report)")
else:
    for frame, r in json.loads(html.unescape(found.group(1))).items():
        w = frame[1:]
        print(f"{w} px: {r['figures']} figures ({r['images']} images), "
              f"page {r['scroll_width']} px wide in {r['width']} px")
        if r["figures"] != figures or r["laid"] != figures:
            failures.append(f"{w} px: {r['figures']} figures in the DOM, {r['laid']} laid out at > 100 px, "
                            f"expected {figures}")
        if r["broken"]:
            failures.append(f"{w} px: {r['broken']} of {r['images']} images not loaded")
        if r["scroll_width"] > r["width"] or r["wide"]:
            failures.append(f"{w} px: the page is {r['scroll_width']} px wide in {r['width']} px; "
                            f"wider than it: {r['wide']}")
        if r["marks"]:
            failures.append(f"{w} px: {r['marks']} pieces of markup read as text, e.g. {r['mark_examples']}")
        if w == "1400":
            for what in ("question", "figure", "table", "verdicts"):
                if r[what] >= r["height"]:
                    failures.append(f"1400 px: the {what} starts at {r[what]:.0f} px, below the first "
                                    f"screen ({r['height']} px)")
failures += [f"console (probe): {m}" for m in console_messages(dom.stderr)]

for w, h in widths.items():
    shot = subprocess.run(base + [f"--window-size={w},{h}", f"--screenshot={shots[w]}", "file://" + report],
                          capture_output=True, text=True, timeout=120)
    failures += [f"console ({w} px): {m}" for m in console_messages(shot.stderr)]
    if not os.path.exists(shots[w]):
        failures.append(f"no screenshot at {w} px")
        continue
    try:
        from PIL import Image
    except ImportError:
        continue
    image = Image.open(shots[w]).convert("RGB")
    pixels = list(image.resize((w // 10, h // 10)).getdata())
    inked = sum(1 for p in pixels if min(p) < 200) / len(pixels)
    colours = len(set((r // 32, g // 32, b // 32) for r, g, b in pixels))
    print(f"screenshot {shots[w]}: {image.size[0]} x {image.size[1]}, {100 * inked:.1f} % inked, "
          f"{colours} colour bins")
    if image.size != (w, h) or inked < 0.01 or colours < 8:
        failures.append(f"the screenshot at {w} px looks blank")

print(f"{report}: {len(page)} bytes, {figures} figures")
if failures:
    sys.exit("\n".join(failures))
