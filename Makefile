# The two commands of the README:
#   make demo   system packages, build, install into .venv, run the main job
#   make test   build and run ctest (GoogleTest + pytest + the C++ example)
# For CI and developers:
#   make test-sanitize   the same ctest suite, built with AddressSanitizer +
#                        UndefinedBehaviorSanitizer in build-sanitize/
# and the Debian packages:
#   make deb        dpkg-buildpackage into build/deb/
#   make deb-test   build, install, build the C++ example against /usr, import
#                   with /usr/bin/python3 and run the pytest suite there
# and the bounded fuzz run:
#   make fuzz       build fuzz/ with clang + libFuzzer + ASan/UBSan in build-fuzz/,
#                   seed it with one archive of every class, fuzz for
#                   FUZZ_SECONDS; fails on any finding
#   make test-sanitize-cpp  every GoogleTest suite against the same ASan + UBSan
#                   library (build-fuzz/)
#   make test-sanitize-properties  the property tests through that library's
#                   bindings: with the one above, the part of make
#                   test-sanitize that fits in CI
SHELL := /bin/bash
PYTHON ?= python3
VENV := .venv
VPY := $(VENV)/bin/python
BUILD := build
SANITIZE_BUILD := build-sanitize
# ccache when it is there: the sanitizer build is a second full build.
LAUNCHER := $(if $(shell command -v ccache),-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
JOBS ?= 2
DEMO_RUN := tracking --preset sim1
DEMO_OUT := results/demo

FUZZ_BUILD := build-fuzz
FUZZ_SECONDS ?= 60

.PHONY: all demo test deps venv configure build deb deb-test fuzz clean
.PHONY: test-sanitize test-sanitize-cpp test-sanitize-properties fuzz-and-properties

all: build

deps:
	@scripts/install-system-deps.sh

# The development environment: a venv inside the checkout, nothing system-wide.
$(VENV)/.stamp: pyproject.toml scripts/venv_requirements.py | deps
	$(PYTHON) -m venv $(VENV)
	$(VPY) -m pip install -q --upgrade pip
	$(VPY) -m pip install -q $$($(PYTHON) scripts/venv_requirements.py)
	touch $@
venv: $(VENV)/.stamp

$(BUILD)/CMakeCache.txt: $(VENV)/.stamp
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release \
	  -DMYOCTL_BUILD_PYTHON=ON -DMYOCTL_BUILD_TESTS=ON -DMYOCTL_BUILD_EXAMPLES=ON \
	  -DPython_EXECUTABLE=$(abspath $(VPY)) \
	  -Dpybind11_DIR=$$($(VPY) -m pybind11 --cmakedir)
configure: $(BUILD)/CMakeCache.txt

build: configure
	cmake --build $(BUILD) -j$(JOBS)

test: build
	cd $(BUILD) && ctest --output-on-failure -j$(JOBS)

# Debug (Eigen's own index checks stay on) at -O1 (cmake/sanitizers.cmake).
$(SANITIZE_BUILD)/CMakeCache.txt: $(VENV)/.stamp
	cmake -S . -B $(SANITIZE_BUILD) -DCMAKE_BUILD_TYPE=Debug -DMYOCTL_SANITIZE=ON \
	  -DMYOCTL_BUILD_PYTHON=ON -DMYOCTL_BUILD_TESTS=ON -DMYOCTL_BUILD_EXAMPLES=ON \
	  -DPython_EXECUTABLE=$(abspath $(VPY)) \
	  -Dpybind11_DIR=$$($(VPY) -m pybind11 --cmakedir) $(LAUNCHER)

test-sanitize: $(SANITIZE_BUILD)/CMakeCache.txt
	cmake --build $(SANITIZE_BUILD) -j$(JOBS)
	cd $(SANITIZE_BUILD) && ctest --output-on-failure -j$(JOBS)

demo: venv
	$(VPY) -m pip install -q --no-build-isolation .
	$(VENV)/bin/myoctl run $(DEMO_RUN) --out $(DEMO_OUT)
	@echo "demo: result.json, config.toml and the figures are in $(abspath $(DEMO_OUT)); myoctl run tracking --help lists the settings"
	@echo "demo: the Python package is in $(abspath $(VENV)); try: $(VENV)/bin/myoctl list"

# Builds from a copy of the tracked files so the packages land in build/deb/.
# DEB_OPTIONS adds to DEB_BUILD_OPTIONS, e.g. noddebs (CI: no -dbgsym package,
# whose xz compression alone is about 45 s here).
# DEB_NO_DEBUG_INFO=1 compiles without -g (CI: gcc generates the same code
# with and without -g, and debug information made the bindings compile about
# 45 % slower here; the packages built for release keep it).
DEB_OPTIONS ?=
DEB_NO_DEBUG_INFO ?=
DEB_FLAGS_ENV := $(if $(DEB_NO_DEBUG_INFO),DEB_CFLAGS_APPEND=-g0 DEB_CXXFLAGS_APPEND=-g0)
deb: deps
	rm -rf $(BUILD)/deb && mkdir -p $(BUILD)/deb/myoctl
	git ls-files -z | xargs -0 cp --parents -t $(BUILD)/deb/myoctl
	cd $(BUILD)/deb/myoctl && $(DEB_FLAGS_ENV) DEB_BUILD_OPTIONS="parallel=$(JOBS) $(DEB_OPTIONS)" dpkg-buildpackage -us -uc -b
	lintian --fail-on error $(BUILD)/deb/*.changes

deb-test: deb
	scripts/deb-test.sh $(BUILD)/deb

# The corpus in $(FUZZ_BUILD)/fuzz/corpus grows across runs; the seeds are
# rewritten each time (current format). A finding leaves its input in
# $(FUZZ_BUILD)/fuzz/ (crash-*, leak-*, oom-*, timeout-*) and fails the target.
# The same build holds the sanitized bindings (MYOCTL_FUZZ_PYTHON).
$(FUZZ_BUILD)/CMakeCache.txt: $(VENV)/.stamp | deps
	cmake -S . -B $(FUZZ_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo \
	  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DMYOCTL_BUILD_FUZZERS=ON \
	  -DMYOCTL_FUZZ_PYTHON=ON -DPython_EXECUTABLE=$(abspath $(VPY)) \
	  -Dpybind11_DIR=$$($(VPY) -m pybind11 --cmakedir)

FUZZ_TARGETS := fuzz_archive_load fuzz_archive_seeds
FUZZ_RUN = rm -rf $(FUZZ_BUILD)/fuzz/seeds && mkdir -p $(FUZZ_BUILD)/fuzz/corpus \
	&& $(FUZZ_BUILD)/fuzz/fuzz_archive_seeds $(FUZZ_BUILD)/fuzz/seeds \
	&& $(FUZZ_BUILD)/fuzz/fuzz_archive_load -max_total_time=$(FUZZ_SECONDS) -timeout=10 -rss_limit_mb=2560 \
	  -print_final_stats=1 -artifact_prefix=$(FUZZ_BUILD)/fuzz/ $(FUZZ_BUILD)/fuzz/corpus $(FUZZ_BUILD)/fuzz/seeds
fuzz: deps $(FUZZ_BUILD)/CMakeCache.txt
	cmake --build $(FUZZ_BUILD) -j$(JOBS) --target $(FUZZ_TARGETS)
	$(FUZZ_RUN)

# JOBS shards of the one binary in parallel (gtest sharding); each shard's
# log is printed when it fails. Five long numerical checks are left to
# `make test` (and to `make test-sanitize`, which runs everything): under the
# sanitizers they took 181 s, 86 s, 62 s, 23 s and 20 s here, and the code
# they drive (IncrementalGP's update paths, the Arnoldi iteration, the
# reservoir's scaling, PCESN's PCA layer, the warm-up fit of every registered
# learner) runs in the suite's shorter tests as well. The last two were in one
# shard, 114 s against the other's 67 s. The GL backend tests need a process
# that has not rendered yet (one backend per process, vision/gl_context.h):
# they run after the shards, each in a process of its own, and must not skip.
SANITIZE_CPP_SKIP := IncrementalGP.MatchesExactGPAfterTwentyThousandUpdatesAtFiveHundredPoints:$\
  SpectralRadius.ArnoldiMatchesDenseEigenvaluesOnVariedMatrices:$\
  EchoStateNetwork.ReservoirHasTheRequestedSpectralRadius:$\
  PCESN.PcaLayerLowersTheOnlineErrorOnCorrelatedInputs:$\
  WarmupTuning.TunedDefaultsBeatUnitDefaultsOnAStreamWhereTheKernelMatters
SANITIZE_CPP_OWN_PROCESS := VisionOffscreenRenderer.EglAndOsMesaGiveTheSameImage:$\
  VisionOffscreenRenderer.NoBackendErrorNamesEveryBackendTried:$\
  VisionOffscreenRenderer.ASecondBackendInOneProcessIsRefusedClearly
SANITIZED_TESTS = MYOCTL_MODELS_DIR=$(CURDIR)/models $(FUZZ_BUILD)/fuzz/myoctl_sanitized_tests --gtest_brief=1
test-sanitize-cpp: deps $(FUZZ_BUILD)/CMakeCache.txt
	cmake --build $(FUZZ_BUILD) -j$(JOBS) --target myoctl_sanitized_tests
	@rc=0; pids=(); for i in $$(seq 0 $$(($(JOBS) - 1))); do \
	  GTEST_TOTAL_SHARDS=$(JOBS) GTEST_SHARD_INDEX=$$i $(SANITIZED_TESTS) \
	    --gtest_filter=-$(SANITIZE_CPP_SKIP):$(SANITIZE_CPP_OWN_PROCESS) \
	    > $(FUZZ_BUILD)/sanitized_shard$$i.log 2>&1 & pids+=($$!); done; \
	for i in $${!pids[@]}; do \
	  if wait $${pids[$$i]}; then echo "shard $$i: $$(grep -h 'PASSED' $(FUZZ_BUILD)/sanitized_shard$$i.log)"; \
	  else rc=1; cat $(FUZZ_BUILD)/sanitized_shard$$i.log; fi; done; \
	for t in $$(echo '$(SANITIZE_CPP_OWN_PROCESS)' | tr ':' ' '); do \
	  if $(SANITIZED_TESTS) --gtest_filter=$$t > $(FUZZ_BUILD)/sanitized_own.log 2>&1 \
	     && ! grep -q 'Skipped' $(FUZZ_BUILD)/sanitized_own.log; then echo "$$t: passed in its own process"; \
	  else rc=1; cat $(FUZZ_BUILD)/sanitized_own.log; fi; done; \
	exit $$rc

# The property-based tests (tests/python/test_properties.py: every bound entry
# point, 25 examples each) through the same library's bindings, in an
# unsanitized CPython that preloads clang's ASan runtime
# ($(FUZZ_BUILD)/sanitized_python.env, written by fuzz/CMakeLists.txt).
SANITIZED_PROPERTIES_RUN = env $$(cat $(FUZZ_BUILD)/sanitized_python.env) \
	$(VPY) -m pytest -q -p no:cacheprovider tests/python/test_properties.py
test-sanitize-properties: $(FUZZ_BUILD)/CMakeCache.txt
	cmake --build $(FUZZ_BUILD) -j$(JOBS) --target myoctl_sanitized_core
	$(SANITIZED_PROPERTIES_RUN)

# CI: the two above after one build, side by side (the fuzzer and the
# property tests' children each keep one core busy); the fuzzer's output is
# kept in $(FUZZ_BUILD)/fuzz.log and printed after. Fails when either does.
fuzz-and-properties: deps $(FUZZ_BUILD)/CMakeCache.txt
	cmake --build $(FUZZ_BUILD) -j$(JOBS) --target myoctl_sanitized_core $(FUZZ_TARGETS)
	@($(FUZZ_RUN)) > $(FUZZ_BUILD)/fuzz.log 2>&1 & fuzz=$$!; \
	$(SANITIZED_PROPERTIES_RUN); properties=$$?; \
	wait $$fuzz; fuzzed=$$?; echo "--- make fuzz (exit status $$fuzzed):"; cat $(FUZZ_BUILD)/fuzz.log; \
	[ $$properties -eq 0 ] && [ $$fuzzed -eq 0 ]

clean:
	rm -rf $(BUILD) $(FUZZ_BUILD) $(SANITIZE_BUILD) $(VENV) results
