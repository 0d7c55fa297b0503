"""The ctypes side of integrator.c: a simulation described for the C loops.

`native_system(plant, controller, ...)` turns a compiled plant, one of the
built-in controllers and its reference into the C struct `rd_system`, or
returns None (with the reason in `why_not`) when something cannot run in C:
a plant that is not compiled (the NumPy fallback), a controller written in
Python, a controller model that is not compiled, a reference that is not a
piecewise polynomial. The Runge-Kutta tableaux are SciPy's (the same pairs
`solve_ivp` uses: Dormand-Prince 5(4) "RK45", Bogacki-Shampine 3(2) "RK23",
Dormand-Prince 8(5,3) "DOP853"), passed to C as data.
"""
from __future__ import annotations

import ctypes

import numpy as np

from .control import PD, PID, ComputedTorque, ConstantTorque, PDGravity
from .trajectory import Setpoint, SplineTrajectory

_p = ctypes.c_void_p
C_METHODS = ("RK45", "RK23", "DOP853")
KIND = {"none": 0, "pd": 1, "pd-gravity": 2, "pid": 3, "computed-torque": 4}
ANTI_WINDUP = {None: 0, "clamp": 1, "back-calculation": 2}


class RdSystem(ctypes.Structure):
    _fields_ = [("n", ctypes.c_int), ("nz", ctypes.c_int),
                ("fd", _p), ("Fvm", _p), ("Fcm", _p), ("Fv", _p), ("Fc", _p),
                ("eps", ctypes.c_double),
                ("kind", ctypes.c_int), ("tau0", _p), ("Kp", _p), ("Kd", _p), ("Ki", _p),
                ("ctl_id", _p), ("ctl_g", _p), ("anti_windup", ctypes.c_int),
                ("i_limit", _p), ("t_track", _p), ("ctl_limits", _p),
                ("pieces", ctypes.c_int), ("degree", ctypes.c_int), ("breaks", _p),
                ("coef", _p), ("q_start", _p), ("q_end", _p),
                ("tau_max", _p), ("lo", _p), ("hi", _p)]


class RdTableau(ctypes.Structure):
    _fields_ = [("stages", ctypes.c_int), ("kind", ctypes.c_int), ("error_order", ctypes.c_int),
                ("A", _p), ("B", _p), ("C", _p), ("E", _p), ("E3", _p), ("E5", _p),
                ("p", ctypes.c_int), ("P", _p), ("extra", ctypes.c_int), ("A_extra", _p),
                ("C_extra", _p), ("D", _p)]


class RdRollout(ctypes.Structure):
    _fields_ = [("N", ctypes.c_long), ("steps", ctypes.c_long), ("n", ctypes.c_int),
                ("method", ctypes.c_int), ("dt", ctypes.c_double), ("q0", _p), ("qd0", _p),
                ("tau_mode", ctypes.c_int), ("tau", _p), ("kind", ctypes.c_int), ("kp", _p),
                ("kd", _p), ("target", _p), ("tau_max", _p), ("Fv", _p), ("Fc", _p),
                ("eps", ctypes.c_double), ("Fvm", _p), ("Fcm", _p), ("fd", _p), ("id", _p),
                ("gravity", _p), ("q_out", _p), ("qd_out", _p), ("tau_out", _p),
                ("threads", ctypes.c_int), ("group", ctypes.c_int)]


class Keep:
    """Arrays handed to C, kept alive as long as the struct that points into them."""

    def __init__(self):
        self.arrays = []

    def __call__(self, a, shape=None):
        if a is None:
            return None
        arr = np.ascontiguousarray(a, dtype=np.float64)
        if shape is not None:
            arr = np.ascontiguousarray(np.broadcast_to(arr, shape))
        self.arrays.append(arr)
        return arr.ctypes.data


