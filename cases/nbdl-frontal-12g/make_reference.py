#!/usr/bin/env python3
"""NBDL 12 g frontal: derives input/, reference/ (mean, runs, corridors,
conventions.txt) and the [reference] block of case.toml from the ten measured
runs in data/ (from /work/shared/data/nbdl-12g-frontal/, head displacements
relative to the seat); builder: cases/_tools/nbdl_frontal.py. Run:
  python3 cases/nbdl-frontal-12g/make_reference.py
"""
import os
import runpy

here = os.path.dirname(os.path.abspath(__file__))
runpy.run_path(os.path.join(here, "..", "_tools", "nbdl_frontal.py"), {"CASE_DIR": here}, "__main__")
