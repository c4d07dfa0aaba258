"""Errors a user can act on. The CLI prints them on one line and exits with code 2."""


class BatsuspError(ValueError):
    """A problem with the user's input (config, catalogue part, input file), stated in one line."""


class ConfigError(BatsuspError):
    """A config key has a value that is not allowed; the message names the key and what is allowed."""


class EmptyResultError(BatsuspError):
    """The input was valid but the run has nothing to give (e.g. every design pruned): exit code 1."""

    exit_code = 1
