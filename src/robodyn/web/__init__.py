"""The web workbench (`robodyn serve`): a page and a JSON API over the `robodyn` command.

A front end like robodyn.cli (it runs the command's own functions in child processes),
so it sits above the CLI layer; nothing else imports it. Starlette and uvicorn are the
`web` extra: they are imported only when the server starts, so the command line works
without them.
"""


def create_app(*args, **kwargs):
    """The Starlette application (see app.create_app)."""
    from .app import create_app as make
    return make(*args, **kwargs)


__all__ = ["create_app"]
