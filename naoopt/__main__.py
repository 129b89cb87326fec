"""``python -m naoopt``: the command line."""

from .cli import main

raise SystemExit(main())
