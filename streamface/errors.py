"""The exceptions streamface raises for problems a user can fix (shown as one line)."""


class StreamfaceError(Exception):
    """A problem with the user's input or environment; the CLI prints it as one line."""


class ModelFileError(StreamfaceError):
    """A face model file is missing, damaged or of an unknown format."""
