"""Sphinx configuration of the API reference: python -m sphinx -W -b html docs/api out/api."""

project = "tdfg"
author = "the tdfg authors"
extensions = ["sphinx.ext.autodoc", "numpydoc"]
# numpydoc renders the Parameters / Returns / Raises sections; the class pages list their own
# methods through autodoc's :members:, so numpydoc's member tables are off (they would repeat them).
numpydoc_show_class_members = False
# the same checks as tests/test_api_docs.py, so that a build with -W fails on an undocumented one
numpydoc_validation_checks = {"GL08", "SS01", "PR01", "PR02", "PR07", "RT01"}
autodoc_member_order = "bysource"
autodoc_typehints = "none"  # the numpydoc sections carry the types, with their units and shapes
html_theme = "alabaster"
exclude_patterns = ["_build"]
