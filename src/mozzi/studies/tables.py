"""The per-sample tables of a study: their names and columns.

Each batch writes one of each (``<name>.csv``), every row tagged with its
``sample``; the gathered study concatenates them. The columns are fixed so
that a batch whose samples all failed still writes every table with its header.
"""

from __future__ import annotations

from mozzi.published import KEY_COLUMNS

#: The tables of a batch (and of the gathered study), by name.
TABLES: tuple[str, ...] = ("modes", "crosspoints", "tilts", "statements", "failures")
#: Columns of each table.
COLUMNS: dict[str, tuple[str, ...]] = {
    "modes": ("sample", "mode", "speed_mps", "real", "imag", "frequency_hz", "damping_ratio"),
    "crosspoints": ("sample", *KEY_COLUMNS, "value_m", "status", "plane_position_m"),
    "tilts": ("sample", "mode", "speed_mps", "tilt_deg", "road_x_m", "line_residual_m"),
    "statements": ("sample", "id", "model_value", "met", "status"),
    "failures": ("sample", "stage", "reason"),
}
