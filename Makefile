# The two commands a newcomer needs: `make run` and `make test`. Both do all set-up first.
BUILD   ?= build
MINIMAL ?= $(BUILD)-minimal
JOBS    ?= $(shell nproc)
# Warnings are errors here (developers and CI); a plain `cmake` from a release does not do that.
CONFIGURE = -G Ninja -DCMAKE_BUILD_TYPE=Release -DIRD_BUILD_TESTS=ON -DIRD_BUILD_EXAMPLES=ON -DIRD_WERROR=ON

.PHONY: setup build run demo test test-full test-minimal sanitize tsan fuzz install bench clean

setup:
	@scripts/setup.sh

$(BUILD)/build.ninja: | setup
	cmake -S . -B $(BUILD) $(CONFIGURE)

build: setup $(BUILD)/build.ninja
	cmake --build $(BUILD) -j $(JOBS)

# The studio on the bundled projects (grid training set, 3 arm scenes); it prints its URL.
run: build
	$(BUILD)/apps/ird studio

# The paper's grid study with simulated designers: the Boltzmann demo (about 2 s), then the
# main simulated study, slider and Boltzmann designers (docs/studies.md; report in
# results/study/report.md). The study folder is emptied first: a resumed study would reuse
# cells computed by an older build.
demo: build
	$(BUILD)/apps/ird demo --out-dir results
	rm -rf results/study
	$(BUILD)/apps/ird study --config examples/studies/main.json --out-dir results/study

# Everything: the full build's tests (g++; with the install + find_package consumer test and the
# browser tests), then the sanitizer suite (`sanitize`: the C++-only configuration built with
# clang, -Werror, ASan + UBSan, and each fuzzer for FUZZ_SECONDS, 10 here), then the threaded
# tests under TSan; last, the g++ and the clang build must draw the same random environments for
# the same seed (issue 15, finding 6). The sanitizer build is the clang and C++-only check that
# `test-minimal` (still a target) was; CI's budget: docs/robustness.md, "What runs where".
test: FUZZ_SECONDS = 10
test: test-full sanitize tsan
	scripts/compare_builds.sh $(BUILD)/apps/ird $(SANITIZE)/apps/ird

# The benchmarks are compiled here too (not run: that is `make bench`), so that they cannot rot
# unseen (studio_load_bench once did not compile for several sessions); `make run` skips them.
test-full: build
	cmake -S . -B $(BUILD) -DIRD_BUILD_BENCHMARKS=ON
	cmake --build $(BUILD) -j $(JOBS)
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

# What a C++-only contributor builds: without Ipopt, without MPI, without the web front end (no
# Node.js) and without the Python module, and its C++ tests (docs/install.md, "Options"), built with clang so a second compiler is
# checked; `make sanitize` below is the same configuration under ASan + UBSan.
MINIMAL_CXX ?= clang++
test-minimal: setup
	cmake -S . -B $(MINIMAL) $(CONFIGURE) -DCMAKE_CXX_COMPILER=$(MINIMAL_CXX) -DIRD_WITH_IPOPT=OFF -DIRD_WITH_MPI=OFF -DIRD_BUILD_WEB=OFF -DIRD_BUILD_PYTHON=OFF
	cmake --build $(MINIMAL) -j $(JOBS)
	cd $(MINIMAL) && ctest --output-on-failure -j $(JOBS)

# Robustness (docs/robustness.md). The clang build of the C++-only configuration with
# AddressSanitizer + UndefinedBehaviorSanitizer and the libFuzzer harnesses: every test but the
# install test (its consumer is not built with the sanitizers) and the soak (its memory bounds
# are for the real server, not one with ASan's shadow memory and quarantine), and each fuzzer
# for FUZZ_SECONDS (CTest label `fuzz`). A sanitizer report fails its test.
SANITIZE ?= $(BUILD)-sanitize
TSAN     ?= $(BUILD)-tsan
FUZZ_SECONDS ?= 30
CLANG_CONFIGURE = $(CONFIGURE) -DCMAKE_CXX_COMPILER=clang++ -DIRD_WITH_IPOPT=OFF -DIRD_WITH_MPI=OFF -DIRD_BUILD_WEB=OFF -DIRD_BUILD_PYTHON=OFF
SANITIZER_ENV = ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1 \
                UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
                TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1
sanitize: setup
	cmake -S . -B $(SANITIZE) $(CLANG_CONFIGURE) -DIRD_SANITIZE=address,undefined -DIRD_BUILD_FUZZERS=ON \
	  -DIRD_FUZZ_SECONDS=$(FUZZ_SECONDS)
	cmake --build $(SANITIZE) -j $(JOBS)
	cd $(SANITIZE) && $(SANITIZER_ENV) ctest --output-on-failure -j $(JOBS) -LE "install|soak"

# The threaded tests (proxy tables, chains, the studio's server, jobs and study routes) under
# ThreadSanitizer, in the clang C++-only configuration.
TSAN_TESTS = test_core test_inference test_studio test_study
tsan: setup
	cmake -S . -B $(TSAN) $(CLANG_CONFIGURE) -DIRD_SANITIZE=thread
	cmake --build $(TSAN) -j $(JOBS) --target $(TSAN_TESTS) ird_cli
	cd $(TSAN) && for t in $(TSAN_TESTS); do \
	  $(SANITIZER_ENV) IRD_CACHE_DIR=$$PWD/test-cache tests/$$t --gtest_brief=1 || exit 1; done

# Longer fuzzing in the sanitizer build: FUZZ_SECONDS (default here 600) per harness, in turn.
fuzz: FUZZ_SECONDS = 600
fuzz: setup
	cmake -S . -B $(SANITIZE) $(CLANG_CONFIGURE) -DIRD_SANITIZE=address,undefined -DIRD_BUILD_FUZZERS=ON
	cmake --build $(SANITIZE) -j $(JOBS)
	cd $(SANITIZE) && ctest -R fuzz_seed_corpus
	for f in $(SANITIZE)/fuzz/fuzz_*; do \
	  fuzz/run_fuzzer.sh $$f $(SANITIZE)/fuzz-corpus $(SANITIZE)/fuzz-artifacts $(FUZZ_SECONDS) || exit 1; done

# Installs the library, headers, `ird` and its data under PREFIX (default /usr/local).
PREFIX ?= /usr/local
install: build
	cmake --install $(BUILD) --prefix $(PREFIX)

bench: setup
	cmake -S . -B $(BUILD)-bench -G Ninja -DCMAKE_BUILD_TYPE=Release -DIRD_BUILD_BENCHMARKS=ON -DIRD_BUILD_TESTS=OFF
	cmake --build $(BUILD)-bench -j $(JOBS)
	$(BUILD)-bench/bench/ird_bench --benchmark_min_time=0.2

clean:
	rm -rf $(BUILD) $(MINIMAL) $(BUILD)-bench $(SANITIZE) $(TSAN)
