"""Exception hierarchy of :mod:`contact`.

Every error caused by bad input derives from :class:`ContactError`, itself a ``ValueError``;
the message names the offending value and what was expected.
"""

from __future__ import annotations


class ContactError(ValueError):
    """Base class of all errors raised by :mod:`contact`."""


class ProfileError(ContactError):
    """A wheel profile that is not usable: not a function of y, self-intersecting, NaN, bad file."""


class WheelsetError(ContactError):
    """An invalid wheelset: profiles, back-to-back distance, radii or pose out of range."""


class NoContactError(ContactError):
    """The wheel does not reach the rail (no gap minimum within the search range)."""


class MaterialError(ContactError):
    """Elastic constants out of range (E <= 0, Poisson ratio outside (-1, 0.5))."""


class LoadError(ContactError):
    """A load, penetration or friction coefficient out of range (load <= 0, mu < 0, NaN)."""


class CreepError(ContactError):
    """Creepages or tangential-contact settings out of range (NaN velocities, grid < 1)."""


class ConvergenceError(ContactError):
    """An iterative contact solution (equilibrium, curving) did not converge."""

    def __init__(self, message: str, residual: float | None = None):
        super().__init__(message)
        self.residual = residual


class ConformalContactError(ContactError):
    """Relative curvatures without a Hertz contact (A or B not positive: conformal, receding)."""
