"""The Python tools' shared code: what tools/validate.py, tools/calibrate.py,
tools/reference/bullet-pour/measure.py and tools/ring-nesting.py all need.

- paths:     where the repository is, and paths and command lines as a report shows them
             (relative to the repository, never one machine's absolute path)
- run:       calling vdbpack (packs in parallel, `analyze --poses`) and reading its output
             folders (run.json, summary.json, radial.csv, pellets.csv)
- reference: the reference data of data/: the bed files, Table 1 of Caulkin et al.
             (2009), the rigid-body pose tables of data/reference/blender and bullet
- report:    Markdown tables, numbers and SVG plots of the generated docs

A tool puts tools/ on sys.path and imports from here; no part needs pyopenvdb or numpy,
so any Python 3.11+ runs them (tools/test_vdbpack_tools.py is their test, ctest
vdbpack_tools_py).
"""
