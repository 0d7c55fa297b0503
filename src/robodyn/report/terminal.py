"""Plain-text rendering of a model for the terminal."""
from __future__ import annotations



def model_text(model) -> str:
    """D (upper triangle), C, G, b and τ, one entry a line; subexpressions first if any.

    Written from the JSON strings, which large models make straight from their
    exact polynomials (building SymPy trees of 10^4 terms would take seconds).
    """
    n = model.n
    data = model.to_json()
    lines = [f"{model.robot.name}: tau = D(q) qdd + C(q, qd) + G(q) + b(qd)   "
             f"[{model.method}, {data['form']}]", ""]
    for name, text in data.get("subexpressions", []):
        lines.append(f"{name} = {text}")
    if data.get("subexpressions"):
        lines.append("")
    for i in range(n):
        for j in range(i, n):
            lines.append(f"D{i + 1}{j + 1} = {data['D'][i][j]}")
    lines.append("")
    lines += [f"C{i + 1} = {c}" for i, c in enumerate(data["C"])]
    lines.append("")
    lines += [f"G{i + 1} = {g}" for i, g in enumerate(data["G"])]
    if any(b != "0" for b in data["friction"]):
        lines.append("")
        lines += [f"b{i + 1} = {b}" for i, b in enumerate(data["friction"])]
    lines.append("")
    lines += [f"tau{i + 1} = {t}" for i, t in enumerate(data["tau"])]
    return "\n".join(lines)
