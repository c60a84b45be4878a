"""Sphinx configuration of the documentation site: python -m sphinx -W -b html docs out/site.

The site: the getting-started tutorial and the how-to pages (sphinx-gallery: each page is a script
in docs/tutorial/ or docs/howto/, run when the site is built, its output and figures drawn by that
run), the user guide (docs/*.md through myst-parser) and the API reference (docs/api, numpydoc).
tests/test_api_docs.py builds it with warnings as errors.
"""

import os

os.environ.setdefault("MPLBACKEND", "Agg")

project = "tdfg"
author = "the tdfg authors"
copyright = "the tdfg authors, Apache-2.0"
extensions = ["sphinx.ext.autodoc", "numpydoc", "myst_parser", "sphinx_gallery.gen_gallery"]
source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
root_doc = "index"
# numpydoc renders the Parameters / Returns / Raises sections; the class pages list their own
# methods through autodoc's :members:, so numpydoc's member tables are off (they would repeat them).
numpydoc_show_class_members = False
# numpydoc loads sphinx.ext.autosummary, which by default scans every page and imports every
# documented object to look for autosummary directives; the site has none.
autosummary_generate = False
# numpydoc's validation (GL08, SS01, PR01, PR02, PR07, RT01) is tests/test_api_docs.py's, name by
# name, and is not run again in the build.
autodoc_member_order = "bysource"
autodoc_typehints = "none"  # the numpydoc sections carry the types, with their units and shapes
html_theme = "furo"
html_title = "tdfg"
exclude_patterns = [
    "_build",
    "tutorial/README.rst",
    "howto/README.rst",
    "generated/*/*.ipynb",
    "generated/*/*.py",
    "generated/*/*.zip",
]
# The user guide's pages are the repository's Markdown: their links point at files of the
# repository (source, presets, scripts), which are not pages of the site, and their headings are
# written for reading on their own.
myst_heading_anchors = 3
suppress_warnings = ["myst.xref_missing", "myst.header", "config.cache"]
myst_enable_extensions = ["dollarmath"]

sphinx_gallery_conf = {
    "examples_dirs": ["tutorial", "howto"],
    "gallery_dirs": ["generated/tutorial", "generated/howto"],
    "filename_pattern": r"/.*\.py$",  # every script runs
    "download_all_examples": False,
    "remove_config_comments": True,
    "within_subsection_order": "FileNameSortKey",
    "abort_on_example_error": True,
    "show_memory": False,
    "show_signature": False,
    "min_reported_time": 1e9,  # no timing lines: the pages read the same on every build
    "write_computation_times": False,
}
