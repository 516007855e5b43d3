# amlfc: the two commands of the README are `make demo` and `make test`.
# Every target first installs the Debian packages the build needs (skipping what is present).

BUILD      ?= build
BENCH_BUILD ?= build-bench
JOBS       ?= $(shell nproc 2>/dev/null || echo 2)
AMLFC      := $(BUILD)/amlfc

# What the build, the tests (fuzzylite as oracle, the Cortex-M4F image and its run in QEMU) and
# the benchmarks need, by Debian package name.
DEB_PACKAGES := cmake make g++ libgtest-dev libgmock-dev libbenchmark-dev libcli11-dev \
                libfuzzylite-dev libtomlplusplus-dev libeigen3-dev nlohmann-json3-dev \
                gcc-arm-none-eabi libnewlib-arm-none-eabi libstdc++-arm-none-eabi-newlib \
                qemu-system-arm

SUDO := $(shell [ "$$(id -u)" = 0 ] || echo sudo)

.PHONY: all deps build demo test bench format clean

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

# The main job. Until the simulator exists: the default controller's U over a grid of inputs.
demo: build
	$(AMLFC) demo

test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

bench: deps
	cmake -S . -B $(BENCH_BUILD) -DCMAKE_BUILD_TYPE=Release -DAMLFC_BUILD_TESTS=OFF -DAMLFC_BUILD_BENCH=ON
	cmake --build $(BENCH_BUILD) -j $(JOBS)
	$(BENCH_BUILD)/bench/amlfc_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

format:
	clang-format -i $$(git ls-files '*.hpp' '*.cpp')

clean:
	rm -rf $(BUILD) $(BENCH_BUILD)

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
