"""Trail profiles from GPS tracks and elevation models (``skidpc profile``).

Small pure functions (:mod:`.geometry`: geodesic distances, slopes, densification,
reprojection; :mod:`.raster`: bilinear sampling; :mod:`.segments`: cutting by length or
slope breaks) and the pipeline :func:`profile_segments` giving ``[[segment]]`` tables;
:func:`profile_from_upload` is the request handling of the web app's ``POST /api/profile``.
numpy is imported here; gpxpy, pyproj, shapely and rasterio only inside the functions
that need them. See ``docs/terrain.md``.
"""

from __future__ import annotations

from .errors import TerrainError
from .profile import Profile, build_profile, profile_segments, segments_of
from .upload import profile_from_upload

__all__ = [
    "Profile",
    "TerrainError",
    "build_profile",
    "profile_from_upload",
    "profile_segments",
    "segments_of",
]
