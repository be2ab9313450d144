"""The command line: ``cli.main`` and one module per command that has grown its own room.

The commands only compose ``whitenoise_verify.derivations`` and
``whitenoise_verify.numeric``; nothing below them imports a command.
"""
