#!/usr/bin/env python3
"""NBDL 8 g frontal, blind prediction: derives input/ and the T1 checks of
reference/conventions.txt from data/ (T1 files of /work/shared/data/
nbdl-8g-frontal-input/). With the six head files dropped into data/ it also
writes the reference and the scored [reference] block of case.toml (README.md,
"Making it scored"); builder: cases/_tools/nbdl_frontal.py. Run:
  python3 cases/nbdl-frontal-8g/make_reference.py
"""
import os
import runpy

here = os.path.dirname(os.path.abspath(__file__))
runpy.run_path(os.path.join(here, "..", "_tools", "nbdl_frontal.py"), {"CASE_DIR": here}, "__main__")
