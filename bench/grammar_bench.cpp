// mogra_bench_grammar: speed of the grammar engine on grammars/basketball.mg (issue 4).
//
//   suggest     EarleyParser::Suggest on 50-symbol prefixes of random SA derivations
//               (target: < 50 µs per call)
//   validate    EarleyParser::Recognize on random derivations of 20-200 symbols, 1M+ symbols in
//               all (target: >= 1M symbols/s)
//   long take   one string of 100k symbols (long runs of moves and dribbles: right recursion),
//               with Leo's memo and without it (plain Earley), to show why it is there
//   trees       ParseWithTree (chart without Leo + tree extraction) on the same short strings
//   derive      RandomDeriver::Derive, strings of 1-64 symbols
// Strings come from the grammar itself with a fixed seed, so every run measures the same work.
// Exit codes: 0 measured, 1 error, 2 bad usage.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "bench/bench_support.h"
#include "grammars/derivation.h"
#include "grammars/earley.h"
#include "grammars/mg_reader.h"
#include "grammars/parse_tree.h"

namespace mogra::bench {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

double Median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  return values[values.size() / 2];
}

double Percentile(std::vector<double> values, double p) {
  std::sort(values.begin(), values.end());
  return values[std::min(values.size() - 1, static_cast<size_t>(p * values.size()))];
}

std::vector<std::vector<SymbolId>> RandomStrings(const RandomDeriver& deriver, SymbolId start,
                                                 LengthBounds bounds, size_t total_symbols,
                                                 std::mt19937_64& rng) {
  std::vector<std::vector<SymbolId>> strings;
  size_t total = 0;
  while (total < total_symbols) {
    auto tree = deriver.Derive(start, bounds, rng);
    if (!tree.ok()) break;
    strings.push_back(tree->Leaves());
    total += strings.back().size();
  }
  return strings;
}

