"""cookbot: a robot cooking executive with continuous state recognition."""

__version__ = "0.1.0"
