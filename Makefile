# SubdivWorkbench. `make demo` is the main job, `make test` the tests; both set the machine up first.
PYTHON := /usr/bin/python3

.PHONY: setup test demo bench examples readme lint

setup:
	bash scripts/setup.sh

test: setup
	$(PYTHON) -m pytest -q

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
