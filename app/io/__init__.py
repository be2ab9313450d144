"""Plumbing shared by the numeric layer and the command line: files written atomically, exit codes.

Standard library only, so that every layer can import it (``numeric`` writes point
files, the command line writes everything else) without one importing the other.
"""

from whitenoise_verify.io.exits import (EXIT_BROKEN_PIPE, EXIT_DIFFERS, EXIT_ENVIRONMENT, EXIT_INTERNAL,
    EXIT_INTERRUPTED, EXIT_OK, EXIT_TERMINATED, EXIT_USAGE, EnvironmentFailure, Terminated, run_command,
    sigterm_raises)
from whitenoise_verify.io.files import (FIGURE_SUFFIXES, OutputError, check_target, output_directory, output_file,
    save_figure_atomic, write_atomic)

__all__ = [
    "EXIT_BROKEN_PIPE", "EXIT_DIFFERS", "EXIT_ENVIRONMENT", "EXIT_INTERNAL", "EXIT_INTERRUPTED", "EXIT_OK",
    "EXIT_TERMINATED", "EXIT_USAGE", "EnvironmentFailure", "FIGURE_SUFFIXES", "OutputError", "Terminated",
    "check_target", "output_directory", "output_file",
    "run_command", "save_figure_atomic", "sigterm_raises", "write_atomic",
]
