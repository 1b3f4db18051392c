"""The ``sensorless-push`` sub-commands: each module has ``add_parser(subparsers)`` and
``run(args) -> exit code``, and calls functions of the floors below."""
