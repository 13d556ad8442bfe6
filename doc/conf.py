# Sphinx configuration of the USER-SPHFRAC documentation (doc/*.rst).
#   scripts/build-docs.sh [OUTDIR]     or     cmake --build build --target docs
# Every doc/*.rst page is listed by the index automatically (see _index_toctrees below): a new
# page needs no edit here or in index.rst.  Math is rendered by a local MathJax (Debian package
# libjs-mathjax); the build links it into _static/mathjax, so the pages work offline.
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "_ext"))

project = "USER-SPHFRAC"
author = "USER-SPHFRAC developers"
copyright = "2026, USER-SPHFRAC developers"
version = release = "0.1.0"

extensions = ["sphinx.ext.mathjax"]
master_doc = "index"
exclude_patterns = ["_build", "_ext", "html", "Thumbs.db", ".DS_Store"]
templates_path = []
html_theme = "alabaster"
html_static_path = []
html_show_sourcelink = False
html_theme_options = {"page_width": "1100px", "body_max_width": "none"}
highlight_language = "none"

# ---- local MathJax (no internet needed) ----------------------------------------------------
MATHJAX_DIRS = [os.environ.get("SPHFRAC_MATHJAX_DIR", ""), "/usr/share/javascript/mathjax",
                "/usr/share/mathjax"]
MATHJAX_DIR = next((d for d in MATHJAX_DIRS if d and os.path.isfile(os.path.join(d, "MathJax.js"))),
                   None)
if MATHJAX_DIR:
    # MathJax 2 (Debian's libjs-mathjax), linked as <outdir>/_static/mathjax by _link_mathjax
    mathjax_path = "mathjax/MathJax.js?config=TeX-AMS-MML_HTMLorMML"
    mathjax2_config = {"showMathMenu": False, "messageStyle": "none",
                       # wide display equations break at the page width instead of being cut
                       "HTML-CSS": {"linebreaks": {"automatic": True}},
                       "CommonHTML": {"linebreaks": {"automatic": True}},
                       "SVG": {"linebreaks": {"automatic": True}}}
# else: Sphinx's default (a CDN); install libjs-mathjax for offline pages


def _link_mathjax(app, exception):
    if exception is not None or not MATHJAX_DIR or app.builder.format != "html":
        return
    static = os.path.join(app.outdir, "_static")
    os.makedirs(static, exist_ok=True)
    link = os.path.join(static, "mathjax")
    if os.path.islink(link) or os.path.isfile(link):
        os.unlink(link)
    if not os.path.exists(link):
        os.symlink(MATHJAX_DIR, link)


# ---- the index lists every page, grouped by file name ---------------------------------------
# (group title, file-name prefixes); pages that match no prefix go under "Other pages".
GROUPS = [
    ("LAMMPS commands", ("pair_", "fix_", "compute_", "bond_", "atom_", "dump_", "region_")),
    ("Python tool (tools/sphfrac)", ("tools_", "python_api")),
]


def _index_toctrees(app, docname, source):
    if docname != app.config.master_doc:
        return
    docs = sorted(d for d in app.env.found_docs if d != docname and not d.startswith("_"))
    groups = [(title, [d for d in docs if d.startswith(prefixes)]) for title, prefixes in GROUPS]
    used = {d for _, ds in groups for d in ds}
    groups.append(("Other pages", [d for d in docs if d not in used]))
    text = []
    for title, ds in groups:
        if ds:
            text += ["", ".. toctree::", "   :maxdepth: 1", "   :caption: %s" % title, ""]
            text += ["   %s" % d for d in ds]
    source[0] += "\n" + "\n".join(text) + "\n"


def _index_always_outdated(app, env, added, changed, removed):
    # the page set may have changed: re-read the index so that its toctrees follow
    return [app.config.master_doc]


def setup(app):
    from sphfrac_lammps_lexer import LammpsInputLexer
    app.add_lexer("LAMMPS", LammpsInputLexer)
    app.connect("source-read", _index_toctrees)
    app.connect("env-get-outdated", _index_always_outdated)
    app.connect("build-finished", _link_mathjax)
    return {"parallel_read_safe": True}