def is_native(numeric) -> bool:
    """A compiled model whose library has the simulator's loops and forward dynamics."""
    lib = getattr(numeric, "c_library", None)
    return (lib is not None and hasattr(lib, "rd_integrate")
            and numeric.c_function("forward_dynamics") is not None)


def bind(lib):
    """argtypes of integrator.c's entry points (once per library)."""
    if getattr(lib, "_rd_bound", False):
        return lib
    dp, lp, ip = (ctypes.POINTER(ctypes.c_double), ctypes.POINTER(ctypes.c_long),
                  ctypes.POINTER(ctypes.c_int))
    lib.rd_integrate.argtypes = [ctypes.POINTER(RdSystem), ctypes.POINTER(RdTableau),
                                 ctypes.c_double, ctypes.c_double, _p, ctypes.c_double,
                                 ctypes.c_double, ctypes.c_double, ctypes.c_long, ctypes.c_long,
                                 _p, _p, lp, _p, ip, lp, dp]
    lib.rd_integrate.restype = ctypes.c_int
    lib.rd_rhs.argtypes = [ctypes.POINTER(RdSystem), ctypes.c_double, _p, _p]
    lib.rd_rhs.restype = None
    lib.rd_torque.argtypes = [ctypes.POINTER(RdSystem), ctypes.c_long, _p, _p, _p]
    lib.rd_torque.restype = None
    lib.rd_rollout.argtypes = [ctypes.POINTER(RdRollout)]
    lib.rd_rollout.restype = ctypes.c_int
    lib._rd_bound = True
    return lib


# -- tableaux ------------------------------------------------------------------------
# Dormand-Prince 5(4) and Bogacki-Shampine 3(2) with the 4th/3rd-order interpolants SciPy
# uses for RK45/RK23 (Shampine 1986): the numbers of scipy.integrate's RK45 and RK23 classes,
# here so that the C loop needs no import of scipy.integrate (seconds on a busy machine).
_PAIRS = {
    "RK45": {"order": 4,
        "C": [0.0, 0.2, 0.3, 0.8, 0.8888888888888888, 1.0],
        "A": [[0.0, 0.0, 0.0, 0.0, 0.0], [0.2, 0.0, 0.0, 0.0, 0.0], [0.075, 0.225, 0.0, 0.0, 0.0],
            [0.9777777777777777, -3.7333333333333334, 3.5555555555555554, 0.0, 0.0],
            [2.9525986892242035, -11.595793324188385, 9.822892851699436, -0.2908093278463649, 0.0],
            [2.8462752525252526, -10.757575757575758, 8.906422717743473, 0.2784090909090909,
            -0.2735313036020583]],
        "B": [0.09114583333333333, 0.0, 0.44923629829290207, 0.6510416666666666,
            -0.322376179245283, 0.13095238095238096],
        "E": [-0.0012326388888888888, 0.0, 0.0042527702905061394, -0.03697916666666667,
            0.05086379716981132, -0.0419047619047619, 0.025],
        "P": [[1.0, -2.8535800653862835, 3.0717434641059005, -1.1270175653862835], [0.0, 0.0, 0.0,
            0.0], [0.0, 4.023133379230305, -6.249321565289, 2.675424484351598], [0.0,
            -3.7324019615885042, 10.068970589843675, -5.685526961588504], [0.0, 2.5548038301849423,
            -6.399112377351017, 3.5219323679207912], [0.0, -1.3744241142186024, 3.272657752246729,
            -1.7672812570757455], [0.0, 1.3824689317781436, -3.764937863556287, 2.382468931778144]],
    },
    "RK23": {"order": 2,
        "C": [0.0, 0.5, 0.75],
        "A": [[0.0, 0.0, 0.0], [0.5, 0.0, 0.0], [0.0, 0.75, 0.0]],
        "B": [0.2222222222222222, 0.3333333333333333, 0.4444444444444444],
        "E": [0.06944444444444445, -0.08333333333333333, -0.1111111111111111, 0.125],
        "P": [[1.0, -1.3333333333333333, 0.5555555555555556], [0.0, 1.0, -0.6666666666666666],
            [0.0, 1.3333333333333333, -0.8888888888888888], [0.0, -1.0, 1.0]],
    },
}
_TABLEAUX: dict = {}


