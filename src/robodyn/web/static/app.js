// robodyn workbench: plain JavaScript, everything from this server.
"use strict";

const TEXT = {
  en: {
    subtitle: "workbench", model: "Shipped model", own: "(your own file)", language: "Language",
    method: "Method", robot: "Robot file (YAML)", derive: "Derive",
    tagline: "τ = D(q) q̈ + C(q, q̇) + G(q) + b(q̇), step by step in the book's notation",
    evaluate_title: "Evaluate at a state", evaluate: "Evaluate", simulate_title: "Simulate",
    controller: "Controller", duration: "Duration (s)", target: "Target q", animation: "animation",
    simulate: "Simulate", check_title: "Check my answers", check: "Check answers",
    downloads: "Downloads", report_html: "report (HTML)", report_md: "report (Markdown)",
    report_tex: "report (LaTeX)", json: "model (JSON)", arm: "the arm at q = 0",
    working: "working…", derived: "derived", checked: "%r right, %w wrong",
    right: "right", wrong: "wrong", entry: "entry", verdict: "verdict", expected: "expected",
    given: "given", hint: "hint", no_picture: "no picture: ", evaluated: "evaluated",
    simulated: "simulated", downloaded: "downloaded ",
  },
  tr: {
    subtitle: "çalışma masası", model: "Hazır model", own: "(kendi dosyanız)", language: "Dil",
    method: "Yöntem", robot: "Robot dosyası (YAML)", derive: "Türet",
    tagline: "τ = D(q) q̈ + C(q, q̇) + G(q) + b(q̇), kitabın gösterimiyle adım adım",
    evaluate_title: "Bir durumda hesapla", evaluate: "Hesapla", simulate_title: "Benzetim",
    controller: "Denetleyici", duration: "Süre (s)", target: "Hedef q", animation: "canlandırma",
    simulate: "Benzetimi çalıştır", check_title: "Cevaplarımı denetle", check: "Cevapları denetle",
    downloads: "İndirmeler", report_html: "rapor (HTML)", report_md: "rapor (Markdown)",
    report_tex: "rapor (LaTeX)", json: "model (JSON)", arm: "q = 0 konumunda kol",
    working: "çalışıyor…", derived: "türetildi", checked: "%r doğru, %w yanlış",
    right: "doğru", wrong: "yanlış", entry: "girdi", verdict: "sonuç", expected: "beklenen",
    given: "verilen", hint: "ipucu", no_picture: "resim yok: ", evaluated: "hesaplandı",
    simulated: "benzetim tamam", downloaded: "indirildi: ",
  },
};

const $ = (id) => document.getElementById(id);
const lang = () => $("lang").value;
const t = (key) => (TEXT[lang()] || TEXT.en)[key] || key;

function translate() {
  document.documentElement.lang = lang();
  for (const el of document.querySelectorAll("[data-i18n]")) {
    el.textContent = t(el.dataset.i18n);
  }
}

function status(text, isError) {
  const el = $("status");
  el.textContent = text;
  el.className = isError ? "error" : "";
}

function busy(on) {
  for (const b of document.querySelectorAll("button")) b.disabled = on;
  if (on) status(t("working"));
}

async function post(path, params, body, type) {
  const url = path + "?" + new URLSearchParams(params).toString();
  const response = await fetch(url, {
    method: "POST", body: body,
    headers: { "Content-Type": type || "text/plain; charset=utf-8" },
  });
  if (!response.ok) {
    let message = response.status + " " + response.statusText;
    try { message = (await response.json()).error || message; } catch (e) { /* not JSON */ }
    throw new Error(message);
  }
  return response;
}

function el(tag, attrs, children) {
  const node = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs || {})) node.setAttribute(k, v);
  for (const child of [].concat(children || [])) {
    node.append(child instanceof Node ? child : document.createTextNode(String(child)));
  }
  return node;
}

function flat(value) {
  if (Array.isArray(value)) return "[" + value.map(flat).join(", ") + "]";
  return value === null || value === undefined ? "" : String(value);
}

