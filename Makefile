# SPDX-License-Identifier: Apache-2.0
# amlfc: the two commands of the README are `make demo` and `make test`.
# Every target first installs the Debian packages the build needs (skipping what is present).

BUILD      ?= build
BENCH_BUILD ?= build-bench
ASAN_BUILD ?= build-asan
FUZZ_BUILD ?= build-fuzz
JOBS       ?= $(shell nproc 2>/dev/null || echo 2)
AMLFC      := $(BUILD)/amlfc

# What the build, the tests (fuzzylite as oracle, its command and examples for the conformance test,
# the Cortex-M4F image and its run in QEMU), the
# benchmarks and the fuzzers (clang with its libFuzzer and sanitizer runtimes, llvm-symbolizer for
# readable reports) need, by Debian package name. Highway is the host's vector inference; SLEEF and
# xsimd are compared with it by the benchmark only (docs/PERFORMANCE.md).
DEB_PACKAGES := cmake make g++ libgtest-dev libgmock-dev libbenchmark-dev libcli11-dev \
                libfuzzylite-dev fuzzylite libtomlplusplus-dev libeigen3-dev nlohmann-json3-dev \
                libhwy-dev libsleef-dev libxsimd-dev \
                gcc-arm-none-eabi libnewlib-arm-none-eabi libstdc++-arm-none-eabi-newlib \
                qemu-system-arm clang libclang-rt-dev llvm

SUDO := $(shell [ "$$(id -u)" = 0 ] || echo sudo)

.PHONY: all deps build amlfc python demo test test-slow bench vesc vesc-check pil-vesc ride-targets sanitize fuzz-build fuzz fuzz-merge format format-check tidy clean

all: build

deps:
	@missing=""; \
	for p in $(DEB_PACKAGES); do \
	  dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q "ok installed" || missing="$$missing $$p"; \
	done; \
	if [ -n "$$missing" ]; then \
	  echo "installing Debian packages:$$missing"; \
	  $(SUDO) env DEBIAN_FRONTEND=noninteractive apt-get update -qq && \
	  $(SUDO) env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends $$missing; \
	fi

$(BUILD)/CMakeCache.txt: | deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release

build: deps $(BUILD)/CMakeCache.txt
	cmake --build $(BUILD) -j $(JOBS)

# The binary alone, and the libraries and TOML tables it embeds: not the tests, not the firmware.
amlfc: deps $(BUILD)/CMakeCache.txt
	cmake --build $(BUILD) -j $(JOBS) --target amlfc

# The Python module amlfc in $(BUILD)/python (docs/PYTHON.md): PYTHONPATH=$(BUILD)/python /usr/bin/python3.
# The binary too: the module's tests compare with it.
python: deps $(BUILD)/CMakeCache.txt
	cmake --build $(BUILD) -j $(JOBS) --target amlfc_python amlfc

# The main job: the five paper scenarios under the six controllers, as `amlfc compare` prints them.
demo: amlfc
	$(AMLFC) demo

# The VESC package (vesc/, docs/FIRMWARE.md "The VESC package"): its binary and sizes, offline.
VESC_BUILD ?= $(BUILD)/vesc
vesc:
	cmake -S vesc -B $(VESC_BUILD) -DCMAKE_TOOLCHAIN_FILE=$(CURDIR)/firmware/cmake/arm-none-eabi.cmake \
	      -DCMAKE_BUILD_TYPE=Release
	cmake --build $(VESC_BUILD)
	@for c in got abs ctors; do vesc/tools/check_package.sh $$c $(VESC_BUILD)/amlfc_vesc.elf || exit 1; done
	@vesc/tools/check_package.sh size $(VESC_BUILD)/amlfc_vesc.bin

# The whole processor-in-the-loop set through the VESC stand-in (tests/firmware/vesc_standin_test.cpp):
# every paper scenario and ride under AMLFC, the LQG and PID, and the faults at speed, in
# PIL_VESC_SHARDS shards side by side, a verdict per run (docs/FIRMWARE.md states its time).
PIL_VESC_SHARDS ?= 4
pil-vesc: build
	firmware/vesc_standin/pil_set.sh $(BUILD)/tests/firmware_vesc_standin_test $(BUILD)/pil-vesc $(PIL_VESC_SHARDS)

# Every ride at 200 Hz and 1 kHz against the robust law's ride targets (docs/CONTROLLER.md#the-ride-targets):
# a few minutes, so not in `make test`. The table itself: python3 tests/tools/ride_targets.py build/amlfc
ride-targets: build
	$(BUILD)/tests/src_sim_ride_test --gtest_also_run_disabled_tests --gtest_filter='RideTargets.DISABLED_*'

