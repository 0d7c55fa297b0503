"""Compile the generated C with the system compiler, cache it, load it: `compile_model`.

    >>> num = robodyn.codegen.compile_model(robodyn.load("puma560"))
    >>> num.inverse_dynamics(q, qd, qdd)          # one state (n,) or a batch (..., n)

The shared library is built once per model and compiler and kept under the
user's cache directory ($ROBODYN_CACHE, else $XDG_CACHE_HOME/robodyn, else
~/.cache/robodyn), in a folder named by a hash of everything that goes into it:
the model's numbers, the generator's own source, the compiler, its flags, the
CPU (for -march=native) and the Python ABI. A second `compile_model` of the
same model loads it without tracing or compiling anything.

The library is loaded with ctypes. When CPython's headers are available it
also carries a small extension-module entry point (the buffer protocol, no
NumPy headers): one-state calls then cost well under a microsecond on top of
the arithmetic instead of ctypes' few microseconds; without it every call
goes through ctypes. Batches are one call whatever the path: the loop over
states runs in C, on `threads` OpenMP threads for large batches.

Every library also carries integrator.c, the simulator's loops (adaptive
Runge-Kutta for `robodyn.simulate`, fixed-step batches for `robodyn.rollout`):
it calls the model through function pointers (`CompiledDynamics.c_function`), so
its source is the same for every model and a part of the hash.

Without a working C compiler `compile_model` warns and returns the NumPy
`RecursiveNumeric` evaluator, which has the same methods.
"""
from __future__ import annotations

import ctypes
import hashlib
import importlib.machinery
import importlib.util
import json
import os
import platform
import shutil
import subprocess
import sys
import sysconfig
import tempfile
import warnings
from pathlib import Path

import numpy as np

from ..numeric.base import NumericDynamics, NumericError
from ..registry import provides
from .codemodel import EXTRA_FUNCTIONS, FUNCTIONS, _is_model, as_chain, generate
from .printers import c_source

PREFIX = "robodyn_"
DEFAULT_FLAGS = ("-O3", "-march=native", "-fno-math-errno", "-fPIC", "-shared")
_HERE = Path(__file__).resolve().parent
_ALGORITHMS = _HERE.parent / "algorithms"
# every source file whose change can change the generated code (the cache key hashes them)
_GENERATOR_FILES = tuple(sorted(_ALGORITHMS.glob("*.py"))) + tuple(
    _HERE / name for name in ("algorithms.py", "codemodel.py", "printers.py", "compile.py",
                              "integrator.c"))
INTEGRATOR_SOURCE = _HERE / "integrator.c"   # the simulator's loops, one more unit of the library


class CompileError(RuntimeError):
    """The C compiler failed on generated code (a bug: please report it with the message)."""


def cache_root() -> Path:
    env = os.environ.get("ROBODYN_CACHE")
    if env:
        return Path(env)
    xdg = os.environ.get("XDG_CACHE_HOME")
    base = Path(xdg) if xdg else Path.home() / ".cache"
    return base / "robodyn"


def find_compiler(compiler: str | None = None) -> str | None:
    """The C compiler to use: the argument, $CC, or cc / gcc / clang on PATH."""
    for cand in ([compiler] if compiler else [os.environ.get("CC"), "cc", "gcc", "clang"]):
        if not cand:
            continue
        path = shutil.which(cand)
        if path:
            return path
    return None


_COMPILER_IDS: dict[str, str] = {}


def _compiler_id(cc: str) -> str:
    if cc not in _COMPILER_IDS:
        try:
            out = subprocess.run([cc, "--version"], capture_output=True, text=True, timeout=30)
            _COMPILER_IDS[cc] = (out.stdout or out.stderr).splitlines()[0] if out.returncode == 0 else cc
        except (OSError, subprocess.SubprocessError, IndexError):
            _COMPILER_IDS[cc] = cc
    return _COMPILER_IDS[cc]


def _cpu_id() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith(("model name", "flags")):
                return line
    except OSError:
        pass
    return platform.processor() or platform.machine()