int Run(const std::string& grammar_path, size_t validate_symbols, int reps) {
  auto grammar = LoadGrammar(grammar_path);
  if (!grammar.ok()) {
    std::fprintf(stderr, "mogra_bench_grammar: %s\n", grammar.error().message.c_str());
    return 1;
  }
  const Grammar& g = grammar.value();
  const SymbolId sa = g.find_symbol("SA");
  if (sa == kNoSymbol) {
    std::fprintf(stderr, "mogra_bench_grammar: the grammar has no SA start symbol\n");
    return 1;
  }
  std::mt19937_64 rng(2016);
  RandomDeriver deriver(g, 256);
  EarleyParser parser(g);
  std::printf("grammar %s: %u terminals, %u nonterminals, %u productions\n", grammar_path.c_str(),
              g.terminal_count(), g.user_symbol_count() - g.terminal_count(),
              g.user_production_count());

  // suggest: 50-symbol prefixes.
  std::vector<std::vector<SymbolId>> prefixes =
      RandomStrings(deriver, sa, {60, 200}, size_t{1000} * 100, rng);
  for (auto& p : prefixes) p.resize(50);
  std::vector<double> suggest_us;
  size_t suggestions = 0;
  for (int rep = 0; rep < reps; ++rep) {
    for (const auto& prefix : prefixes) {
      auto t0 = Clock::now();
      Suggestion s = parser.Suggest(prefix, sa);
      suggest_us.push_back(Seconds(t0) * 1e6);
      suggestions += s.next.size() + (s.prefix_valid ? 0 : 1000000);
    }
  }
  if (suggestions >= 1000000) {
    std::fprintf(stderr, "mogra_bench_grammar: a derived prefix did not parse (engine bug)\n");
    return 1;
  }
  std::printf("%-34s %10s %10s %10s\n", "", "median", "p99", "calls");
  std::printf("%-34s %8.2f µs %8.2f µs %10zu\n", "suggest (50-symbol prefix)", Median(suggest_us),
              Percentile(suggest_us, 0.99), suggest_us.size());

  // validate: many strings of 20-200 symbols.
  std::vector<std::vector<SymbolId>> strings =
      RandomStrings(deriver, sa, {20, 200}, validate_symbols, rng);
  size_t symbols = 0;
  for (const auto& s : strings) symbols += s.size();
  std::vector<double> rates;
  for (int rep = 0; rep < reps; ++rep) {
    auto t0 = Clock::now();
    size_t valid = 0;
    for (const auto& s : strings) valid += parser.Recognize(s, sa);
    rates.push_back(symbols / Seconds(t0));
    if (valid != strings.size()) {
      std::fprintf(stderr, "mogra_bench_grammar: %zu derived strings did not validate\n",
                   strings.size() - valid);
      return 1;
    }
  }
  std::printf("%-34s %10.3f M symbols/s  (%zu strings, %zu symbols, median of %d)\n",
              "validate (20-200 symbols)", Median(rates) / 1e6, strings.size(), symbols, reps);

  // One long take: 50k moves, then catch, 50k dribbles, shoot.
  std::vector<SymbolId> take(50000, g.find_symbol("run"));
  take.push_back(g.find_symbol("catch"));
  take.insert(take.end(), 50000, g.find_symbol("dribble"));
  take.push_back(g.find_symbol("shoot"));
  for (bool leo : {true, false}) {
    std::vector<SymbolId> input =
        leo ? take : std::vector<SymbolId>(take.begin() + 45000, take.begin() + 55002);
    if (!leo) input.back() = g.find_symbol("shoot");
    // The first call grows the parser's buffers (page faults on fresh memory); time the second,
    // as a long-running process (the annotator, a batch validation) sees it.
    auto cold_start = Clock::now();
    parser.BuildChart(input, sa, leo);
    const double cold = Seconds(cold_start);
    auto t0 = Clock::now();
    const uint32_t consumed = parser.BuildChart(input, sa, leo);
    const double seconds = Seconds(t0);
    size_t items = 0;
    for (uint32_t i = 0; i < parser.set_count(); ++i) items += parser.set(i).size();
    std::printf(
        "%-34s %10.3f M symbols/s  (%zu symbols, %.1f items/symbol, %s; first call %.3f M/s)\n",
        leo ? "long take, Leo memo" : "long take, plain Earley", input.size() / seconds / 1e6,
        input.size(), static_cast<double>(items) / input.size(),
        consumed == input.size() ? "parsed" : "FAILED", input.size() / cold / 1e6);
  }

  // Trees (and counts) on the short strings.
  {
    auto t0 = Clock::now();
    size_t trees = 0, tree_symbols = 0;
    for (size_t i = 0; i < std::min<size_t>(strings.size(), 2000); ++i) {
      ParseResult r = ParseWithTree(parser, strings[i], sa);
      trees += r.trees.count;
      tree_symbols += strings[i].size();
    }
    std::printf("%-34s %10.3f M symbols/s  (%zu strings, %zu trees: unambiguous)\n",
                "parse tree + count", tree_symbols / Seconds(t0) / 1e6,
                std::min<size_t>(strings.size(), 2000), trees);
  }

  // Random derivation.
  {
    std::vector<double> us;
    for (int i = 0; i < 20000; ++i) {
      auto t0 = Clock::now();
      auto tree = deriver.Derive(sa, {1, 64}, rng);
      us.push_back(Seconds(t0) * 1e6);
      if (!tree.ok()) return 1;
    }
    std::printf("%-34s %8.2f µs %8.2f µs %10zu\n", "derive (1-64 symbols)", Median(us),
                Percentile(us, 0.99), us.size());
  }
  return 0;
}

}  // namespace
}  // namespace mogra::bench

namespace {

int Main(int argc, char** argv) {
  CLI::App app{
      "mogra_bench_grammar: speed of suggestion, validation, trees and derivation (basketball.mg)"};
  std::string grammar = std::string(MOGRA_BENCH_SOURCE_DIR) + "/grammars/basketball.mg";
  size_t symbols = 1000000;
  int reps = 5;
  app.add_option("--grammar", grammar, "Grammar file");
  app.add_option("--symbols", symbols, "Symbols to validate per repetition")
      ->check(CLI::PositiveNumber);
  app.add_option("--reps", reps, "Repetitions (the median is reported)")
      ->check(CLI::PositiveNumber);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  return mogra::bench::Run(grammar, symbols, reps);
}

}  // namespace

int main(int argc, char** argv) {
  return mogra::bench::GuardedMain("mogra_bench_grammar", argc, argv, Main);
}
