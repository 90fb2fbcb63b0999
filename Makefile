# Two entry points (see README.md):
#   make demo   - install marine into .venv and run the bundled example scenario into results/
#   make check  - install the test extras and run every check and test (Rust and Python); .ci/run calls it
SHELL := /bin/bash
PYTHON ?= python3
VENV ?= .venv
BIN := $(VENV)/bin
export MPLBACKEND := Agg
export CARGO_TERM_COLOR := never
# Every pip install below (the venv, `make demo`, maturin's install of the extras, the wheel smoke) takes
# the versions of constraints.txt, the set last run green (docs/decisions/reliability.md), so a new release
# upstream cannot break a fresh clone. `make check CONSTRAINTS=` installs the newest releases instead.
CONSTRAINTS ?= constraints.txt
ifneq ($(strip $(CONSTRAINTS)),)
export PIP_CONSTRAINT := $(abspath $(CONSTRAINTS))
endif

.PHONY: demo check check-rust check-py venv develop rust-checks rust-test py-test docs examples examples-rust lint bench reproduce wheel wheel-smoke constraints oldest

$(BIN)/python:
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install -q --upgrade pip "maturin>=1.9.4,<2"

venv: $(BIN)/python

demo: venv
	$(BIN)/pip install -q .
	$(BIN)/marine run dp_supply_station_keeping --out results --force
	$(BIN)/marine reproduce waves --out results/report

develop: venv
	+VIRTUAL_ENV=$(abspath $(VENV)) $(BIN)/maturin develop --release --extras test -q

rust-checks:
	cargo fmt --all --check
	+cargo clippy --workspace --all-targets -- -D warnings
	+RUSTDOCFLAGS="-D warnings" cargo doc --workspace --no-deps -q
	! cargo tree -p marine-core -e normal | grep -q pyo3

rust-test:
	+cargo test --workspace --exclude marine-py

# The docs' code blocks (tests/docs/test_code_blocks.py) run in `wheel-smoke`, against the installed wheel.
py-test: develop
	$(BIN)/python -m pytest -m "not benchmark" -q --ignore=tests/docs/test_code_blocks.py
	$(BIN)/python -m mypy.stubtest marine._core --allowlist .stubtest-allowlist
	$(BIN)/ruff check python tests benches examples
	$(BIN)/ruff format --check python tests benches examples
	$(BIN)/python -m mypy

# The documentation site into build/site; warnings are errors (docs/development.md).
docs: develop
	NO_MKDOCS_2_WARNING=1 DISABLE_MKDOCS_2_WARNING=true $(BIN)/mkdocs build --strict

# Two chains side by side on two cores: the Rust chain (clippy, cargo test, the Rust examples; all in
# target/debug) and the Python chain (the release build, pytest, the docs, the wheel smoke; target/release).
# Cargo locks each profile directory separately, so the chains never wait on each other, and each fills the
# core the other leaves idle (the fat-LTO link and pytest are single-threaded); cargo and maturin lines
# (`+`) share make's jobserver, so the total stays at two jobs. Lines of the two chains
# interleave in the log; each line is whole. Within a chain the steps run in order.
check:
	$(MAKE) -j2 --output-sync=line check-rust check-py

check-rust:
	$(MAKE) rust-checks
	$(MAKE) rust-test
	$(MAKE) examples-rust

check-py:
	$(MAKE) py-test
	$(MAKE) docs
	$(MAKE) wheel-smoke

# The paired examples (examples/rust/<feature>.rs and examples/python/<feature>.py), short horizons.
# `make check` runs the Rust ones (`examples-rust`, with the test profile that `cargo test` has already
# built them with); pytest runs the Python ones (tests/docs/test_examples.py).
EXAMPLES := waves allocation capability dp_loop fdi hydro
examples: develop examples-rust
	for e in $(EXAMPLES); do $(BIN)/python examples/python/$$e.py > /dev/null || exit 1; done

examples-rust:
	+for e in $(EXAMPLES); do cargo run -q --profile test -p marine-core --example $$e > /dev/null || exit 1; done

# The abi3 wheel and the sdist, into dist/.
wheel: venv
	rm -rf dist
	+$(BIN)/maturin build --release --out dist -q
	$(BIN)/maturin sdist --out dist

