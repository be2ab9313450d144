"""Plumbing shared by the numeric layer and the command line: files written atomically, exit codes.

Standard library only, so that every layer can import it (``numeric`` writes point
files, the command line writes everything else) without one importing the other.
"""

from .exits import EXIT_DIFFERS, EXIT_ENVIRONMENT, EXIT_INTERRUPTED, EXIT_OK, EXIT_USAGE, EnvironmentFailure
from .files import OutputError, output_directory, save_figure_atomic, write_atomic

__all__ = [
    "EXIT_DIFFERS", "EXIT_ENVIRONMENT", "EXIT_INTERRUPTED", "EXIT_OK", "EXIT_USAGE", "EnvironmentFailure",
    "OutputError", "output_directory", "save_figure_atomic", "write_atomic",
]
