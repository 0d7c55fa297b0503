"""Code generation: the dynamics as standalone source (C, Python, Octave, Julia) and compiled.

    >>> from robodyn.codegen import compile_model, generate, sources
    >>> num = compile_model(robodyn.load("puma560"))     # C, built once and cached
    >>> num.inverse_dynamics(q, qd, qdd)                 # one state or a batch
    >>> files = sources(generate(robot), "julia", "puma560_")

`generate` traces the recursive algorithms (Newton-Euler, composite rigid
bodies, the Coriolis matrix as ½ ∂C/∂q̇, LDLᵀ) with the robot's numbers folded
in (`trace`, `algorithms`); `printers` writes the languages; `compile` builds and
loads the C. The NumPy printer of symbolic models is `numpy_source`.
"""
# imported lazily: importing robodyn.codegen alone should not build anything
_LAZY = {"compile_model": "compile", "CompiledDynamics": "compile", "cache_root": "compile",
         "generate": "codemodel", "CodeModel": "codemodel", "FUNCTIONS": "codemodel",
         "sources": "printers", "LANGUAGES": "printers"}


def __getattr__(name):
    if name in _LAZY:
        import importlib
        return getattr(importlib.import_module(f".{_LAZY[name]}", __name__), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


__all__ = ["compile_model", "CompiledDynamics", "generate", "sources", "CodeModel", "FUNCTIONS",
           "LANGUAGES", "cache_root"]
