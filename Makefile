# passivewalk developer targets. `make test` is the one command that runs every test.
PYTHON ?= python3

.PHONY: test test-rust test-python build-dev bench lint fmt docs

test: test-rust test-python

# (cargo test builds the lib, its unit tests, tests/*.rs and the doc tests;
# criterion and the bench target need the `bench` feature, so they are not built.)
test-rust:
	cargo test --locked

test-python:
	$(PYTHON) -m pip install -q -r tests/requirements.txt
	$(PYTHON) -c "import passivewalk._core" 2>/dev/null || $(PYTHON) -m pip install -q .
	$(PYTHON) -m pytest -q tests

build-dev:
	$(PYTHON) -m pip install -q -r requirements-dev.txt
	maturin develop --release

# every benchmark: criterion in Rust, then each SciPy comparison (needs scipy)
bench:
	cargo bench --features bench --bench stride
	$(PYTHON) benches/compare_scipy.py
	$(PYTHON) benches/compare_scipy_planar.py
	@if [ -f benches/compare_scipy_3d.py ]; then $(PYTHON) benches/compare_scipy_3d.py; fi
	$(PYTHON) benches/analysis_bench.py
	$(PYTHON) benches/search_bench.py

lint:
	cargo fmt --check
	cargo clippy --all-targets --features bench -- -D warnings
	cargo clippy --all-targets --features python -- -D warnings
	ruff check python tests benches docs/gallery docs/hooks
	ruff format --check python tests benches docs/gallery docs/hooks
	mypy python/passivewalk
	$(PYTHON) -m mypy.stubtest passivewalk._core --allowlist .ci/stubtest-allowlist.txt

fmt:
	cargo fmt
	ruff check --fix python tests benches docs/gallery docs/hooks

# The documentation site (gallery scripts run at build time); needs the package installed.
docs:
	$(PYTHON) -m pip install -q -r docs/requirements.txt
	NO_MKDOCS_2_WARNING=1 $(PYTHON) -m mkdocs build --strict