def _python_include() -> Path | None:
    inc = sysconfig.get_paths().get("include")
    if inc and (Path(inc) / "Python.h").exists():
        return Path(inc)
    return None


def _generator_hash() -> str:
    h = hashlib.sha256()
    for path in _GENERATOR_FILES:
        h.update(path.read_bytes())
    return h.hexdigest()


def _chain_bytes(chain) -> bytes:
    parts = [chain.revolute, chain.XR, chain.Xp, chain.mass, chain.h, chain.I, chain.armature,
             chain.viscous, chain.coulomb, chain.gravity]
    return b"".join(np.ascontiguousarray(p, dtype=np.float64).tobytes() for p in parts)


# -- the Python entry point compiled into the same library -------------------------------
def _numpy_include() -> Path | None:
    try:
        inc = Path(np.get_include())
    except (AttributeError, OSError):
        return None
    return inc if (inc / "numpy" / "arrayobject.h").exists() else None


def python_shim(cm, prefix: str, module: str) -> str:
    """C source of an extension module `module` calling the generated batch functions.

    Each function f(in_1, ..., in_k, threads[, out]) takes exact float64
    ndarrays, C-contiguous and of one shape (..., n), and returns a new array of
    results (..., n) or (..., n, n), or fills `out` (that shape, writable) and
    returns it; for any other arguments it returns None and the caller takes
    the general path (broadcasting, conversion). The loop over the
    states is the library's batch function.
    """
    n = cm.n
    out = ["/* Python entry points (CPython + NumPy C API) for the generated functions. */",
           "#define PY_SSIZE_T_CLEAN", "#include <Python.h>",
           "#define NPY_NO_DEPRECATED_API NPY_1_7_API_VERSION",
           "#include <numpy/arrayobject.h>", "#include <string.h>", ""]
    for f in cm.functions.values():
        args = ", ".join(f"const double *{a}" for a in f.args)
        out.append(f"void {prefix}{f.name}_batch(long count, {args}, double *{f.output}, int threads);")
    out += ["",
            "static PyArrayObject *rd_arg(PyObject *o, int nd, const npy_intp *dims)",
            "{",
            "    PyArrayObject *a;",
            "    int i;",
            "    if (!PyArray_CheckExact(o)) return NULL;",
            "    a = (PyArrayObject *)o;",
            "    if (PyArray_TYPE(a) != NPY_DOUBLE || !PyArray_IS_C_CONTIGUOUS(a)",
            "        || !PyArray_ISALIGNED(a) || !PyArray_ISNOTSWAPPED(a)) return NULL;",
            "    if (dims == NULL)",
            f"        return (PyArray_NDIM(a) >= 1 && PyArray_DIM(a, PyArray_NDIM(a) - 1) == {n}) ? a : NULL;",
            "    if (PyArray_NDIM(a) != nd) return NULL;",
            "    for (i = 0; i < nd; ++i)",
            "        if (PyArray_DIM(a, i) != dims[i]) return NULL;",
            "    return a;",
            "}", ""]
    names = []
    for f in cm.functions.values():
        k = len(f.args)
        names.append(f.name)
        matrix = f.cols is not None
        ins = ", ".join(f"(const double *)PyArray_DATA(a[{i}])" for i in range(k))
        call = f"{prefix}{f.name}_batch((long)count, {ins}, (double *)PyArray_DATA(out), (int)threads);"
        out += [f"static PyObject *py_{f.name}(PyObject *self, PyObject *const *args, Py_ssize_t nargs)",
                "{",
                f"    PyArrayObject *a[{k}], *out;",
                "    npy_intp dims[NPY_MAXDIMS + 1], count;",
                "    int nd, i;",
                "    long threads;",
                "    (void)self; (void)i;",
                f"    if (nargs != {k + 1} && nargs != {k + 2}) {{",
                f'        PyErr_SetString(PyExc_TypeError, "{f.name}: expected {k + 1} or {k + 2} arguments");',
                "        return NULL;",
                "    }",
                f"    threads = PyLong_AsLong(args[{k}]);",
                "    if (threads == -1 && PyErr_Occurred()) return NULL;",
                "    a[0] = rd_arg(args[0], 0, NULL);",
                "    if (a[0] == NULL) Py_RETURN_NONE;",
                "    nd = PyArray_NDIM(a[0]);",
                f"    for (i = 1; i < {k}; ++i)",
                "        if ((a[i] = rd_arg(args[i], nd, PyArray_DIMS(a[0]))) == NULL) Py_RETURN_NONE;",
                "    if (nd > NPY_MAXDIMS - 1) Py_RETURN_NONE;",
                f"    count = PyArray_SIZE(a[0]) / {n};",
                "    memcpy(dims, PyArray_DIMS(a[0]), (size_t)nd * sizeof(npy_intp));",
                (f"    dims[nd - 1] = {f.rows}; dims[nd] = {f.cols};" if matrix
                 else f"    dims[nd - 1] = {f.rows};"),
                f"    if (nargs == {k + 2}) {{   /* into the caller's array: exact shape, writable */",
                f"        out = rd_arg(args[{k + 1}], nd{' + 1' if matrix else ''}, dims);",
                "        if (out == NULL || !PyArray_ISWRITEABLE(out)) Py_RETURN_NONE;",
                "        Py_INCREF(out);",
                "    } else {",
                f"        out = (PyArrayObject *)PyArray_SimpleNew(nd{' + 1' if matrix else ''}, dims, NPY_DOUBLE);",
                "        if (out == NULL) return NULL;",
                "    }",
                "    if (count > 0 && count < 64)",
                f"        {call}",
                "    else if (count > 0) {",
                "        Py_BEGIN_ALLOW_THREADS",
                f"        {call}",
                "        Py_END_ALLOW_THREADS",
                "    }",
                "    return (PyObject *)out;",
                "}", ""]
    out.append("static PyMethodDef rd_methods[] = {")
    for name in names:
        out.append(f'    {{"{name}", (PyCFunction)(void (*)(void))py_{name}, METH_FASTCALL, NULL}},')
    out += ["    {NULL, NULL, 0, NULL}", "};", "",
            f'static struct PyModuleDef rd_module = {{PyModuleDef_HEAD_INIT, "{module}", NULL, -1, rd_methods}};',
            "",
            f"PyMODINIT_FUNC PyInit_{module}(void)",
            "{",
            "    import_array();",
            "    return PyModule_Create(&rd_module);",
            "}", ""]
    return "\n".join(out)


