"""``python -m skidpc.cli``: the same as the ``skidpc`` command."""

from . import main

main()
