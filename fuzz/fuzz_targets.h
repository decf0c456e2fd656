// The fuzz targets: one function per parser (or parser + builder), each taking arbitrary bytes.
//
// They are plain functions so that two programs share them: the libFuzzer executables
// (fuzz/libfuzzer_main.cpp, built with clang and -fsanitize=fuzzer,address,undefined when
// MOGRA_FUZZ=ON; `make fuzz`) and the regression test (tests/fuzz), which feeds every input kept
// under tests/fuzz/<target>/ and the seed files through the same functions in the ordinary build
// and under ASan. Besides not crashing, a target checks what must hold for any input it accepts
// (a BVH that reads strictly reads leniently without warnings; a derived string parses; a label
// track written back reads back the same) and aborts when it does not.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

namespace mogra {
struct Take;
}

namespace mogra::fuzz {

int Bvh(const uint8_t* data, size_t size);  // ParseBvh strict and lenient, BuildTakes, WriteBvh
int Grammar(const uint8_t* data,
            size_t size);  // ParseGrammar, Grammar::Build, determinism, Earley, derivation
int Diagram(const uint8_t* data, size_t size);  // ParseDiagram, CompileDiagram on basketball.mg
int LabelTrack(const uint8_t* data,
               size_t size);  // ParseLabelTrack in CSV, JSON rows and BABEL; write-back
int Weights(const uint8_t* data,
            size_t size);  // ParseSynthesisWeights; SynthesisWeightsJson round trip
int Api(const uint8_t* data, size_t size);  // the annotator's write routes on loopback
int TakeFile(const uint8_t* data,
             size_t size);  // a take file (either layout): info, frame reads, re-encode
int Gltf(const uint8_t* data, size_t size);  // ImportGltf (.glb or .gltf); the takes as BVH
int Fbx(const uint8_t* data, size_t size);   // ImportFbx through assimp; the takes as BVH

struct Target {
  std::string_view name;  // also the folder of its regression inputs and seeds
  int (*run)(const uint8_t* data, size_t size);
};
std::span<const Target> Targets();

// The checks every imported take passes (gltf_fuzz.cpp): motion and skeleton agree, and the
// take written as BVH reads back with the same frames and channels.
void CheckImportedTake(const Take& take);

// Aborts with a message (a finding) when `condition` does not hold.
void Check(bool condition, const char* what);

}  // namespace mogra::fuzz