# -- building ---------------------------------------------------------------------------
def _groups(cm, jobs: int) -> list[list[str]]:
    """Functions split into `jobs` translation units of about equal size (largest first)."""
    sizes = sorted(((len(f.nodes) + 20, f.name) for f in cm.functions.values()), reverse=True)
    groups: list[tuple[int, list[str]]] = [(0, []) for _ in range(max(1, min(jobs, len(sizes))))]
    for size, name in sizes:
        groups.sort(key=lambda g: g[0])
        total, names = groups[0]
        groups[0] = (total + size, names + [name])
    return [names for _, names in groups if names]


def build_library(cm, directory: Path, module: str, cc: str, flags, openmp: bool,
                  python: bool, jobs: int | None = None) -> Path:
    """Write the C sources into `directory` and build the shared library there (atomically).

    The functions are split over `jobs` translation units compiled in parallel.
    """
    directory.mkdir(parents=True, exist_ok=True)
    jobs = jobs or _default_threads()
    suffix = sysconfig.get_config_var("EXT_SUFFIX") or ".so"
    lib = directory / f"{module}{suffix}"
    work = Path(tempfile.mkdtemp(dir=directory, prefix="build-"))
    try:
        units = []
        for k, names in enumerate(_groups(cm, jobs)):
            path = work / f"part{k}.c"
            path.write_text(c_source(cm, PREFIX, functions=names))
            units.append((path, []))
        path = work / "integrator.c"          # the same for every model: see integrator.c
        shutil.copy(INTEGRATOR_SOURCE, path)
        units.append((path, []))
        if python:
            path = work / "python.c"
            path.write_text(python_shim(cm, PREFIX, module))
            units.append((path, [f"-I{_python_include()}", f"-I{_numpy_include()}"]))
        common = [f for f in flags if f != "-shared"] + ["-DROBODYN_BATCH_ONLY"]
        if openmp:
            common.append("-fopenmp")
        procs = []
        for path, extra in units:
            cmd = [cc, *common, *extra, "-c", str(path), "-o", str(path.with_suffix(".o"))]
            procs.append((cmd, subprocess.Popen(cmd, stdout=subprocess.PIPE,
                                                stderr=subprocess.PIPE, text=True)))
        errors = []
        for cmd, proc in procs:
            _, err = proc.communicate(timeout=900)
            if proc.returncode != 0:
                errors.append(f"{' '.join(cmd)}\n{err.strip()}")
        if errors:
            raise CompileError("\n".join(errors))
        tmp = work / f"lib{suffix}"
        cmd = [cc, *[f for f in flags if f.startswith(("-f", "-m", "-O", "-shared"))],
               *(["-fopenmp"] if openmp else []), *[str(p.with_suffix(".o")) for p, _ in units],
               "-o", str(tmp), "-lm"]
        res = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
        if res.returncode != 0:
            raise CompileError(f"{' '.join(cmd)}\n{res.stderr.strip()}")
        (directory / "source").mkdir(exist_ok=True)
        for path, _ in units:
            shutil.copy(path, directory / "source" / path.name)
        os.replace(tmp, lib)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    return lib


