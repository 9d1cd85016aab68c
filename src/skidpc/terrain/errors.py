"""The one exception of :mod:`skidpc.terrain`: a bad input, worded for the user."""

from __future__ import annotations


class TerrainError(Exception):
    """An input that cannot give a profile. The message is one line and names the file
    (``trail.gpx: 3 of 120 points have no elevation; give --dem DEM.tif``); the command
    line prints it and exits with status 2."""
