#!/usr/bin/env python3
"""NBDL 15 g frontal: derives input/, reference/ (mean, runs, corridors,
conventions.txt) from the five measured runs in data/ (copied unchanged from
/work/shared/data/nbdl-15g-frontal/); the builder and what it writes are in
cases/_tools/nbdl_frontal.py. Python 3 standard library only:
  python3 cases/nbdl-frontal-15g/make_reference.py
"""
import os
import runpy

here = os.path.dirname(os.path.abspath(__file__))
runpy.run_path(os.path.join(here, "..", "_tools", "nbdl_frontal.py"), {"CASE_DIR": here}, "__main__")