def _supports(cc: str, flag: str) -> bool:
    key = f"{cc} {flag}"
    if key not in _COMPILER_IDS:
        with tempfile.TemporaryDirectory() as d:
            c = Path(d) / "t.c"
            c.write_text("int main(void) { return 0; }\n")
            try:
                r = subprocess.run([cc, flag, str(c), "-o", str(Path(d) / "t")],
                                   capture_output=True, timeout=60)
                _COMPILER_IDS[key] = "yes" if r.returncode == 0 else "no"
            except (OSError, subprocess.SubprocessError):
                _COMPILER_IDS[key] = "no"
    return _COMPILER_IDS[key] == "yes"


@provides("robot.compile")
@provides("model.compile")
def compile_model(source, values=None, *, threads: int | None = None, cache_dir=None,
                  compiler: str | None = None, flags=None, openmp: bool = True,
                  python_entry: bool = True, search: bool = True, route: str = "auto",
                  functions=None):
    """A `CompiledDynamics` of a numeric robot, a DynamicModel or a numeric chain.

    source       Robot (numeric, or with `values` for its parameters), DynamicModel,
                 numeric chain, or a robot file / shipped model name
    values       parameter values overriding the robot file's
    route        for a Robot: "recursive" traces Newton-Euler / CRBA / LDLᵀ only;
                 "symbolic" also derives the closed form (Newton-Euler, numbers
                 substituted) and keeps per function the cheaper; "auto" (default) is
                 symbolic up to 3 joints. A DynamicModel's own closed form is always tried.
    threads      OpenMP threads for batches (default: the CPUs this process may use)
    cache_dir    where libraries are kept (default: `cache_root()`)
    compiler     C compiler (default $CC, cc, gcc, clang); flags replace DEFAULT_FLAGS
    openmp       compile with -fopenmp when the compiler supports it
    python_entry also build the fast one-call entry point when Python.h is available
    functions    names to generate (default: codemodel.FUNCTIONS; the derivatives and the
                 regressor, EXTRA_FUNCTIONS, are built on their first call)

    Without a usable compiler this warns and returns `RecursiveNumeric(robot, values)`.
    """
    if isinstance(source, (str, os.PathLike)):
        import robodyn
        source = robodyn.load(source)
    if route not in ("auto", "recursive", "symbolic"):
        raise ValueError(f"route {route!r}: use auto, recursive or symbolic")
    chain = as_chain(source, values)
    robot = getattr(source, "robot", source)
    if functions is None:
        def extra():
            """The derivatives and the regressor, compiled on first use (a library of their own)."""
            return compile_model(chain, threads=threads, cache_dir=cache_dir, compiler=compiler,
                                 flags=flags, openmp=openmp, python_entry=python_entry,
                                 search=False, functions=tuple(EXTRA_FUNCTIONS))
    else:
        extra = None
    closed = _is_model(source) or (hasattr(source, "joints") and (
        route == "symbolic" or (route == "auto" and source.n <= 3)))
    cc = find_compiler(compiler)
    if cc is None:
        return _fallback(robot, values, chain, "no C compiler found (set CC or install gcc)")
    flags = tuple(DEFAULT_FLAGS if flags is None else flags)
    openmp = openmp and _supports(cc, "-fopenmp")
    python = python_entry and _python_include() is not None and _numpy_include() is not None
    key = hashlib.sha256()
    for part in ("robodyn-codegen-1", _generator_hash(), _compiler_id(cc), " ".join(flags),
                 str(openmp), str(python), _cpu_id(), sys.implementation.cache_tag,
                 sysconfig.get_config_var("EXT_SUFFIX") or "", np.__version__, str(search),
                 "closed form too" if closed else "recursive", ",".join(functions or ())):
        key.update(part.encode() + b"\0")
    key.update(_chain_bytes(chain))
    digest = key.hexdigest()[:24]
    module = f"_robodyn_{digest}"
    directory = Path(cache_dir) if cache_dir is not None else cache_root()
    directory = directory / "codegen" / digest
    meta_path = directory / "model.json"
    lib = directory / f"{module}{sysconfig.get_config_var('EXT_SUFFIX') or '.so'}"
    meta = None
    if lib.exists() and meta_path.exists():
        try:
            meta = json.loads(meta_path.read_text())
            return CompiledDynamics(lib, meta, module, threads=threads, robot=robot, chain=chain,
                                    extra=extra, values=values)
        except (OSError, ValueError, KeyError, AttributeError):
            meta = None                  # unreadable or damaged: build it again
    if meta is None:
        if _is_model(source):
            target = source
        elif closed:
            target = robot.subs(values).derive(method="newton-euler")
        else:
            target = chain
        cm = generate(target, values=None if target is chain else values, search=search,
                      functions=functions)
        try:
            lib = build_library(cm, directory, module, cc, flags, openmp, python)
        except (CompileError, OSError, subprocess.SubprocessError) as exc:
            return _fallback(robot, values, chain, f"compiling the generated C failed: {exc}")
        meta = {"name": cm.name, "n": cm.n,
                "functions": {f.name: {"kind": f.kind, "rows": f.rows, "cols": f.cols,
                                       "args": list(f.args), "ops": f.ops,
                                       "route": f.route} for f in cm.functions.values()},
                "unavailable": cm.unavailable, "python": python, "openmp": openmp,
                "compiler": _compiler_id(cc), "flags": list(flags)}
        tmp = meta_path.with_suffix(".json.part")
        tmp.write_text(json.dumps(meta, indent=1))
        os.replace(tmp, meta_path)
    return CompiledDynamics(lib, meta, module, threads=threads, robot=robot, chain=chain,
                            extra=extra, values=values)


