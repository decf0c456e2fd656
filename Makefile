# mogra — the two set-up commands:
#   make demo   install what is missing, build Release, run the main flow on the sample corpus
#   make test   install what is missing, build, run every test through CTest
#
# Variables: MOGRA_SAMPLES (sample corpus, default ../shared/mocap), BUILD_DIR, JOBS.
# In CI (CI=true) warnings are errors.

BUILD_DIR     ?= build/release
ASAN_DIR      ?= build/asan
FUZZ_DIR      ?= build/fuzz
# Seconds per fuzz target: `make fuzz` (long runs), and the short run that `make test` makes.
FUZZ_SECONDS  ?= 300
FUZZ_TEST_SECONDS ?= 20
JOBS          ?= $(shell nproc)
MOGRA_SAMPLES ?= $(abspath ../shared/mocap)
WERROR        ?= $(if $(CI),ON,OFF)
CMAKE_FLAGS   ?=
# ccache, when the machine has it, makes rebuilds in several clones cheap; CI has none.
CCACHE        := $(shell command -v ccache 2>/dev/null)
ifneq ($(CCACHE),)
CMAKE_FLAGS   += -DCMAKE_CXX_COMPILER_LAUNCHER=$(CCACHE) -DCMAKE_C_COMPILER_LAUNCHER=$(CCACHE)
endif

export MOGRA_SAMPLES

.PHONY: all deps test-deps configure build demo test ctest-and-tidy python test-sanitize test-asan fuzz-build fuzz soak bench format format-check tidy analyze clean annotate board

all: build

deps:
	@scripts/install-deps.sh

test-deps:
	@scripts/install-deps.sh --test

configure:
	@cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=Release -DMOGRA_WERROR=$(WERROR) \
	  -DMOGRA_SAMPLES=$(MOGRA_SAMPLES) $(CMAKE_FLAGS) > $(BUILD_DIR).configure.log 2>&1 || \
	  { mkdir -p $(dir $(BUILD_DIR)); cat $(BUILD_DIR).configure.log; exit 1; }

build: deps
	@mkdir -p $(dir $(BUILD_DIR))
	@$(MAKE) --no-print-directory configure
	@cmake --build $(BUILD_DIR) -j $(JOBS)

# The Python module in a venv: `make python`, then `. .venv/bin/activate` and `import mogra`.
# The venv sees Debian's numpy (--system-site-packages); a .pth file puts the module built in
# $(BUILD_DIR)/python on its path, so a rebuild is what the venv imports.
VENV ?= .venv
python:
	@scripts/install-deps.sh --python
	@mkdir -p $(dir $(BUILD_DIR))
	@$(MAKE) --no-print-directory configure
	@cmake --build $(BUILD_DIR) -j $(JOBS) --target mogra_python mogra
	@/usr/bin/python3 -m venv --system-site-packages $(VENV)
	@$(VENV)/bin/python -c 'import site, sys; open(site.getsitepackages()[0] + "/mogra.pth", "w").write(sys.argv[1] + "\n")' $(abspath $(BUILD_DIR))/python
	@$(VENV)/bin/python -c 'import mogra, sys; print("python: mogra importable in $(VENV) (Python %d.%d): . $(VENV)/bin/activate" % sys.version_info[:2])'

demo: build
	@MOGRA=$(BUILD_DIR)/bin/mogra scripts/demo.sh

# Every check, in the order that fails fastest: style, the GCC Release build and all its tests,
# static analysis, then the clang sanitizer build (the unit tests under ASan + UBSan, and a short
# run of every fuzz target). CI runs exactly this (.ci/run) in 90 minutes on 2 cores; the time of
# each pass is in docs/tooling.md.
test: test-deps
	@$(MAKE) --no-print-directory format-check
	@mkdir -p $(dir $(BUILD_DIR))
	@$(MAKE) --no-print-directory configure
	@cmake --build $(BUILD_DIR) -j $(JOBS)
	@$(MAKE) --no-print-directory ctest-and-tidy
	@$(MAKE) --no-print-directory test-sanitize
	@$(MAKE) --no-print-directory fuzz FUZZ_SECONDS=$(FUZZ_TEST_SECONDS)

