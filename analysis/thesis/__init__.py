"""The thesis comparison (issue #11), one module per table; analysis/thesis_tables.py is its command line.

  config            the baseline launch, the stand-ins, the thesis' variants, what each table needs, the verdicts
  fmt, data, table  number formats; the records with their orders and selections; one table's .md and .csv
  kernels           which kernel's rows (auto | generic) each table takes, and its note
  table_6_1 .. table_6_6, image_size, voxels, single_child, index_2d, stack_bytes, occupancy_tables
                    one table each (occupancy_tables: occupancy_cc13 and occupancy_sm90)
  claims            the claims table, over claims_measured (rules that read results) and claims_model
                    (arithmetic and the occupancy model)
  plots             the SVG plots (matplotlib, optional)
  build             every table, the index README.md, generate and --check

The records come from octbench_results.load_records, the one reader of octbench-bench JSON; the occupancy
model and thesis_values.json from occupancy.py.
"""

import os
import sys

_ANALYSIS = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
if _ANALYSIS not in sys.path:
    sys.path.insert(0, _ANALYSIS)  # occupancy.py and octbench_results.py