def _fallback(robot, values, chain, why: str):
    from ..numeric.recursive import RecursiveNumeric
    warnings.warn(f"robodyn: {why}; using the NumPy evaluator (RecursiveNumeric) instead",
                  RuntimeWarning, stacklevel=3)
    if hasattr(robot, "joints"):
        return RecursiveNumeric(robot, values)
    num = RecursiveNumeric.__new__(RecursiveNumeric)
    num.robot, num.chain, num.n = None, chain, chain.n
    return num


def _default_threads() -> int:
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except (AttributeError, OSError):
        return max(1, os.cpu_count() or 1)


# -- the evaluator -------------------------------------------------------------------------
class CompiledDynamics(NumericDynamics):
    """The generated C code, loaded: the methods of `NumericDynamics` for one state or a batch.

    Arrays have the joint axis last, (n,) or (..., n), broadcast against each
    other like NumPy's; results are new float64 arrays, or written into `out=`
    (a C-contiguous float64 array of the result's shape). `ops` gives the
    operation counts per function, `library` the shared library's path.
    """
    route = "compiled"

    def __init__(self, library, meta: dict, module: str, threads=None, robot=None, chain=None,
                 extra=None, values=None):
        self.library = Path(library)
        self.values = dict(values) if values else None     # the overrides it was built with
        self.meta = meta
        self.n = int(meta["n"])
        self.name = meta["name"]
        self.robot = robot
        self.chain = chain
        self.threads = _default_threads() if threads is None else max(1, int(threads))
        self.ops = {k: v["ops"] for k, v in meta["functions"].items()}
        self.unavailable = dict(meta.get("unavailable", {}))
        self._extra_builder, self._extra, self._extra_fast = extra, None, {}
        self._lib = ctypes.CDLL(str(self.library))
        self._c = {}
        for name, info in meta["functions"].items():
            fn = getattr(self._lib, f"{PREFIX}{name}_batch")
            fn.argtypes = ([ctypes.c_long] + [ctypes.c_void_p] * (len(info["args"]) + 1)
                           + [ctypes.c_int])
            fn.restype = None
            self._c[name] = fn
        self._py = {}
        if meta.get("python"):
            try:
                spec = importlib.util.spec_from_file_location(
                    module, self.library,
                    loader=importlib.machinery.ExtensionFileLoader(module, str(self.library)))
                mod = importlib.util.module_from_spec(spec)
                spec.loader.exec_module(mod)
                self._py = {name: getattr(mod, name) for name in meta["functions"]}
            except (ImportError, OSError, AttributeError):
                self._py = {}
        fast = self._py.get
        self._fid, self._fD, self._fN = fast("inverse_dynamics"), fast("mass_matrix"), fast("coriolis_matrix")
        self._fC, self._fG, self._fb = fast("coriolis"), fast("gravity"), fast("friction")
        self._fF = fast("forward_dynamics")

    # -- the general path: validate, broadcast, one C call ------------------------------------
    def _call(self, name, *arrays, out=None):
        if name not in self._c:
            why = self.unavailable.get(name, "not generated")
            raise NumericError(f"{self.name}: {name} is not available: {why}")
        arrays = self._states(*arrays)
        ins = [np.ascontiguousarray(a, dtype=np.float64) for a in arrays]
        batch = ins[0].shape[:-1]
        info = self.meta["functions"][name]
        shape = batch + ((info["rows"],) if info["cols"] is None else (info["rows"], info["cols"]))
        if out is not None:
            if (not isinstance(out, np.ndarray) or out.shape != shape or out.dtype != np.float64
                    or not out.flags.c_contiguous or not out.flags.writeable):
                raise NumericError(f"out: expected a writable C-contiguous float64 array of shape "
                                   f"{shape}, got {getattr(out, 'shape', type(out).__name__)}")
        py = self._py.get(name)
        if py is not None:
            res = py(*ins, self.threads) if out is None else py(*ins, self.threads, out)
            if res is not None:
                return res
        if out is None:
            out = np.empty(shape)
        count = int(np.prod(batch, dtype=np.int64)) if batch else 1
        if count:
            self._c[name](count, *[a.ctypes.data for a in ins], out.ctypes.data, self.threads)
        return out

    # -- the methods: exact float64 arrays of one shape go straight to C ----------------------
    # `out` (optional): a float64 array of the result's shape to write into (no allocation)
    def inverse_dynamics(self, q, qd=None, qdd=None, *, out=None):
        f = self._fid
        if f is not None and out is None and qd is not None and qdd is not None:
            res = f(q, qd, qdd, self.threads)
            if res is not None:
                return res
        return self._call("inverse_dynamics", q, qd, qdd, out=out)

    def mass_matrix(self, q, *, out=None):
        f = self._fD
        if f is not None and out is None:
            res = f(q, self.threads)
            if res is not None:
                return res
        return self._call("mass_matrix", q, out=out)

    def coriolis_matrix(self, q, qd, *, out=None):
        f = self._fN
        if f is not None and out is None:
            res = f(q, qd, self.threads)
            if res is not None:
                return res
        return self._call("coriolis_matrix", q, qd, out=out)

    def coriolis(self, q, qd, *, out=None):
        f = self._fC
        if f is not None and out is None:
            res = f(q, qd, self.threads)
            if res is not None:
                return res
        return self._call("coriolis", q, qd, out=out)

    def gravity(self, q, *, out=None):
        f = self._fG
        if f is not None and out is None:
            res = f(q, self.threads)
            if res is not None:
                return res
        return self._call("gravity", q, out=out)

    def friction(self, qd, *, out=None):
        f = self._fb
        if f is not None and out is None:
            res = f(qd, self.threads)
            if res is not None:
                return res
        return self._call("friction", qd, out=out)

    def forward_dynamics(self, q, qd, tau, *, out=None):
        f = self._fF
        if f is not None and out is None:
            res = f(q, qd, tau, self.threads)
            if res is not None:
                return res
        return self._call("forward_dynamics", q, qd, tau, out=out)

    def c_function(self, name: str, batch: bool = False) -> int | None:
        """Address of the C function robodyn_<name> (or its _batch form), None if not generated.

        For the simulator's C loops (integrator.c), which call the model through pointers.
        """
        if name not in self._c:
            return None
        fn = getattr(self._lib, f"{PREFIX}{name}{'_batch' if batch else ''}")
        return ctypes.cast(fn, ctypes.c_void_p).value

    @property
    def c_library(self):
        """The loaded library (ctypes.CDLL): the model's functions and integrator.c's."""
        return self._lib

    # -- derivatives and the regressor: a second library, compiled on the first call ------------
    def _extras(self, name):
        if name in self._c:
            return self
        if self._extra is None and self._extra_builder is not None:
            self._extra = self._extra_builder()
        if self._extra is None or name not in getattr(self._extra, "_c", {}):
            why = getattr(self._extra, "unavailable", {}).get(name, "not generated")
            raise NumericError(f"{self.name}: {name} is not available: {why}")
        return self._extra

    def _extra_call(self, name, *arrays):
        py = self._extra_fast.get(name)
        if py is None:
            lib = self._extras(name)
            py = self._extra_fast[name] = lib._py.get(name) or False
        if py and arrays[-1] is not None:
            res = py(*arrays, self.threads)         # float64 arrays of one shape: straight to C
            if res is not None:
                return res
        return self._extras(name)._call(name, *arrays)

    def inverse_dynamics_derivatives(self, q, qd, qdd):
        """(∂τ/∂q, ∂τ/∂q̇), each (..., n, n) with [..., i, k] = ∂τ_i/∂x_k (friction included)."""
        out = self._extra_call("inverse_dynamics_derivatives", q, qd, qdd)
        n = self.n
        return out[..., :n, :], out[..., n:, :]

    def forward_dynamics_derivatives(self, q, qd, tau):
        """(∂q̈/∂q, ∂q̈/∂q̇, D⁻¹), each (..., n, n)."""
        out = self._extra_call("forward_dynamics_derivatives", q, qd, tau)
        n = self.n
        return out[..., :n, :], out[..., n:2 * n, :], out[..., 2 * n:, :]

    def regressor(self, q, qd=None, qdd=None):
        """Y(q, q̇, q̈) (..., n, p) with τ = Y π (π: robot.standard_parameters())."""
        return self._extra_call("regressor", q, qd, qdd)

    def mass_matrix_dot(self, q, qd):
        """Ḋ(q, q̇) = N + Nᵀ (exact: N is the Christoffel matrix)."""
        N = self.coriolis_matrix(q, qd)
        return N + np.swapaxes(N, -1, -2)

    def op_table(self) -> str:
        rows = [f"{'function':<18} {'add':>6} {'mul':>6} {'div':>4} {'trig':>5} {'flops':>6}"]
        for name, o in self.ops.items():
            rows.append(f"{name:<18} {o['add']:>6} {o['mul']:>6} {o['div']:>4} {o['trig']:>5} "
                        f"{o['flops']:>6}")
        return "\n".join(rows)

    def __repr__(self):
        path = "python entry + ctypes" if self._py else "ctypes"
        return (f"<CompiledDynamics of {self.name!r}: {self.n} joints, {path}, "
                f"{self.threads} thread(s)>")


__all__ = ["compile_model", "CompiledDynamics", "CompileError", "cache_root", "find_compiler",
           "FUNCTIONS"]
