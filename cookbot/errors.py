"""The one error type that reaches the user as a single line and exit status 2."""


class CookbotError(Exception):
    """Bad input or an unmet precondition, worded for the person at the terminal.

    The message names the file (and, where it has one, the line and field) so
    the user can fix it without reading a traceback.
    """