def tableau(method: str):
    """(RdTableau, keep) of SciPy's coefficients for `method`."""
    if method in _TABLEAUX:
        return _TABLEAUX[method]
    keep = Keep()
    tb = RdTableau()
    if method == "DOP853":
        from scipy.integrate._ivp import dop853_coefficients as d
        s = d.N_STAGES
        tb.stages, tb.kind, tb.error_order = s, 1, 7
        tb.A, tb.B, tb.C = keep(d.A[:s, :s]), keep(d.B), keep(d.C[:s])
        tb.E3, tb.E5 = keep(d.E3), keep(d.E5)
        tb.extra = d.N_STAGES_EXTENDED - s - 1
        tb.A_extra, tb.C_extra = keep(d.A[s + 1:]), keep(d.C[s + 1:])
        tb.D = keep(d.D)
    else:
        pair = _PAIRS[method]
        C, P = np.array(pair["C"]), np.array(pair["P"])
        s = C.size
        tb.stages, tb.kind, tb.error_order = s, 0, pair["order"]
        A = np.zeros((s, s))                      # SciPy keeps A as s x (s - 1)
        rows = np.array(pair["A"])
        A[:, :rows.shape[1]] = rows
        tb.A, tb.B, tb.C, tb.E = keep(A), keep(pair["B"]), keep(C), keep(pair["E"])
        tb.p, tb.P = P.shape[1], keep(P)
    _TABLEAUX[method] = (tb, keep)
    return tb, keep


# -- the reference as a piecewise polynomial --------------------------------------------
def reference_arrays(ref, n):
    """(breaks, coef (k+1, m, n), q_start, q_end) of a Setpoint or a SplineTrajectory, or None."""
    if isinstance(ref, Setpoint):
        q = np.asarray(ref.q, dtype=float).reshape(n)
        return np.zeros(1), np.zeros((1, 0, n)), q, q
    if type(ref) is not SplineTrajectory:
        return None
    from math import factorial

    from scipy.interpolate import BSpline, PPoly
    spline = ref.spline
    if isinstance(spline, PPoly):
        pp = spline
    elif isinstance(spline, BSpline):
        # Taylor coefficients at the left end of every knot interval (right-hand derivatives)
        k = spline.k
        x = np.unique(spline.t[(spline.t >= ref.start) & (spline.t <= ref.end)])
        c = np.empty((k + 1, len(x) - 1, n))
        for nu in range(k + 1):
            d = np.asarray(spline(x[:-1], nu), dtype=float)
            c[k - nu] = d.reshape(len(x) - 1, n) / factorial(nu)
        pp = PPoly(c, x)
    else:
        return None
    if pp.c.ndim != 3 or pp.c.shape[2] != n:
        return None
    keep = np.diff(pp.x) > 0                       # drop empty intervals (repeated knots)
    x = np.concatenate((pp.x[:-1][keep], pp.x[-1:]))
    c = np.ascontiguousarray(pp.c[:, keep, :])
    if not (np.isclose(x[0], ref.start, rtol=0, atol=1e-12)
            and np.isclose(x[-1], ref.end, rtol=0, atol=1e-12)):
        return None
    # the C evaluation is Horner's on these arrays: check them against the trajectory
    probe = np.linspace(ref.start, ref.end, 7)
    mine = PPoly(c, x)(probe)
    if not np.allclose(mine, ref.evaluate(probe)[0], rtol=1e-9, atol=1e-9):
        return None
    return x, c, np.asarray(ref._q_start, float), np.asarray(ref._q_end, float)


