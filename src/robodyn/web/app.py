"""The web workbench: one page and a JSON API that mirrors the `robodyn` command.

    POST /api/derive?method=..&numeric=1&set=m2=1.5     body: the robot file
    POST /api/eval?q=..&qd=..&qdd=..|tau=..&route=..    the JSON of `robodyn eval --json`
    POST /api/check?lang=tr&answers=..                  or a JSON body {"robot", "answers"}
    POST /api/report?lang=..&format=md|tex|html         the report text
    POST /api/picture?q=..                              PNG of the arm
    POST /api/simulate?controller=..&target=..          plots, the animation, the CSV
    POST /api/codegen?lang=c|python|octave|julia        a zip of the generated files
    GET  /api/models, /api/models/NAME                  the shipped models, one's file

Bad input is HTTP 400 {"error": the command's one-line message}. Every job runs in its own
process (forkserver) and is killed past the time limit (HTTP 503 with a clear message);
request bodies are limited in size; several requests are served at once.
"""
from __future__ import annotations

import asyncio
import base64
import io
import json
import multiprocessing
import zipfile
from pathlib import Path

from starlette.applications import Starlette
from starlette.requests import Request
from starlette.responses import FileResponse, JSONResponse, Response
from starlette.routing import Mount, Route
from starlette.staticfiles import StaticFiles

from . import options as opt
from .options import BadRequest

STATIC = Path(__file__).parent / "static"
TIME_LIMIT = 60.0            # seconds of one job
MAX_BODY = 1_000_000         # bytes of a request body
MAX_JOBS = 4                 # jobs at once (2 cores: more would only queue in the kernel)
METHODS = ("auto", "lagrange", "newton-euler", "recursive")
LANGS = ("en", "tr")
SECURITY_HEADERS = {
    # everything from this server, nothing from anywhere else
    "Content-Security-Policy": "default-src 'self'; img-src 'self' data: blob:; "
                               "style-src 'self' 'unsafe-inline'; frame-src 'self' about:; "
                               "object-src 'none'; base-uri 'none'",
    "X-Content-Type-Options": "nosniff",
    "Referrer-Policy": "no-referrer",
}

# the fork server imports these once; each job is a fork of it, ready at once
PRELOAD = ["robodyn.web.jobs", "robodyn.cli", "robodyn.cli.derive", "robodyn.cli.check",
           "robodyn.cli.evaluate", "robodyn.cli.simulate", "robodyn.derive.lagrange",
           "robodyn.check", "robodyn.report.render", "robodyn.numeric.symbolic",
           "robodyn.sim.animate", "robodyn.sim.plots", "matplotlib.figure",
           "matplotlib.backends.backend_agg", "mpl_toolkits.mplot3d"]
_context = multiprocessing.get_context("forkserver")
_context.set_forkserver_preload(PRELOAD)


class Runner:
    """Runs jobs in child processes, at most `max_jobs` at once, each within `time_limit`."""

    def __init__(self, time_limit: float = TIME_LIMIT, max_jobs: int = MAX_JOBS):
        self.time_limit = time_limit
        self.slots = asyncio.Semaphore(max_jobs)

    async def run(self, argv, robot_text, answers_text=None) -> dict:
        async with self.slots:
            return await asyncio.to_thread(self._run, argv, robot_text, answers_text)

    def _run(self, argv, robot_text, answers_text) -> dict:
        from .jobs import child
        receive, send = _context.Pipe(duplex=False)
        process = _context.Process(target=child, args=(send, argv, robot_text, answers_text),
                                   daemon=True)
        process.start()
        send.close()
        try:
            if receive.poll(self.time_limit):
                try:
                    return receive.recv()
                except EOFError:
                    return {"code": 3, "message": "the job ended without a result"}
            return {"code": "timeout",
                    "message": f"stopped after {self.time_limit:g} s: the work took longer than "
                               "the time limit (try method=recursive, fewer joints or a "
                               "shorter simulation)"}
        finally:
            if process.is_alive():
                process.kill()
            process.join(5)
            receive.close()


