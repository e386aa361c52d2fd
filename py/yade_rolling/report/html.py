"""The report's HTML (figures inline) and its check in a headless browser (Debian's chromium)."""
import base64
import json
import os


HTML_STYLE = ('body{font-family:sans-serif;max-width:1200px;margin:1em auto;line-height:1.4}'
              'table{border-collapse:collapse;margin:0.5em 0;font-size:90%}td,th{border:1px solid #999;padding:2px 6px}'
              'th{background:#eee}img{max-width:100%}summary{cursor:pointer;font-weight:bold}')


def _html(md, out):
    """The report's Markdown as HTML by python3-markdown (tables, Markdown inside <details>), with every
    figure of `out` embedded (data: URI), so that the HTML is one file."""
    import re
    import markdown
    body = markdown.markdown(md, extensions=['tables', 'md_in_html'])

    def embed(m):
        path = os.path.join(out, m.group(1))
        if not os.path.exists(path):
            return m.group(0)
        with open(path, 'rb') as f:
            return 'src="data:image/png;base64,%s"' % base64.b64encode(f.read()).decode()
    body = re.sub(r'src="([^":/]+\.png)"', embed, body)
    return ('<!DOCTYPE html><html><head><meta charset="utf-8"><title>yade-rolling report</title><style>%s</style></head>'
            '<body>%s</body></html>' % (HTML_STYLE, body))


# ---------------------------------------------------------------------------------------------
# the HTML as a reader sees it: loaded in a headless browser (Debian's chromium)

_BROWSER_CHECK = """<script>
window.addEventListener('load', function () {
  var imgs = document.images, loaded = 0;
  for (var i = 0; i < imgs.length; i++) if (imgs[i].complete && imgs[i].naturalWidth > 0) loaded++;
  var first = document.querySelector('table'), heading = null, n = first;
  while (n && !heading) { n = n.previousElementSibling; if (n && /^H[1-6]$/.test(n.tagName)) heading = n.textContent; }
  var text = document.body.innerText;
  var tables = document.querySelectorAll('table'), beforeFirstLong = 0, els = document.body.querySelectorAll('img, table');
  document.body.setAttribute('data-check', JSON.stringify({
    images: imgs.length, loaded: loaded, tables: tables.length, first_table_heading: heading,
    raw_markdown: ['**', '|---', '![', '](', '<details'].filter(function (m) { return text.indexOf(m) >= 0; }),
    details: document.querySelectorAll('details').length, headings: Array.prototype.map.call(document.querySelectorAll('h2'), function (h) { return h.textContent; })}));
});
</script>"""


def browser_check(html_path, browser='chromium', timeout=120):
    """Load the report in a headless browser and return what it saw (dict): images and how many loaded,
    the heading above the first table, any Markdown left raw in the text, the <details> and the h2
    headings. None when the browser is not installed."""
    import re
    import shutil
    import subprocess
    import tempfile
    exe = shutil.which(browser)
    if exe is None:
        return None
    with open(html_path) as f:
        html = f.read()
    probe = os.path.join(tempfile.mkdtemp(), 'probe.html')
    with open(probe, 'w') as f:
        f.write(html.replace('</body>', _BROWSER_CHECK + '</body>'))
    r = subprocess.run([exe, '--headless', '--no-sandbox', '--disable-gpu', '--virtual-time-budget=10000', '--dump-dom',
                        'file://' + probe], capture_output=True, text=True, timeout=timeout)
    m = re.search(r'data-check="([^"]*)"', r.stdout)
    if not m:
        raise RuntimeError('the browser did not run the check: %s' % (r.stderr[-2000:] or r.stdout[-2000:]))
    import html as htmllib
    return json.loads(htmllib.unescape(m.group(1)))