# The Release build's tests, and clang-tidy beside them at the lowest priority: many tests wait
# on a browser, a server or a child process, and tidy takes the cores they leave idle, so the two
# together take little longer than the tests alone. Both run to the end; either failing fails it.
ctest-and-tidy:
	@nice -n 19 $(MAKE) --no-print-directory tidy > $(BUILD_DIR)/tidy.log 2>&1 & tidy=$$!; \
	  (cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS) --timeout 900); tests=$$?; \
	  wait $$tidy; tidied=$$?; cat $(BUILD_DIR)/tidy.log; \
	  test $$tests -eq 0 && test $$tidied -eq 0

# The unit tests (ctest -L unit: the parsers, the storage layer, the CLI's scripted sessions...)
# under clang's AddressSanitizer + UndefinedBehaviorSanitizer, in the fuzz build: one sanitizer
# build serves both, so CI compiles the project twice (GCC Release, clang sanitizers), not three
# times.
test-sanitize: fuzz-build
	@cd $(FUZZ_DIR) && ASAN_OPTIONS=$${ASAN_OPTIONS:-detect_leaks=1} \
	  UBSAN_OPTIONS=$${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1} \
	  ctest --output-on-failure -j $(JOBS) -L unit --timeout 900

# The same unit tests under GCC's sanitizers, in a build of its own (not part of `make test`, whose
# sanitizer pass is clang's, above): for a sanitizer finding that only GCC's instrumentation shows.
test-asan:
	@cmake -S . -B $(ASAN_DIR) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DMOGRA_SANITIZE=ON -DMOGRA_BUILD_BENCH=OFF \
	  -DMOGRA_WERROR=$(WERROR) -DMOGRA_SAMPLES=$(MOGRA_SAMPLES) $(CMAKE_FLAGS) > $(ASAN_DIR).configure.log 2>&1 || \
	  { cat $(ASAN_DIR).configure.log; exit 1; }
	@cmake --build $(ASAN_DIR) -j $(JOBS)
	@cd $(ASAN_DIR) && ctest --output-on-failure -j $(JOBS) -L unit --timeout 900

# The clang build with ASan + UBSan and libFuzzer's coverage instrumentation: the libFuzzer
# targets (fuzz/), the unit tests that test-sanitize runs, and the project's second compiler:
# every library, the `mogra` CLI and the tests are compiled by clang with the same warnings
# (errors in CI) as the GCC build. -O1 with line tables only: ASan's recommended level, and stacks
# with file:line, at about half the compile time of -O2 -g. `make fuzz` runs each target for
# FUZZ_SECONDS (one at a time; FUZZ_NICE=19 for low priority); any crash, hang or failed check
# fails it (scripts/fuzz.sh says where the input is).
SANITIZE_FLAGS := -O1 -gline-tables-only -DNDEBUG
fuzz-build: test-deps
	@cmake -S . -B $(FUZZ_DIR) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang \
	  -DCMAKE_CXX_COMPILER=clang++ -DMOGRA_FUZZ=ON -DMOGRA_BUILD_TESTS=ON -DMOGRA_BUILD_BENCH=OFF \
	  "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=$(SANITIZE_FLAGS)" "-DCMAKE_C_FLAGS_RELWITHDEBINFO=$(SANITIZE_FLAGS)" \
	  -DMOGRA_WERROR=$(WERROR) -DMOGRA_SAMPLES=$(MOGRA_SAMPLES) $(CMAKE_FLAGS) > $(FUZZ_DIR).configure.log 2>&1 || \
	  { mkdir -p $(dir $(FUZZ_DIR)); cat $(FUZZ_DIR).configure.log; exit 1; }
	@cmake --build $(FUZZ_DIR) -j $(JOBS)

