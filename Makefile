# mogra — the two set-up commands:
#   make demo   install what is missing, build Release, run the main flow on the sample corpus
#   make test   install what is missing, build, run every test through CTest
#
# Variables: MOGRA_SAMPLES (sample corpus, default ../shared/mocap), BUILD_DIR, JOBS.
# In CI (CI=true) warnings are errors.

BUILD_DIR     ?= build/release
ASAN_DIR      ?= build/asan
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

.PHONY: all deps test-deps configure build demo test test-asan bench format clean annotate board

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

demo: build
	@MOGRA=$(BUILD_DIR)/bin/mogra scripts/demo.sh

test: test-deps
	@mkdir -p $(dir $(BUILD_DIR))
	@$(MAKE) --no-print-directory configure
	@cmake --build $(BUILD_DIR) -j $(JOBS)
	@cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS) --timeout 900
	@$(MAKE) --no-print-directory test-asan

# The parsers and the storage layer again under AddressSanitizer + UndefinedBehaviorSanitizer.
test-asan:
	@cmake -S . -B $(ASAN_DIR) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DMOGRA_SANITIZE=ON -DMOGRA_BUILD_BENCH=OFF \
	  -DMOGRA_WERROR=$(WERROR) -DMOGRA_SAMPLES=$(MOGRA_SAMPLES) $(CMAKE_FLAGS) > $(ASAN_DIR).configure.log 2>&1 || \
	  { cat $(ASAN_DIR).configure.log; exit 1; }
	@cmake --build $(ASAN_DIR) -j $(JOBS)
	@cd $(ASAN_DIR) && ctest --output-on-failure -j $(JOBS) -L unit --timeout 900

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

format:
	@git ls-files '*.cpp' '*.h' | xargs clang-format -i

clean:
	rm -rf build demo.mogra demo-out