def create_app(time_limit: float = TIME_LIMIT, max_body: int = MAX_BODY,
               max_jobs: int = MAX_JOBS) -> Starlette:
    runner = Runner(time_limit, max_jobs)

    async def body_text(request: Request) -> str:
        declared = request.headers.get("content-length")
        if declared is not None and declared.isdigit() and int(declared) > max_body:
            raise _TooLarge()
        chunks, size = [], 0
        async for chunk in request.stream():
            size += len(chunk)
            if size > max_body:
                raise _TooLarge()
            chunks.append(chunk)
        try:
            return b"".join(chunks).decode("utf-8")
        except UnicodeDecodeError:
            raise BadRequest("the request body is not UTF-8 text") from None

    async def robot_and_answers(request: Request):
        text = await body_text(request)
        if request.headers.get("content-type", "").startswith("application/json"):
            try:
                data = json.loads(text)
            except json.JSONDecodeError as exc:
                raise BadRequest(f"the JSON body is not valid: {exc.msg}") from None
            if not isinstance(data, dict) or not isinstance(data.get("robot"), str):
                raise BadRequest('the JSON body needs "robot" (the robot file as text)')
            answers = data.get("answers")
            if answers is not None and not isinstance(answers, str):
                raise BadRequest('"answers" must be the answers file as text')
            return data["robot"], answers
        return text, request.query_params.get("answers")

    async def job(argv, robot, answers=None) -> dict:
        result = await runner.run(argv, robot, answers)
        if result["code"] == "timeout":
            raise _Failed(503, result["message"])
        if result["code"] not in (0, 1):
            raise _Failed(400 if result["code"] == 2 else 500, result["message"])
        return result

    def handler(fn):
        async def endpoint(request: Request):
            try:
                return await fn(request)
            except BadRequest as exc:
                return _error(400, str(exc))
            except _TooLarge:
                return _error(413, f"the request body is larger than {max_body} bytes")
            except _Failed as exc:
                return _error(exc.status, exc.message)
        return endpoint

    async def derive(request: Request):
        p = request.query_params
        robot, _ = await robot_and_answers(request)
        argv = ["derive", "{robot}", "--json", "--method", opt.choice(p, "method", METHODS, "auto")]
        if "lang" in p:
            argv += ["--lang", opt.choice(p, "lang", LANGS, "en")]
        if opt.flag(p, "numeric"):
            argv.append("--numeric")
        result = await job(argv + opt.sets(p), robot)
        return _json_text(result["stdout"])

    async def evaluate(request: Request):
        p = request.query_params
        robot, _ = await robot_and_answers(request)
        argv = ["eval", "{robot}", "--json",
                "--route", opt.choice(p, "route", ("auto", "symbolic", "rnea"), "auto")]
        for name in ("q", "qd", "qdd", "tau", "force"):
            values = opt.numbers(p, name)
            if values is not None:
                argv += [f"--{name}", *values]
        if "force_order" in p:
            argv += ["--force-order", opt.choice(p, "force_order", ("book", "conventional"), "book")]
        result = await job(argv + opt.sets(p), robot)
        return _json_text(result["stdout"])

    async def check(request: Request):
        p = request.query_params
        robot, answers = await robot_and_answers(request)
        if not answers:
            raise BadRequest("no answers: send them as answers=... or in a JSON body")
        argv = ["check", "{robot}", "{answers}", "--json",
                "--lang", opt.choice(p, "lang", LANGS, "en"),
                "--method", opt.choice(p, "method", ("auto", "lagrange", "newton-euler"), "auto")]
        if opt.flag(p, "shorthand"):
            argv.append("--shorthand")
        result = await job(argv, robot, answers)
        return _json_text(result["stdout"])

    async def report(request: Request):
        p = request.query_params
        robot, _ = await robot_and_answers(request)
        fmt = opt.choice(p, "format", ("md", "tex", "html"), "html")
        argv = ["report", "{robot}", "--lang", opt.choice(p, "lang", LANGS, "en"),
                "--format", fmt, "--method", opt.choice(p, "method", METHODS, "auto"),
                "-o", "{out}/report." + fmt]
        result = await job(argv, robot)
        data = base64.b64decode(result["files"]["report." + fmt])
        kind = {"md": "text/markdown", "tex": "application/x-tex", "html": "text/html"}[fmt]
        return Response(data, media_type=kind + "; charset=utf-8",
                        headers=_download(p, f"report.{fmt}"))

    async def picture(request: Request):
        p = request.query_params
        robot, _ = await robot_and_answers(request)
        q = opt.numbers(p, "q")
        if q is None:
            raise BadRequest("q: give the joint positions")
        result = await job(["animate", "{robot}", "--q", *q, "-o", "{out}/arm.png"], robot)
        return Response(base64.b64decode(result["files"]["arm.png"]), media_type="image/png")

    async def simulate(request: Request):
        p = request.query_params
        robot, _ = await robot_and_answers(request)
        from ..sim.control import CONTROLLERS
        from ..sim.trajectory import KINDS
        argv = ["simulate", "{robot}", "-o", "{out}",
                "--duration", opt.number(p, "duration", 2.0, 0.01, 30.0),
                "--controller", opt.choice(p, "controller", tuple(CONTROLLERS), "none")]
        if p.get("trajectory"):
            argv += ["--trajectory", opt.choice(p, "trajectory", tuple(KINDS), "quintic")]
        for name in ("q0", "qd0", "target", "torque"):
            values = opt.numbers(p, name)
            if values is not None:
                argv += [f"--{name}", *values]
        if opt.flag(p, "animate"):
            argv += ["--animate", "--frames", str(int(float(opt.number(p, "frames", 30, 2, 60))))]
        result = await job(argv + opt.sets(p), robot)
        files = result["files"]
        kinds = {".png": "image/png", ".gif": "image/gif", ".csv": "text/csv"}
        return JSONResponse({
            "summary": result["stdout"].strip(),
            "files": {name: f"data:{kinds.get(Path(name).suffix, 'application/octet-stream')};"
                            f"base64,{data}" for name, data in files.items()},
        }, headers=SECURITY_HEADERS)

    async def codegen(request: Request):
        p = request.query_params
        robot, _ = await robot_and_answers(request)
        lang = opt.choice(p, "lang", ("c", "python", "octave", "julia"), "c")
        result = await job(["codegen", "{robot}", "--lang", lang, "-o", "{out}"], robot)
        buffer = io.BytesIO()
        with zipfile.ZipFile(buffer, "w", zipfile.ZIP_DEFLATED) as z:
            for name, data in result["files"].items():
                z.writestr(name, base64.b64decode(data))
        return Response(buffer.getvalue(), media_type="application/zip",
                        headers={**SECURITY_HEADERS,
                                 "Content-Disposition": f'attachment; filename="robodyn-{lang}.zip"'})

    async def models(request: Request):
        from ..robot.library import HERE, names
        from ..robot.parse import load_file
        out = []
        for name in names():
            robot = load_file(HERE / f"{name}.yaml")
            out.append({"name": name, "title": robot.name, "names": dict(robot.names),
                        "joints": robot.n})
        return JSONResponse(out, headers=SECURITY_HEADERS)

    async def model_file(request: Request):
        from ..robot.library import HERE, names
        name = request.path_params["name"]
        if name not in names():
            return _error(404, f"{name}: no such shipped model (shipped: {', '.join(names())})")
        return Response((HERE / f"{name}.yaml").read_text(encoding="utf-8"),
                        media_type="text/plain; charset=utf-8", headers=SECURITY_HEADERS)

    async def index(request: Request):
        return FileResponse(STATIC / "index.html", headers=SECURITY_HEADERS)

    routes = [
        Route("/", index),
        Route("/api/models", models),
        Route("/api/models/{name}", model_file),
        *[Route(f"/api/{name}", handler(fn), methods=["POST"]) for name, fn in (
            ("derive", derive), ("eval", evaluate), ("check", check), ("report", report),
            ("picture", picture), ("simulate", simulate), ("codegen", codegen))],
        Mount("/static", StaticFiles(directory=STATIC), name="static"),
    ]
    return Starlette(routes=routes)


class _TooLarge(Exception):
    pass


class _Failed(Exception):
    def __init__(self, status: int, message: str):
        self.status, self.message = status, message


def _error(status: int, message: str) -> JSONResponse:
    return JSONResponse({"error": message}, status_code=status, headers=SECURITY_HEADERS)


def _json_text(text: str) -> Response:
    """The command's JSON as it printed it (the same bytes as `robodyn ... --json`)."""
    return Response(text, media_type="application/json", headers=SECURITY_HEADERS)


def _download(params, filename: str) -> dict:
    headers = dict(SECURITY_HEADERS)
    if opt.flag(params, "download"):
        headers["Content-Disposition"] = f'attachment; filename="{filename}"'
    return headers