fuzz: fuzz-build
	@FUZZ_SECONDS=$(FUZZ_SECONDS) scripts/fuzz.sh $(FUZZ_DIR)

# The annotator under load for a minute (16 clients on loopback; tests/annotate_server/load_test.cpp):
# throughput, p50/p99 latency and the server's memory are printed.
soak: build
	@cmake --build $(BUILD_DIR) -j $(JOBS) --target annotate_load_test
	@MOGRA_LOAD_SECONDS=$${MOGRA_LOAD_SECONDS:-60} MOGRA_BIN=$(abspath $(BUILD_DIR))/bin/mogra \
	  $(BUILD_DIR)/bin/annotate_load_test --gtest_filter='AnnotatorLoad.ConcurrentClients*'

# The annotator on the demo database (make demo first): http://127.0.0.1:8080/. The demo's takes
# are locomotion, labelled by `mogra segment`: the locomotion grammar has those labels.
annotate: build
	@$(BUILD_DIR)/bin/mogra --db demo.mogra annotate --grammar grammars/locomotion.mg

# The tactics board on the demo's curated library (make demo first): http://127.0.0.1:8080/board.html
board: build
	@echo "tactics board: http://127.0.0.1:8080/board.html"
	@$(BUILD_DIR)/bin/mogra --db demo-out/basketball.mogra annotate

bench: build
	@$(BUILD_DIR)/bin/mogra_bench_import --samples $(MOGRA_SAMPLES)

# Style and static analysis, both run by `make test`: .clang-format over every C++ file, and
# .clang-tidy (its checks and the reasons for the narrowed ones are in the file) over every
# non-test source, on the Release build's compile_commands.json. Any finding fails.
format:
	@git ls-files '*.cpp' '*.h' | xargs clang-format -i

format-check:
	@git ls-files '*.cpp' '*.h' | xargs clang-format --dry-run --Werror && echo "format-check: clean"

# Two files are left out. fuzz/libfuzzer_main.cpp: only the clang fuzz build compiles it, once per
# target with -DMOGRA_FUZZ_TARGET=<function>, and it is the three-line libFuzzer entry point.
# synth/png.cpp: it compiles Debian's stb_image_write (static functions, so that nothing clashes
# with tinygltf's copy) around a ten-line wrapper; the analyzer reports malloc(0) inside stb on
# every path where it cannot prove width * 3 != 0, which EncodePngRgb8 ensures before calling it.
#
# `make tidy` runs every check of .clang-tidy on every file, except clang's static analyzer
# (clang-analyzer-*), which it runs on the folders of ANALYZE_DIRS only: the parsers and the
# storage layer, which read untrusted bytes. The analyzer is two thirds of tidy's CPU (about 14 s
# of a file's 19 s), so on every file it alone would take CI half an hour of its two cores.
# `make analyze` runs it on every file (docs/tooling.md).
TIDY_FILES   = git ls-files '*.cpp' | grep -v -e '^tests/' -e '^fuzz/libfuzzer_main.cpp$$' -e '^synth/png.cpp$$'
ANALYZE_DIRS ?= core body importers db
ANALYZED     = grep $(foreach dir,$(ANALYZE_DIRS),-e '^$(dir)/')
CLANG_TIDY   = xargs -r -P $(JOBS) -n 6 clang-tidy -p $(BUILD_DIR) --quiet --extra-arg=-Wno-unknown-warning-option
tidy:
	@$(TIDY_FILES) | $(ANALYZED) | $(CLANG_TIDY) 2>/dev/null && \
	  $(TIDY_FILES) | $(ANALYZED) -v | $(CLANG_TIDY) '--checks=-clang-analyzer-*' 2>/dev/null && \
	  echo "tidy: no findings (clang-analyzer on $(ANALYZE_DIRS))"

analyze:
	@$(TIDY_FILES) | $(CLANG_TIDY) '--checks=-*,clang-analyzer-*' 2>/dev/null && echo "analyze: no findings"

clean:
	rm -rf build demo.mogra demo-out
