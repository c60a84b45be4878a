"""Environments identified from a table of system errors: the inverse of tdfg.sepp as a convex program.

Every row of the SEPP table (tdfg.sepp) but the torquer asymmetry is linear in the one-sided 6 x 6
cross-spectral density S(w), and the asymmetry fixes a torque variance that is itself linear in S.
So "which environment gives this table?" is a semidefinite program over S at the frequencies of a
support: S_n Hermitian positive semidefinite at each node, every printed entry matched within its
precision (docs/system.md, "Table 5.2-2 as an inverse problem", C-1 ... C-4).

By job, lowest first:

* ``table``: the error table, its entries and precision, reading TOML, CSV and the report's tables;
* ``functionals``: the SEPP rows as affine functionals of a CSD tabulated on a grid (C-1, C-2);
* ``nodes``: the frequency support, the rows as functionals of its node CSDs (C-3), rms levels;
* ``program``: the two-stage semidefinite program and its result (C-4; needs the 'calibrate' extra);
* ``output``: the fitted environment as a CSD CSV table, the result as text;
* ``cli``: ``tdfg calibrate``.

The names a user calls are in ``__all__`` (and the API reference); the modules' other public names
(the grid map, the command line, the tables' constants) are importable from ``tdfg.calibrate`` too.
"""

# every public name of the modules; __all__ (below) names those a user calls
from tdfg.calibrate.cli import add_parser, cmd_calibrate  # noqa: F401
from tdfg.calibrate.functionals import SENSOR_LINEAR, GridMap, Lin, apply_map, grid_map, row_values  # noqa: F401
from tdfg.calibrate.nodes import NodeMap, Support, environment_grid_hz, evaluate, levels, node_map, support  # noqa: F401
from tdfg.calibrate.output import CSV_PAIRS, csd_csv_text, format_result, write_environment  # noqa: F401
from tdfg.calibrate.program import (  # noqa: F401
    FORCE_SCALE_M_S2,
    OBJECTIVES,
    OFF_HARMONIC_PENALTY,
    RATE_SCALE_RAD_S,
    Problem,
    Result,
    calibrate,
)
from tdfg.calibrate.table import (  # noqa: F401
    ASYMMETRY,
    BLOCK_SCALE,
    BLOCK_UNITS,
    BLOCKS,
    DASHES,
    DEFAULT_DASH,
    TABLE_PRESETS,
    CalibrateError,
    Entry,
    ErrorTable,
    load_table,
    read_table_csv,
    table_from_dict,
    table_of,
)

__all__ = [
    "CalibrateError",
    "Entry",
    "ErrorTable",
    "NodeMap",
    "Problem",
    "Result",
    "Support",
    "calibrate",
    "evaluate",
    "format_result",
    "load_table",
    "node_map",
    "support",
    "table_from_dict",
    "table_of",
    "write_environment",
]
