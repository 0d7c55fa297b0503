"""The work of one web request, done in a child process: the `robodyn` command itself.

Each job writes the posted robot file (and answers) into a fresh temporary folder, runs
`robodyn.cli.main` on an argument list the web layer has already checked, and returns the
exit status, what the command printed and the files it wrote. So the API answers exactly
what the command line answers, and a job that runs too long is stopped by killing its
process (app.py).
"""
from __future__ import annotations

import base64
import contextlib
import io
import tempfile
from pathlib import Path

ROBOT_FILE = "robot.yaml"
ANSWERS_FILE = "answers.yaml"
OUT_DIR = "out"
MAX_OUTPUT = 64_000_000          # bytes of files one job may return


def run(argv: list[str], robot_text: str, answers_text: str | None = None) -> dict:
    """`robodyn ARGV` with {robot}, {answers}, {out} replaced by paths in a temp folder."""
    from ..cli import main
    with tempfile.TemporaryDirectory(prefix="robodyn-web-") as tmp:
        folder = Path(tmp)
        (folder / ROBOT_FILE).write_text(robot_text, encoding="utf-8")
        if answers_text is not None:
            (folder / ANSWERS_FILE).write_text(answers_text, encoding="utf-8")
        out = folder / OUT_DIR
        out.mkdir()
        paths = {"{robot}": str(folder / ROBOT_FILE), "{answers}": str(folder / ANSWERS_FILE),
                 "{out}": str(out)}
        args = [_fill(a, paths) for a in argv]
        stdout, stderr = io.StringIO(), io.StringIO()
        with contextlib.redirect_stdout(stdout), contextlib.redirect_stderr(stderr):
            try:
                code = main(args)
            except SystemExit as exc:          # argparse's own errors
                code = exc.code if isinstance(exc.code, int) else 2
        files, size = {}, 0
        for path in sorted(out.rglob("*")):
            if path.is_file():
                data = path.read_bytes()
                size += len(data)
                if size > MAX_OUTPUT:
                    return {"code": 2, "stdout": "", "files": {},
                            "message": "the result is too large to send"}
                files[str(path.relative_to(out))] = base64.b64encode(data).decode("ascii")
        # messages name the posted file as robot.yaml, not by its temporary path
        message = stderr.getvalue().replace(str(folder) + "/", "")
        return {"code": code, "stdout": stdout.getvalue(), "files": files,
                "message": _one_line(message)}


def _fill(arg: str, paths: dict) -> str:
    for key, value in paths.items():
        arg = arg.replace(key, value)
    return arg


def _one_line(text: str) -> str:
    """The command's error line without its 'robodyn: error: ' prefix (argparse: its last line)."""
    lines = [line for line in text.splitlines() if line.strip()]
    errors = [line for line in lines if "error:" in line]
    line = (errors or lines or [""])[-1]
    for prefix in ("robodyn: error: ",):
        if line.startswith(prefix):
            return line[len(prefix):]
    return line.split("error: ", 1)[-1] if "error: " in line else line


def child(conn, argv, robot_text, answers_text) -> None:
    """Process entry: run the job and send its result back through the pipe."""
    try:
        result = run(argv, robot_text, answers_text)
    except Exception as exc:                    # a bug, not bad input: say so plainly
        result = {"code": 3, "stdout": "", "files": {},
                  "message": f"internal error: {type(exc).__name__}: {exc}"}
    conn.send(result)
    conn.close()
