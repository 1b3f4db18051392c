"""``python -m sensorless_push``: the ``sensorless-push`` command."""

from sensorless_push.cli import main

raise SystemExit(main())