# Install the built wheel into a fresh venv outside the source tree and use it there, so that a
# wheel that misses data files or scenarios fails: the CLI, then every code block of the docs and
# the README's Python example, run by pytest with the wheel's marine (the repo's python/ is not on
# the path there).
SMOKE := $(shell mktemp -u -d /tmp/marine-wheel-smoke.XXXXXX)
wheel-smoke: wheel
	$(PYTHON) -m venv $(SMOKE)
	$(SMOKE)/bin/pip install -q dist/*.whl
	cd $(SMOKE) && MPLBACKEND=Agg bin/python -c "import marine, marine._core; print('marine', marine.__version__); \
		assert not marine.__file__.startswith('$(CURDIR)'), marine.__file__"
	cd $(SMOKE) && bin/marine --help > /dev/null
	cd $(SMOKE) && bin/marine scenarios > /dev/null
	cd $(SMOKE) && bin/marine run dp_supply_station_keeping --out run
	test -f $(SMOKE)/run/summary.md
	$(SMOKE)/bin/pip install -q "$$(ls dist/*.whl)[hydro]" "pytest>=9" "hypothesis>=6.100"
	cd $(SMOKE) && MPLBACKEND=Agg bin/python -m pytest -q -p no:cacheprovider -c $(CURDIR)/pyproject.toml \
		--rootdir=$(CURDIR) -o addopts="" $(CURDIR)/tests/docs/test_code_blocks.py \
		$(CURDIR)/tests/unit/test_first_hour.py::test_readme_python_example_runs_outside_the_source_tree
	rm -rf $(SMOKE)

# Refresh constraints.txt from the newest releases allowed by pyproject.toml: a scratch venv, no
# constraints, the dependencies of every extra (no build of marine itself); then `make check` must pass
# before the new file is committed (docs/development.md).
CVENV := build/constraints-venv
constraints:
	rm -rf $(CVENV)
	$(PYTHON) -m venv $(CVENV)
	env -u PIP_CONSTRAINT $(CVENV)/bin/pip install -q --upgrade pip "maturin>=1.9.4,<2"
	$(CVENV)/bin/python -c "import tomllib; p = tomllib.load(open('pyproject.toml', 'rb'))['project']; \
		print('\n'.join(p['dependencies'] + [r for e in p['optional-dependencies'].values() for r in e]))" \
		> $(CVENV)/requirements.txt
	env -u PIP_CONSTRAINT $(CVENV)/bin/pip install -q -r $(CVENV)/requirements.txt
	{ sed -n '/^#/p' constraints.txt; $(CVENV)/bin/pip freeze --all --exclude-editable | grep -v -i '^setuptools=='; } \
		> $(CVENV)/constraints.txt
	mv $(CVENV)/constraints.txt constraints.txt
	rm -rf $(CVENV)

# The Python suite against the oldest releases pyproject.toml allows (uv's lowest-direct resolution of
# the dependencies and the test extra), with the extension `make develop` built into python/marine: a
# scratch venv, no constraints (docs/development.md). Not part of `make check` (~15 min more).
OVENV := build/oldest-venv
oldest: develop
	rm -rf $(OVENV)
	$(PYTHON) -m venv $(OVENV)
	env -u PIP_CONSTRAINT $(OVENV)/bin/pip install -q uv
	env -u PIP_CONSTRAINT $(OVENV)/bin/uv pip compile pyproject.toml --extra test --resolution lowest-direct \
		--python-version 3.11 -q -o $(OVENV)/requirements.txt
	env -u PIP_CONSTRAINT $(OVENV)/bin/uv pip install --python $(OVENV)/bin/python -q -r $(OVENV)/requirements.txt
	echo "$(CURDIR)/python" > $$($(OVENV)/bin/python -c "import sysconfig; print(sysconfig.get_paths()['purelib'])")/marine-src.pth
	$(OVENV)/bin/python -c "import numpy, scipy, pandas; print('numpy', numpy.__version__, 'scipy', scipy.__version__, 'pandas', pandas.__version__)"
	$(OVENV)/bin/python -m pytest -m "not benchmark" -q -p no:cacheprovider --ignore=tests/docs/test_code_blocks.py

bench:
	cargo bench -p marine-benches

reproduce: develop
	$(BIN)/marine reproduce --out report