def model_friction(plant):
    """(viscous, coulomb) of the compiled model's own b(q̇), or (None, None) without friction.

    The generated forward dynamics subtracts b(q̇) = F_v q̇ + F_c sign(q̇); the C loops add
    it back to τ and subtract the friction the simulation applies instead (smoothed).
    """
    Fv = np.asarray(plant.chain.viscous, dtype=float)
    Fc = np.asarray(plant.chain.coulomb, dtype=float)
    if not (np.any(Fv != 0) or np.any(Fc != 0)):
        return None, None
    return Fv, Fc


# -- the system -----------------------------------------------------------------------
def native_system(plant, controller, *, tau_max, lo, hi, Fv, Fc, eps):
    """(RdSystem, keep, why_not): the simulation for integrator.c, or (None, None, reason)."""
    if not is_native(plant):
        return None, None, "the plant is not a compiled model"
    n = plant.n
    keep = Keep()
    s = RdSystem()
    s.n = n
    s.fd = plant.c_function("forward_dynamics")
    Fvm, Fcm = model_friction(plant)
    if Fvm is not None:
        s.Fvm, s.Fcm = keep(Fvm), keep(Fcm)
    if np.any(Fv != 0) or np.any(Fc != 0):
        s.Fv, s.Fc = keep(Fv, (n,)), keep(Fc, (n,))
    s.eps = float(eps or 0.0)
    s.tau_max = keep(tau_max, (n,)) if tau_max is not None else None
    if np.any(np.isfinite(lo)) or np.any(np.isfinite(hi)):
        s.lo, s.hi = keep(lo, (n,)), keep(hi, (n,))
    ctype = type(controller)
    if ctype is ConstantTorque:
        s.kind = KIND["none"]
        s.tau0 = keep(controller.tau0, (n,))
        return s, keep, ""
    if ctype not in (PD, PDGravity, PID, ComputedTorque):
        return None, None, f"controller {ctype.__name__} runs in Python"
    arrays = reference_arrays(controller.reference, n)
    if arrays is None:
        return None, None, "the reference is not a piecewise polynomial"
    breaks, coef, q_start, q_end = arrays
    s.pieces, s.degree = coef.shape[1], coef.shape[0] - 1
    s.breaks, s.coef, s.q_start, s.q_end = keep(breaks), keep(coef), keep(q_start), keep(q_end)
    s.Kp, s.Kd = keep(controller.Kp, (n, n)), keep(controller.Kd, (n, n))
    model = getattr(controller, "model", None) or getattr(controller, "gravity_model", None)
    if ctype is ComputedTorque or model is not None:
        if not (is_native(model) and model.n == n):
            return None, None, "the controller's model is not compiled"
    if ctype is PD:
        s.kind = KIND["pd"]
    elif ctype is PDGravity:
        s.kind = KIND["pd-gravity"]
        s.ctl_g = model.c_function("gravity")
    elif ctype is ComputedTorque:
        s.kind = KIND["computed-torque"]
        s.ctl_id = model.c_function("inverse_dynamics")
    else:
        s.kind = KIND["pid"]
        s.nz = n
        s.Ki = keep(controller.Ki, (n, n))
        s.anti_windup = ANTI_WINDUP[controller.anti_windup]
        s.i_limit = keep(controller.i_limit, (n,))
        s.t_track = keep(getattr(controller, "t_track", np.ones(n)), (n,))
        s.ctl_limits = (keep(controller.torque_limits, (n,))
                        if controller.torque_limits is not None else None)
        if model is not None:
            s.ctl_g = model.c_function("gravity")
    if (s.kind == KIND["pd-gravity"] and not s.ctl_g) or (s.kind == KIND["computed-torque"]
                                                          and not s.ctl_id):
        return None, None, "the controller's model lacks a function"
    return s, keep, ""


__all__ = ["model_friction", "RdSystem", "RdTableau", "RdRollout", "Keep", "is_native", "bind",
           "tableau", "reference_arrays", "native_system", "C_METHODS"]
