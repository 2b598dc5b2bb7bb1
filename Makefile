# SubdivWorkbench. `make demo` is the main job, `make test` the tests; both set the machine up first.
# `make test-freecad1`: the same suite on FreeCAD 1.0 (Debian 13 chroot, scripts/freecad1.sh; root).
PYTHON := /usr/bin/python3

.PHONY: setup test test-freecad1 demo bench examples readme lint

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

lint:
	ruff check .
