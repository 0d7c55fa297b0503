"""What `check` says, in English and in Turkish (the book's terms)."""
from __future__ import annotations

EN = {
    "right": "right", "wrong": "wrong",
    "expected": "expected", "given": "given", "difference": "difference (given - expected)",
    "hint": "hint",
    "summary": "%(robot)s: %(right)d right, %(wrong)d wrong",
    "sign": "the sign is wrong: yours is the negative of the expected entry",
    "potential_energy_sign": "the potential-energy sign: gravity terms come from "
                             "P = -sum m_j g^T h_j (g the gravity acceleration vector), "
                             "yours have the opposite sign",
    "potential_energy_sign_part": "the potential-energy sign: the gravity part %(part)s has "
                                  "the opposite sign (P = -sum m_j g^T h_j)",
    "part_sign": "the part %(part)s has the wrong sign",
    "factor": "off by a constant factor: yours is %(factor)s times the expected entry",
    "position_for_velocity": "a position where a velocity belongs: %(position)s should be "
                             "%(velocity)s",
    "swapped_entry": "indices swapped: this is the expected value of %(entry)s",
    "swapped_names": "indices swapped: joints %(indices)s are exchanged in the names",
    "transposed": "indices swapped: this is the transpose of the expected matrix",
    "missing_parts": "missing part(s) of the torque: %(parts)s",
    "missing": "missing term(s): %(missing)s",
    "extra": "extra term(s): %(extra)s",
    "weighted": "wrong coefficient: %(expected)s expected, yours %(given)s",
    "elements": "wrong elements: %(list)s",
}

TR = {
    "right": "doğru", "wrong": "yanlış",
    "expected": "beklenen", "given": "verilen", "difference": "fark (verilen - beklenen)",
    "hint": "ipucu",
    "summary": "%(robot)s: %(right)d doğru, %(wrong)d yanlış",
    "sign": "işaret hatası: sizinki beklenen ifadenin ters işaretlisi",
    "potential_energy_sign": "potansiyel enerjinin işareti: yerçekimi terimleri "
                             "P = -Σ m_j gᵀ h_j ifadesinden gelir (g yerçekimi ivmesi vektörü), "
                             "sizinkiler ters işaretli",
    "potential_energy_sign_part": "potansiyel enerjinin işareti: yerçekimi kısmı %(part)s ters "
                                  "işaretli (P = -Σ m_j gᵀ h_j)",
    "part_sign": "%(part)s kısmının işareti yanlış",
    "factor": "sabit bir çarpan farkı: sizinki beklenenin %(factor)s katı",
    "position_for_velocity": "hız yerine konum yazılmış: %(position)s yerine %(velocity)s "
                             "olmalı",
    "swapped_entry": "indisler yer değiştirmiş: bu, %(entry)s için beklenen değer",
    "swapped_names": "indisler yer değiştirmiş: adlarda %(indices)s eklemleri yer değiştirmiş",
    "transposed": "indisler yer değiştirmiş: bu, beklenen matrisin devriği (transpozu)",
    "missing_parts": "torkun eksik kısımları: %(parts)s",
    "missing": "eksik terim(ler): %(missing)s",
    "extra": "fazla terim(ler): %(extra)s",
    "weighted": "katsayı yanlış: beklenen %(expected)s, sizinki %(given)s",
    "elements": "yanlış elemanlar: %(list)s",
}

LANGUAGES = {"en": EN, "tr": TR}


def texts(lang: str) -> dict:
    if lang not in LANGUAGES:
        raise ValueError(f"unknown language {lang!r} (use {', '.join(LANGUAGES)})")
    return LANGUAGES[lang]


def hint_text(hint, lang: str) -> str | None:
    """One line for a Hint (diagnose.Hint) in `lang`."""
    if hint is None:
        return None
    T, a = texts(lang), hint.args
    if hint.kind == "swapped_indices":
        if "entry" in a:
            return T["swapped_entry"] % a
        if "indices" in a:
            return T["swapped_names"] % a
        return T["transposed"]
    if hint.kind == "potential_energy_sign" and "part" in a:
        return T["potential_energy_sign_part"] % a
    if hint.kind == "terms":
        parts = []
        if "missing" in a:
            parts.append(T["missing"] % a)
        if "extra" in a:
            parts.append(T["extra"] % a)
        for expected, given in a.get("weighted", []):
            parts.append(T["weighted"] % {"expected": expected, "given": given})
        return "; ".join(parts)
    if hint.kind == "elements":
        items = [f"({r},{c}) {hint_text(h, lang) or T['wrong']}" for (r, c), h in a["elements"]]
        return T["elements"] % {"list": "; ".join(items)}
    return T[hint.kind] % a
