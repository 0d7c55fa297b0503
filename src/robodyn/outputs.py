"""Files a command writes, all or nothing: staged in a hidden folder, renamed into place together.

Used by the command line and by library functions that write several files
(identification results), so that a failure halfway never leaves half a result.
"""
from __future__ import annotations

from pathlib import Path


class OutputError(Exception):
    """Writing failed: the message names the final path; nothing new remains."""


class StagedOutputs:
    """A command's output files, written first into a hidden folder inside their final
    folder and renamed into place only when every one of them was written.

        with staged_outputs(folder) as stage:
            stage.path("trajectory.csv").write_text(...)
            save_plots(result, stage.dir)            # writers that pick their own names
    On any failure the staged files are removed (and the folder, if this run created
    it), nothing new remains, and an OSError becomes an OutputError naming the final path.
    """

    def __init__(self, folder: Path):
        self.folder = Path(folder)
        self.dir: Path | None = None
        self.current: Path | None = None
        self.created: list[Path] = []

    def path(self, name: str) -> Path:
        """Where to write the file that will be `folder/name`."""
        if Path(name).name != name:
            raise ValueError(f"{name!r}: a file name, not a path")
        self.current = self.folder / name
        return self.dir / name

    def final(self, staged) -> Path:
        return self.folder / Path(staged).name

    def _open(self):
        import tempfile
        missing = []
        p = self.folder
        while not p.exists():
            missing.append(p)
            p = p.parent
        self.folder.mkdir(parents=True, exist_ok=True)
        self.created = missing                  # deepest first: removed in this order
        self.dir = Path(tempfile.mkdtemp(prefix=".robodyn-part-", dir=self.folder))

    def _commit(self) -> list[Path]:
        import os
        written = []
        for staged in sorted(self.dir.iterdir()):
            final = self.final(staged)
            self.current = final
            os.replace(staged, final)
            written.append(final)
        self.dir.rmdir()
        return written

    def _discard(self) -> None:
        import shutil
        if self.dir is not None:
            shutil.rmtree(self.dir, ignore_errors=True)
        for p in self.created:
            try:
                p.rmdir()                       # only if still empty
            except OSError:
                break


class staged_outputs:
    def __init__(self, folder):
        self.stage = StagedOutputs(folder)
        self.written: list[Path] = []

    def __enter__(self) -> StagedOutputs:
        try:
            self.stage._open()
        except OSError as exc:
            raise OutputError(f"cannot write into {self.stage.folder}: "
                              f"{exc.strerror or exc}") from None
        return self.stage

    def __exit__(self, kind, exc, tb):
        if exc is None:
            try:
                self.written = self.stage._commit()
                return False
            except OSError as err:
                exc = err
        self.stage._discard()
        if isinstance(exc, OSError):
            where = self.stage.current or self.stage.folder
            name = getattr(exc, "filename", None)
            if name and self.stage.dir is not None and Path(name).parent == self.stage.dir:
                where = self.stage.final(name)
            raise OutputError(f"cannot write {where}: {exc.strerror or exc}") from None
        return False


def write_files(folder, files: dict[str, str]) -> list[Path]:
    """Text files {name: text} into `folder`, all or nothing."""
    outputs = staged_outputs(folder)
    with outputs as stage:
        for name, text in files.items():
            stage.path(name).write_text(text, encoding="utf-8")
    return outputs.written
