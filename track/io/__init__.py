"""Track alignments from files: design tables, LandXML 1.2 and IFC 4.3.

One module per format behind a small registry (:data:`READERS`, :func:`read`):

=================================  ============================================================
:func:`read_design_table`          CSV or TOML design table (industry units) -> Alignment
:func:`design_table_from_rows`     the same from a list of row dicts
:func:`read_landxml`               LandXML 1.2 ``<Alignment>`` with ``<Profile>``, ``<Cant>``
:func:`read_ifc`                   IFC 4.3 ``IfcAlignment`` through ifcopenshell (extra ``ifc``)
:func:`landxml_records`,           the plain SI records behind the readers (per element, with
:func:`ifc_records`                the file's own points and directions)
:func:`build_alignment`            records -> :class:`track.alignment.Alignment`
:func:`element_misfits`            each element built alone vs the end the file states
=================================  ============================================================

Formats, conventions and the checks the readers make: ``docs/track_io.md``.

Examples
--------
>>> from track.io import READERS, design_table_from_rows
>>> sorted(READERS)
['ifc', 'landxml', 'table']
>>> rows = [dict(station=0, radius="inf"), dict(station=100, radius=500,
...         transition="clothoid", transition_length=50), dict(station=300)]
>>> design_table_from_rows(rows).length
300.0
"""

from __future__ import annotations

import os
from typing import Any, Callable

from track.errors import FormatError
from track.io.ifc import ifc_records, read_ifc
from track.io.landxml import landxml_records, read_landxml
from track.io.records import (
    UNIT_ALIASES,
    AlignmentRecord,
    MisfitWarning,
    anchor_to_file,
    CantRecord,
    HorizontalRecord,
    VerticalRecord,
    angle_factor,
    build_alignment,
    build_segment,
    cant_elevations,
    cant_pieces_to_records,
    curvature_factor,
    degree_of_curve_to_curvature,
    element_misfits,
    grade_factor,
    length_factor,
    replace,
)
from track.io.table import design_table_from_rows, read_design_table

__all__ = [
    "HorizontalRecord",
    "VerticalRecord",
    "CantRecord",
    "AlignmentRecord",
    "build_alignment",
    "build_segment",
    "element_misfits",
    "anchor_to_file",
    "MisfitWarning",
    "read",
    "READERS",
    "EXTENSIONS",
    "read_design_table",
    "design_table_from_rows",
    "read_landxml",
    "landxml_records",
    "read_ifc",
    "ifc_records",
]

#: format name -> reader (path, **options) -> Alignment (or a list of them).
READERS: dict[str, Callable[..., Any]] = {
    "landxml": read_landxml,
    "ifc": read_ifc,
    "table": read_design_table,
}
#: file suffix (lower case) -> format name of :data:`READERS`.
EXTENSIONS: dict[str, str] = {
    ".xml": "landxml",
    ".landxml": "landxml",
    ".ifc": "ifc",
    ".csv": "table",
    ".toml": "table",
}


def read(path: str | os.PathLike, format: str | None = None, **options: Any):
    """Read an alignment file with the reader of its format.

    Parameters
    ----------
    path : path-like
        The file.
    format : {"landxml", "ifc", "table"}, optional
        Default: from the suffix (:data:`EXTENSIONS`).
    **options
        Passed to the reader (:func:`read_landxml`, :func:`read_ifc`,
        :func:`read_design_table`).

    Returns
    -------
    track.alignment.Alignment or list of them

    Raises
    ------
    FormatError
        Unknown format or suffix, or what the reader raises.
    """
    if format is None:
        if not isinstance(path, (str, os.PathLike)):
            raise FormatError(f"path must be a path, got {type(path).__name__} {path!r}")
        suffix = os.path.splitext(os.fspath(path))[1].lower()
        if suffix not in EXTENSIONS:
            raise FormatError(f"cannot tell the format of {os.fspath(path)!r} from its suffix"
                              f" {suffix!r}; known: {sorted(EXTENSIONS)} (or pass format=)")
        format = EXTENSIONS[suffix]
    if format not in READERS:
        raise FormatError(f"unknown format {format!r}; expected one of {sorted(READERS)}")
    return READERS[format](path, **options)