function jointCount() {
  const text = $("robot").value;
  const joints = text.split("\n").filter((line) => /^\s*-\s*(\{\s*)?name:/.test(line));
  return Math.max(joints.length, 1);
}

async function derive() {
  busy(true);
  try {
    const robot = $("robot").value;
    const response = await post("/api/report", { lang: lang(), method: $("method").value,
                                                 format: "html" }, robot);
    const frame = $("derivation");
    frame.hidden = false;
    frame.srcdoc = await response.text();
    status(t("derived"));
    picture(robot);
  } catch (err) {
    status(err.message, true);
  } finally {
    busy(false);
  }
}

async function picture(robot) {
  const zeros = Array(jointCount()).fill("0").join(" ");
  try {
    const response = await post("/api/picture", { q: zeros }, robot);
    const blob = await response.blob();
    $("arm-img").src = URL.createObjectURL(blob);
    $("arm").hidden = false;
  } catch (err) {
    $("arm").hidden = true;
    status($("status").textContent + " — " + t("no_picture") + err.message);
  }
}

async function evaluate() {
  busy(true);
  const box = $("eval-result");
  box.replaceChildren();
  try {
    const params = { q: $("q").value };
    if ($("qd").value.trim()) params.qd = $("qd").value;
    if ($("qdd").value.trim()) params.qdd = $("qdd").value;
    const out = await (await post("/api/eval", params, $("robot").value)).json();
    const rows = ["q", "qd", "qdd", "tau", "C", "G", "friction"].filter((k) => k in out).map(
      (k) => el("tr", {}, [el("th", {}, k), ...out[k].map((x) => el("td", {}, x.toPrecision(6)))]));
    rows.push(el("tr", {}, [el("th", {}, "D"), el("td", { colspan: 9 },
                                                  el("code", {}, flat(out.D.map((r) => r.map((x) => +x.toPrecision(6))))))]));
    box.append(el("table", {}, rows));
    status(t("evaluated") + " (" + out.route + ")");
  } catch (err) {
    status(err.message, true);
  } finally {
    busy(false);
  }
}

async function simulate() {
  busy(true);
  const box = $("sim-result");
  box.replaceChildren();
  try {
    const params = { controller: $("controller").value, duration: $("duration").value,
                     animate: $("animate").checked ? "1" : "0" };
    if ($("target").value.trim()) {
      params.target = $("target").value;
      if (params.controller !== "none") params.trajectory = "quintic";
    }
    const out = await (await post("/api/simulate", params, $("robot").value)).json();
    box.append(el("pre", {}, out.summary));
    const gallery = el("div", { class: "gallery" });
    for (const [name, url] of Object.entries(out.files)) {
      if (url.startsWith("data:image/")) gallery.append(el("figure", {}, [el("img", { src: url, alt: name }), el("figcaption", {}, name)]));
      else box.append(el("a", { href: url, download: name }, name), " ");
    }
    box.append(gallery);
    status(t("simulated"));
  } catch (err) {
    status(err.message, true);
  } finally {
    busy(false);
  }
}

async function check() {
  busy(true);
  const box = $("check-result");
  box.replaceChildren();
  try {
    const body = JSON.stringify({ robot: $("robot").value, answers: $("answers").value });
    const out = await (await post("/api/check", { lang: lang() }, body, "application/json")).json();
    const head = el("tr", {}, ["entry", "verdict", "expected", "given", "hint"].map((k) => el("th", {}, t(k))));
    const rows = Object.entries(out.entries).map(([key, e]) => el("tr", { "data-key": key }, [
      el("td", {}, key), el("td", { class: e.status }, t(e.status)),
      el("td", {}, el("code", {}, flat(e.expected))), el("td", {}, el("code", {}, flat(e.given))),
      el("td", {}, e.hint || ""),
    ]));
    box.append(el("table", { id: "check-table" }, [head, ...rows]));
    status(t("checked").replace("%r", out.right).replace("%w", out.wrong));
  } catch (err) {
    status(err.message, true);
  } finally {
    busy(false);
  }
}

async function download(button) {
  busy(true);
  try {
    const kind = button.dataset.kind;
    const format = button.dataset.format;
    const robot = $("robot").value;
    let response, name;
    if (kind === "report") {
      response = await post("/api/report", { lang: lang(), method: $("method").value, format: format }, robot);
      name = "report." + format;
    } else if (kind === "derive") {
      response = await post("/api/derive", { method: $("method").value }, robot);
      name = "model.json";
    } else {
      response = await post("/api/codegen", { lang: format }, robot);
      name = "robodyn-" + format + ".zip";
    }
    const url = URL.createObjectURL(await response.blob());
    const link = el("a", { href: url, download: name });
    document.body.append(link);
    link.click();
    link.remove();
    status(t("downloaded") + name);
  } catch (err) {
    status(err.message, true);
  } finally {
    busy(false);
  }
}

async function loadModels() {
  const models = await (await fetch("/api/models")).json();
  for (const m of models) {
    $("model").append(el("option", { value: m.name }, m.name + " — " + ((m.names || {})[lang()] || m.title)));
  }
}

async function pickModel() {
  const name = $("model").value;
  if (!name) return;
  const response = await fetch("/api/models/" + encodeURIComponent(name));
  $("robot").value = await response.text();
}

document.addEventListener("DOMContentLoaded", () => {
  $("lang").addEventListener("change", translate);
  $("model").addEventListener("change", pickModel);
  $("derive").addEventListener("click", derive);
  $("evaluate").addEventListener("click", evaluate);
  $("simulate").addEventListener("click", simulate);
  $("check").addEventListener("click", check);
  for (const b of document.querySelectorAll("button.download")) {
    b.addEventListener("click", () => download(b));
  }
  loadModels().catch((err) => status(err.message, true));
});
