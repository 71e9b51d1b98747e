# Two commands from a fresh clone: `make demo` (the main job) and `make test`.
PYTHON ?= python3
VENV ?= .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: demo test lint bench clean

$(STAMP): pyproject.toml constraints.txt
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install --upgrade pip
	$(BIN)/pip install -c constraints.txt -e '.[dev,sweep]'
	touch $(STAMP)

POLICY := training/pretrained/ppo_residual_v1

demo: $(STAMP)
	$(BIN)/resgait replicate --out results/replicate --json results/replicate.json
	$(BIN)/resgait evaluate --comparators --policy $(POLICY) --episodes 10 --json results/evaluate.json --out results/evaluate

test: $(STAMP)
	$(BIN)/ruff check .
	$(BIN)/mypy
	$(BIN)/pytest
	@# Second pass: the float_paths tests with numpy's newest SIMD paths off, as on a machine with another CPU.
	NPY_DISABLE_CPU_FEATURES="$$($(BIN)/python tests/newest_simd.py)" $(BIN)/pytest -q -m "float_paths and not slow"

bench: $(STAMP)
	$(BIN)/resgait bench --json results/bench.json

lint: $(STAMP)
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .

clean:
	rm -rf $(VENV) results
