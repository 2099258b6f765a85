"""The harness's error classes: each known failure is one of these, and the command line turns it into one
line on stderr with its exit status (2: the command line asked for something wrong or impossible, 1: the
work itself failed)."""


class HarnessError(Exception):
    """A failure the harness knows how to explain in one line."""
    exit_status = 1


class UsageError(HarnessError):
    """The command line (or a file it names) asks for something wrong: nothing has been run."""
    exit_status = 2


class WorkLimitError(UsageError):
    """The command line asks for more work than the stated limit; the message says how to lift it."""


class FlightError(HarnessError):
    """The FMU refused a value or a step; the message includes what the FMU logged."""


class OutputError(HarnessError):
    """The results could not be written; whatever the folder held before is left as it was."""
