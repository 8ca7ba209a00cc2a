"""Built-in track scenarios: the default track of the ``ancf-rail run`` job.

:func:`default_alignment` is the track the main job runs when no scenario is given: tangent,
clothoid spiral with a linear cant ramp, circular curve, clothoid back with the ramp down,
tangent, on a grade with a parabolic crest curve.  :func:`default_track` bundles it with its
rails and the rail profile, ready to mesh (``scenario.rails.to_ancf(...)``) and to sweep
(``scenario.surfaces()``).

Design values (all parameters of :func:`default_alignment`): R 600 m, 90 m clothoids, 120 mm
cant on the outer (right) rail of the left-hand curve with the centre of the track as pivot,
grade +0.5 % then -0.3 % joined by a 100 m parabolic vertical curve starting at station 250 m.
The cant is balanced (:math:`h = b V^2 / (g R)`) at about 78 km/h; the ramps rise by
1.33 mm per m.
"""

from __future__ import annotations

from dataclasses import dataclass

from track.alignment import Alignment, Arc, Cant, Grade, Line, Spiral, VerticalCurve
from track.errors import TrackError
from track.profiles import RailProfile
from track.rails import RailPair
from track.surface import RailSurface, rail_surfaces

__all__ = ["TrackScenario", "default_alignment", "default_track"]


def _positive(name: str, value: object) -> float:
    try:
        v = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        raise TrackError(f"{name} {value!r}: expected a positive number") from None
    if not v > 0.0 or v == float("inf"):
        raise TrackError(f"{name} {v}: expected a positive, finite number")
    return v


def default_alignment(radius: float = 600.0, spiral_length: float = 90.0, cant: float = 0.12,
                      tangent_length: float = 100.0, arc_length: float = 200.0,
                      grades: tuple[float, float] = (0.005, -0.003),
                      vertical_curve_length: float = 100.0,
                      vertical_curve_start: float = 250.0,
                      rail_head_distance: float = 1.5) -> Alignment:
    """The default track: tangent, clothoid with a linear cant ramp, arc, clothoid, tangent.

    Parameters
    ----------
    radius : float
        Radius of the circular (left-hand) curve in m.
    spiral_length : float
        Length of each clothoid (and of its linear cant ramp) in m.
    cant : float
        Superelevation of the outer (right) rail in the curve in m, centre pivot.
    tangent_length : float
        Length of each tangent in m.
    arc_length : float
        Length of the circular curve in m.
    grades : (float, float)
        Grade before and after the crest (rise over run).
    vertical_curve_length : float
        Length of the parabolic vertical curve in m.
    vertical_curve_start : float
        Station of its start in m.
    rail_head_distance : float
        Distance of the rail heads in m (1.5 m for 1435 mm gauge).

    Returns
    -------
    track.alignment.Alignment
        Of length ``2 tangent_length + 2 spiral_length + arc_length`` (580 m by default).

    Examples
    --------
    >>> al = default_alignment()
    >>> round(al.length, 6), round(float(1 / al.curvature(290.0)), 6)
    (580.0, 600.0)
    """
    R = _positive("radius", radius)
    Ls = _positive("spiral_length", spiral_length)
    Lt = _positive("tangent_length", tangent_length)
    La = _positive("arc_length", arc_length)
    Lv = _positive("vertical_curve_length", vertical_curve_length)
    h = float(cant)
    if not 0.0 <= h < float(rail_head_distance):
        raise TrackError(f"cant {h}: expected 0 <= cant < rail head distance "
                         f"{float(rail_head_distance)} m")
    g0, g1 = (float(g) for g in grades)
    k = 1.0 / R
    total = 2 * Lt + 2 * Ls + La
    before = _positive("vertical_curve_start", vertical_curve_start)
    if before + Lv >= total:
        raise TrackError(f"vertical curve from station {before} m over {Lv} m: expected it to "
                         f"end before the end of the track at {total} m")
    horizontal = [Line(Lt), Spiral(Ls, 0.0, k), Arc(La, k), Spiral(Ls, k, 0.0), Line(Lt)]
    vertical = [Grade(before, g0), VerticalCurve(Lv, g0, g1), Grade(total - before - Lv, g1)]

    def sup(length: float, h0: float, h1: float) -> Cant:
        return Cant.superelevation(length, h0, h1, side="right")

    cants = [sup(Lt, 0.0, 0.0), sup(Ls, 0.0, h), sup(La, h, h), sup(Ls, h, 0.0),
             sup(Lt, 0.0, 0.0)]
    return Alignment(horizontal, vertical, cants, rail_head_distance=rail_head_distance)


@dataclass(frozen=True)
class TrackScenario:
    """A track ready to run: alignment, both rails and the rail profile.

    Attributes
    ----------
    name : str
    alignment : track.alignment.Alignment
    rails : track.rails.RailPair
    profile : track.profiles.RailProfile
        In the profile frame, rail inclination included; serves both rails.
    """

    name: str
    alignment: Alignment
    rails: RailPair
    profile: RailProfile

    def surfaces(self) -> dict[str, RailSurface]:
        """Exact rail surfaces ``{"left": ..., "right": ...}`` (:func:`rail_surfaces`)."""
        return rail_surfaces(self.rails, self.profile)


def default_track(inclination: str | float | None = "1:40", **alignment_options
                  ) -> TrackScenario:
    """The default track (:func:`default_alignment`) with its rails and a UIC60 (60E1)
    profile.

    Parameters
    ----------
    inclination : str, float or None
        Rail inclination of the profile (``"1:40"`` default, ``"1:20"``, an angle in rad, or
        ``None``).
    **alignment_options
        Passed to :func:`default_alignment`.

    Returns
    -------
    TrackScenario

    Examples
    --------
    >>> sc = default_track()
    >>> sc.name, len(sc.rails.left.breakpoints)
    ('default', 8)
    """
    al = default_alignment(**alignment_options)
    return TrackScenario(name="default", alignment=al, rails=RailPair(al),
                         profile=RailProfile.uic60(inclination=inclination))
