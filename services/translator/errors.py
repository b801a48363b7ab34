"""Errors of the translator, under the language's error root."""

from shared.errors import W2WError


class TranslationError(W2WError):
    """The text describes no valid mission; the message says why."""


class NoStartError(TranslationError):
    """The text says where the mission ends but not where it starts: no reading may invent a start."""


class ModelMissingError(W2WError):
    """No trained checkpoint where one was expected."""
