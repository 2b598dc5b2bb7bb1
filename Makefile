# SubdivWorkbench. `make demo` is the main job, `make test` the tests; both set the machine up first.
# `make test-freecad1`: the same suite on FreeCAD 1.0 (Debian 13 chroot, scripts/freecad1.sh; root).
PYTHON := /usr/bin/python3

.PHONY: setup test test-freecad1 demo bench examples readme readme-gui lint

setup:
	bash scripts/setup.sh

test: setup
	$(PYTHON) -m pytest -q

test-freecad1:
	bash scripts/freecad1.sh make test

demo: setup
	$(PYTHON) examples/demo.py

bench:
	$(PYTHON) benchmarks/run.py

# regenerate the example cages, and the README picture
examples:
	$(PYTHON) examples/make_examples.py

readme:
	$(PYTHON) examples/demo.py --readme

# the README's FreeCAD screenshot (resources/readme/freecad.png): the GUI under a virtual display
readme-gui:
	QTWEBENGINE_CHROMIUM_FLAGS=--no-sandbox xvfb-run -a -s "-screen 0 1600x1000x24" \
		freecad $(CURDIR)/scripts/readme_screenshot.py

lint:
	ruff check .
