# robodyn: `make demo` and `make test` build .venv from nothing.
PY ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
TEST_STAMP := $(VENV)/.installed-test

.PHONY: demo test venv test-venv clean system-deps

# the package alone (what `make demo` needs)
$(STAMP): pyproject.toml
	$(PY) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip
	$(BIN)/pip install --quiet -e .
	touch $(STAMP)

# the package with every optional extra and the peers the tests compare against
$(TEST_STAMP): $(STAMP) pyproject.toml
	$(BIN)/pip install --quiet -e '.[test]'
	touch $(TEST_STAMP)

venv: $(STAMP)
test-venv: $(TEST_STAMP)

demo: $(STAMP)
	$(BIN)/robodyn derive examples/rr_planar.yaml
	mkdir -p out
	$(BIN)/robodyn report examples/rr_planar.yaml --lang en --format md -o out/rr_planar.md
	$(BIN)/robodyn report examples/rr_planar.yaml --lang tr --format html -o out/rr_planar.tr.html
	@echo "reports written: out/rr_planar.md out/rr_planar.tr.html"

# Debian packages the tests use: pdflatex with vector fonts (lmodern, cm-super) to compile the
# LaTeX reports, octave-cli to run generated Octave code, chromium + chromedriver for the
# browser tests. Installed from Debian's packages when missing (as root), else the tests say
# what to install.
APT_PACKAGES := texlive-latex-base texlive-latex-recommended texlive-lang-european \
	texlive-fonts-recommended lmodern cm-super octave chromium chromium-driver
system-deps:
	@if ! command -v pdflatex >/dev/null || ! command -v octave-cli >/dev/null \
	    || ! command -v chromium >/dev/null || ! command -v chromedriver >/dev/null \
	    || ! kpsewhich lmodern.sty >/dev/null 2>&1 || ! kpsewhich type1ec.sty >/dev/null 2>&1; then \
	  if [ "$$(id -u)" = 0 ] && command -v apt-get >/dev/null; then \
	    echo "installing pdflatex, fonts, octave and chromium from Debian's packages..."; \
	    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq \
	      --no-install-recommends $(APT_PACKAGES) >/dev/null; \
	  else echo "missing system packages: apt-get install $(APT_PACKAGES)" \
	    "(or set ROBODYN_ALLOW_NO_LATEX=1 / ROBODYN_ALLOW_NO_OCTAVE=1 / ROBODYN_ALLOW_NO_BROWSER=1)"; fi; fi

test: $(TEST_STAMP) system-deps
	$(BIN)/python -m pytest -q

clean:
	rm -rf $(VENV) out build src/*.egg-info
