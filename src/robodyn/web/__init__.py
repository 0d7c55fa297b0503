"""The web workbench (`robodyn serve`): a page and a JSON API over the `robodyn` command.

A front end like robodyn.cli (it runs the command's own functions in child processes),
so it sits above the CLI layer; nothing else imports it.
"""
from .app import create_app

__all__ = ["create_app"]
