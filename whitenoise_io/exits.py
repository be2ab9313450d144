"""The exit codes a CI job can rely on, and the error type for a failing environment.

0: every verdict and check as recorded; 1: a verdict or a Monte Carlo outcome differs
(and only that); 2: a usage error; 3: the environment failed (disk full, out of
memory, a tool or an optional dependency missing); 130: interrupted.
"""

EXIT_OK = 0
EXIT_DIFFERS = 1
EXIT_USAGE = 2
EXIT_ENVIRONMENT = 3
EXIT_INTERRUPTED = 130


class EnvironmentFailure(Exception):
    """The machine, not the user, failed: reported as one line, exit 3."""