# The package's slots against a firmware's own header: make vesc-check VESC_SRC=DIR (a checkout of
# vedderb/bldc); without VESC_SRC it says it is skipped.
vesc-check:
	@vesc/tools/vesc_check.sh $(VESC_SRC)

test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS) -LE slow

# The tests labelled slow (tests/CMakeLists.txt: the package built again as a subdirectory); CI
# runs them as a step of their own after `make test`.
test-slow: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS) -L slow

bench: deps
	cmake -S . -B $(BENCH_BUILD) -DCMAKE_BUILD_TYPE=Release -DAMLFC_BUILD_TESTS=OFF -DAMLFC_BUILD_BENCH=ON \
	      -DAMLFC_BUILD_PYTHON=OFF
	cmake --build $(BENCH_BUILD) -j $(JOBS)
	$(BENCH_BUILD)/bench/amlfc_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

# Warnings are errors in the build of `make test` (GCC, Release: AMLFC_WERROR); the sanitizers' -O1
# build and the fuzzers' clang build show theirs without stopping, since their flags warn otherwise.
# The test suite built with GCC's AddressSanitizer and UndefinedBehaviorSanitizer: the first
# report fails its test. fuzzylite (the oracle) is Debian's uninstrumented library, which ASan
# tolerates. Left out, because they run no instrumented code that the other tests do not run, and
# they are the slowest: the firmware and its QEMU runs (a cross-compile, no sanitizer; the link's
# host side is covered by tests/link/ and the fuzzers), the report in Chromium (the page is still
# made, under the sanitizers, by report_page_written), the cluster recipes (the sweep they run is
# covered by the sweep tests) and the package consumers (CMake packaging). The Python module and its
# tests are left out too: Debian's interpreter, not instrumented, does not load an ASan-built extension.
SANITIZE_FLAGS := -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all
SANITIZE_SKIP  := report_page_in_chromium|cluster_|package_consumer
sanitize: deps
	cmake -S . -B $(ASAN_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" \
	      -DCMAKE_CXX_FLAGS="$(SANITIZE_FLAGS)" -DCMAKE_EXE_LINKER_FLAGS="$(SANITIZE_FLAGS)" -DAMLFC_BUILD_PYTHON=OFF \
	      -DAMLFC_WERROR=OFF \
	      -DAMLFC_BUILD_FIRMWARE=OFF
	cmake --build $(ASAN_BUILD) -j $(JOBS)
	cd $(ASAN_BUILD) && ASAN_OPTIONS=detect_leaks=1:strict_init_order=1 UBSAN_OPTIONS=print_stacktrace=1 \
	  ctest --output-on-failure -j $(JOBS) -E '$(SANITIZE_SKIP)'

# libFuzzer harnesses of fuzz/ (clang): each runs FUZZ_SECONDS on fuzz/corpus/<harness>/, writes
# the new inputs it finds to $(FUZZ_BUILD)/corpus/<harness>/ (not the repo: `make fuzz-merge`
# adds those that bring new coverage to fuzz/corpus/), and fails on the first finding, kept in
# $(FUZZ_BUILD)/findings/. Replay one with $(FUZZ_BUILD)/fuzz/<harness>_fuzz FILE.
FUZZ_SECONDS ?= 60
FUZZERS      := fis scenario controller
FUZZ_FLAGS    = -max_total_time=$(FUZZ_SECONDS) -timeout=10 -rss_limit_mb=2048 -print_final_stats=1
fuzz-build: deps
	cmake -S . -B $(FUZZ_BUILD) -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=clang++ -DAMLFC_WERROR=OFF \
	      -DAMLFC_BUILD_TESTS=OFF -DAMLFC_BUILD_FUZZ=ON -DAMLFC_BUILD_PYTHON=OFF
	cmake --build $(FUZZ_BUILD) -j $(JOBS) --target fuzzers

fuzz: fuzz-build
	@mkdir -p $(FUZZ_BUILD)/findings; \
	for f in $(FUZZERS); do \
	  mkdir -p $(FUZZ_BUILD)/corpus/$$f; \
	  dict=""; [ -f fuzz/$$f.dict ] && dict="-dict=fuzz/$$f.dict"; \
	  echo "fuzz $$f: $(FUZZ_SECONDS) s (log: $(FUZZ_BUILD)/$$f.log)"; \
	  if ! $(FUZZ_BUILD)/fuzz/$${f}_fuzz $(FUZZ_FLAGS) $$dict -artifact_prefix=$(FUZZ_BUILD)/findings/$$f- \
	       $(FUZZ_BUILD)/corpus/$$f fuzz/corpus/$$f > $(FUZZ_BUILD)/$$f.log 2>&1; then \
	    grep -v '^#[0-9]' $(FUZZ_BUILD)/$$f.log | tail -n 60; \
	    echo "fuzz $$f: FINDING, input kept in $(FUZZ_BUILD)/findings/"; exit 1; \
	  fi; \
	  grep -E '^#[0-9]+.*DONE|^stat::number_of_executed_units' $(FUZZ_BUILD)/$$f.log; \
	done; \
	echo "fuzz: $(words $(FUZZERS)) passed, 0 failed"

# New edges only (-use_counters=0): hit counts would keep ten times the files.
fuzz-merge: fuzz-build
	for f in $(FUZZERS); do \
	  mkdir -p $(FUZZ_BUILD)/corpus/$$f && \
	  $(FUZZ_BUILD)/fuzz/$${f}_fuzz -merge=1 -use_counters=0 fuzz/corpus/$$f $(FUZZ_BUILD)/corpus/$$f || exit 1; \
	done

format:
	clang-format -i $$(git ls-files '*.hpp' '*.cpp')

# The layout check of CI (ctest sources_are_clang_formatted runs the same): lists every file that
# `make format` would change, and fails if there is one.
format-check:
	@sh tests/tools/check_format.sh .

# clang-tidy (.clang-tidy) over the host code of src/ and app/, with the compile commands of
# $(BUILD) less GCC's precompiled header (tests/tools/tidy_commands.py); a finding fails it
# (WarningsAsErrors). The checks and why some are off: .clang-tidy. CI runs it (.ci/run) as a step
# of its own, not inside `make test`: about 10 s of CPU a file, some 6 minutes for the 74 files on
# two cores, which would take `make test` past its 20 minutes.
tidy: deps build
	/usr/bin/python3 tests/tools/tidy_commands.py $(BUILD) $(BUILD)/tidy
	run-clang-tidy -quiet -j $(JOBS) -p $(BUILD)/tidy '^$(CURDIR)/(src|app)/'

# The tools of `make tidy` and `make format-check` (Debian's LLVM 14, as clang above).
DEB_PACKAGES += clang-tidy clang-format

clean:
	rm -rf $(BUILD) $(BENCH_BUILD) $(ASAN_BUILD) $(FUZZ_BUILD)

# The cluster recipes' tests (tests/cluster, run by ctest): a one-node Slurm with its munge, and
# GNU parallel.
DEB_PACKAGES += slurm-wlm munge parallel

# The Python module (python/, tests/python, docs/PYTHON.md): pybind11 and numpy for the module,
# pytest for its tests, Jupyter's nbconvert, nbclient and kernel with matplotlib for the notebook
# test, venv, pip, setuptools and wheel for the install test, numpydoc and mypy for the docstring
# and typing tests. All for Debian's /usr/bin/python3.
DEB_PACKAGES += pybind11-dev python3-pybind11 python3-dev python3-numpy python3-pytest jupyter-nbconvert \
                python3-nbclient python3-ipykernel python3-matplotlib python3-venv python3-pip \
                python3-setuptools python3-wheel python3-numpydoc python3-mypy

# The report's browser test (tests/browser, run by ctest): Debian's Chromium, and playwright-core
# from npm. Node.js 20+ with its npm must be on the machine already (here it does not come from
# Debian, whose npm package would conflict with it), so it is checked, not installed.
DEB_PACKAGES += chromium
BROWSER_TEST := tests/browser

.PHONY: browser-deps
browser-deps: deps $(BROWSER_TEST)/node_modules/.package-lock.json

# npm ci only when package.json or the lockfile is newer than what node_modules holds.
$(BROWSER_TEST)/node_modules/.package-lock.json: $(BROWSER_TEST)/package.json $(BROWSER_TEST)/package-lock.json
	@command -v npm >/dev/null 2>&1 && node -e 'process.exit(+process.versions.node.split(".")[0] >= 20 ? 0 : 1)' || \
	  { echo "make: Node.js 20 or later with npm is needed for tests/browser (the report's browser test)" >&2; exit 1; }
	cd $(BROWSER_TEST) && npm ci --no-audit --no-fund
	@touch $@

test: browser-deps
