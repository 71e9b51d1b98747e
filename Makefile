# Two commands from a fresh clone: `make demo` (the main job) and `make test`.
PYTHON ?= python3
VENV ?= .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: demo test docs lint bench clean

$(STAMP): pyproject.toml constraints.txt
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install --upgrade pip
	$(BIN)/pip install -c constraints.txt -e '.[dev,sweep,docs]'
	touch $(STAMP)

POLICY := ppo_residual_v1

demo: $(STAMP)
	$(BIN)/resgait replicate --out results/replicate --json results/replicate.json
	$(BIN)/resgait evaluate --comparators --policy $(POLICY) --episodes 10 --json results/evaluate.json --out results/evaluate

test: $(STAMP)
	$(BIN)/ruff check .
	$(BIN)/mypy
	$(BIN)/pytest
	@# Second pass: the float_paths tests with numpy's newest SIMD paths off, as on a machine with another CPU.
	NPY_DISABLE_CPU_FEATURES="$$($(BIN)/python tests/newest_simd.py)" $(BIN)/pytest -q -m "float_paths and not slow"
	NO_MKDOCS_2_WARNING=1 $(BIN)/mkdocs build --strict --site-dir build/site  # not --quiet: it hides the warnings that --strict counts

docs: $(STAMP)
	NO_MKDOCS_2_WARNING=1 $(BIN)/mkdocs build --strict

bench: $(STAMP)
	$(BIN)/resgait bench --json results/bench.json

lint: $(STAMP)
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .

clean:
	rm -rf $(VENV) results site build
