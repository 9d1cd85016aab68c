"""``python -m skidpc.cli``: the same as the ``skidpc`` command."""

from . import app

app()
