"""`robodyn serve`: the local web workbench (Starlette + uvicorn), loopback by default.

The web front end sits above the command line (each request runs the command itself,
jobs.py); so its command is registered from here, by name in cli.COMMAND_MODULES.
"""
from __future__ import annotations

import sys

from ..cli.common import UserError


def register(sub) -> None:
    s = sub.add_parser("serve", help="the web workbench: derive, evaluate, simulate, check",
                       description="Serve the workbench page and its JSON API (offline: every "
                                   "file comes from this package).")
    s.add_argument("--host", default="127.0.0.1",
                   help="address to listen on (default 127.0.0.1: this computer only)")
    s.add_argument("--port", type=int, default=8000,
                   help="TCP port to listen on, 0 to 65535 (default 8000)")
    s.add_argument("--time-limit", type=float, default=60.0, metavar="S",
                   help="stop a derivation or simulation after S seconds (default 60)")
    s.add_argument("--max-body", type=int, default=1_000_000, metavar="BYTES",
                   help="largest request body (default 1000000)")
    s.add_argument("--jobs", type=int, default=4, help="jobs run at once (default 4)")
    s.set_defaults(run=cmd_serve)


def cmd_serve(args) -> int:
    import uvicorn
    from .app import create_app
    if not 0 <= args.port <= 65535:
        raise UserError(f"--port {args.port}: expected 0..65535")
    if not args.time_limit > 0 or args.max_body < 1 or args.jobs < 1:
        raise UserError("--time-limit, --max-body and --jobs must be positive")
    if args.host not in ("127.0.0.1", "localhost", "::1"):
        print(f"robodyn: note: serving on {args.host}: other computers can reach the "
              "workbench", file=sys.stderr)
    app = create_app(args.time_limit, args.max_body, args.jobs)
    from multiprocessing import forkserver
    forkserver.ensure_running()             # the job server imports robodyn now, not on a request
    shown = f"[{args.host}]" if ":" in args.host else args.host
    print(f"robodyn workbench: http://{shown}:{args.port}/  (Ctrl-C stops it)", file=sys.stderr)
    uvicorn.run(app, host=args.host, port=args.port, log_level="warning")
    return 0
