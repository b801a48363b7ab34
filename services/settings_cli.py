"""Flags for a service, derived from its settings class: one flag per field, ``--field-name``.

A flag wins over the ``W2W_*`` environment variable, which wins over the default. A bad value
stops the service at start with the setting's name and the reason.
"""

from __future__ import annotations

import argparse

from pydantic import ValidationError
from pydantic_settings import BaseSettings

from shared.errors import W2WError
from shared.language import first_problem


class SettingsError(W2WError):
    """A service setting with a value it cannot run with."""


def add_flags(parser: argparse.ArgumentParser, cls: type[BaseSettings]) -> None:
    prefix = cls.model_config.get("env_prefix", "")
    for name, f in cls.model_fields.items():
        env = f"{prefix}{name}".upper()
        default = f.default if f.default_factory is None else f.default_factory()
        help_text = f"{f.description + '; ' if f.description else ''}env {env}; default {default}"
        # a field may name a shorter flag too (state_dir: --state), as the README writes it
        short = (f.json_schema_extra or {}).get("flag") if isinstance(f.json_schema_extra, dict) else None
        flags = [f"--{short}"] if short else []
        parser.add_argument(*flags, f"--{name.replace('_', '-')}", dest=f"setting_{name}", default=None,
                            help=help_text, metavar=name.upper())


def build(cls: type[BaseSettings], args: argparse.Namespace) -> BaseSettings:
    given = {k[len("setting_"):]: v for k, v in vars(args).items() if k.startswith("setting_") and v is not None}
    try:
        return cls(**given)
    except ValidationError as exc:
        where, what = first_problem(exc)
        prefix = cls.model_config.get("env_prefix", "")
        raise SettingsError(f"bad setting {where} (flag --{where.replace('_', '-')} or env "
                            f"{prefix}{where.upper()}): {what}") from None
