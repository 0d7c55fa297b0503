"""Forward kinematics over any scalar kind: joint frames, link frames, centres of mass, the tool.

With the chain's joint frames (chain.py), J_i in the base is the product

    0_J_i = 0_J_{i-1} · X_i · motion_i(q_i),        0_J_0 = I,

the link frame {i} (the book's 0_iT) is 0_J_i · after_i, the centre of mass
h_i = 0_J_i c_i (c_i in J_i), the joint axis z^i is the z column of 0_J_i and
a point of it its origin o_i; the tool frame is 0_nT · n_toolT. Poses are
(R, p) pairs of nested lists: R 3x3, p 3.
"""
from __future__ import annotations

from .scalars import mul, sub
from .vec3 import dot, matvec, vadd


def _compose(A, B):
    """(R_A R_B, R_A p_B + p_A)."""
    RA, pA = A
    RB, pB = B
    R = [[matvec(RA, [RB[k][c] for k in range(3)])[r] for c in range(3)] for r in range(3)]
    return R, vadd(matvec(RA, pB), pA)


def _pose(T):
    """A 4x4 nested list -> (R, p)."""
    return [row[:3] for row in T[:3]], [T[r][3] for r in range(3)]


def joint_frames(chain, q) -> list:
    """0_J_i, i = 1..n: the frames whose z axes are the joint axes, as (R, p)."""
    out = []
    T = None
    for J in chain.transforms(q):
        step = (J.R, J.p)
        T = step if T is None else _compose(T, step)
        out.append(T)
    return out


def link_frames(chain, q, joints=None) -> list:
    """0_iT, i = 1..n (the book's link frames), as (R, p)."""
    joints = joints if joints is not None else joint_frames(chain, q)
    return [_compose(J, _pose(chain.after[i])) for i, J in enumerate(joints)]


def tool_frame(chain, q, links=None):
    """0_toolT as (R, p)."""
    links = links if links is not None else link_frames(chain, q)
    return _compose(links[-1], _pose(chain.tool))


def com_positions(chain, q, joints=None) -> list:
    """h_i, the centres of mass in base coordinates (chain.com holds them in J_i)."""
    joints = joints if joints is not None else joint_frames(chain, q)
    return [vadd(matvec(R, chain.com[i]), p) for i, (R, p) in enumerate(joints)]


def axes(joints) -> list:
    """z^i, the joint axes in base coordinates."""
    return [[R[r][2] for r in range(3)] for R, _ in joints]


def potential_energy(chain, q, joints=None):
    """P = −Σ m_i gᵀ h_i (g the gravity acceleration: the book's sign, after its errata)."""
    total = 0
    for m, h in zip(chain.mass, com_positions(chain, q, joints)):
        total = sub(total, mul(m, dot(chain.gravity, h)))
    return total


__all__ = ["joint_frames", "link_frames", "tool_frame", "com_positions", "axes",
           "potential_energy"]
