// mogra.Grammar: validate, suggest and sample on action strings (grammars/earley.h,
// grammars/derivation.h), with the CLI's diagnostics.
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <random>

#include "grammars/derivation.h"
#include "grammars/earley.h"
#include "grammars/grammar.h"
#include "grammars/mg_reader.h"
#include "grammars/parse_tree.h"
#include "python/bindings.h"

namespace mogra::python {
namespace {

// `mogra validate`'s verdict on one action string.
struct Validation {
  bool valid = false;
  std::vector<std::string> actions;
  uint32_t position = 0;
  std::vector<std::string> expected;
  bool end_expected = false, unknown_symbol = false;
  std::string message, tree;
  uint64_t trees = 0;
  bool infinitely_many_trees = false;
};

struct PySuggestion {
  bool prefix_valid = false, complete = false;
  uint32_t failed_at = 0;
  std::vector<std::string> next;
  std::string message;
};

// A list of names, or one string of names separated by spaces or commas (as the CLI takes).
std::vector<std::string> Actions(const py::object& symbols) {
  std::vector<std::string> out;
  auto split = [&out](std::string text) {
    std::replace(text.begin(), text.end(), ',', ' ');
    size_t i = 0;
    while (i < text.size()) {
      const size_t j = text.find(' ', i);
      const size_t stop = j == std::string::npos ? text.size() : j;
      if (stop > i) out.push_back(text.substr(i, stop - i));
      i = stop + 1;
    }
  };
  if (py::isinstance<py::str>(symbols)) {
    split(symbols.cast<std::string>());
  } else {
    for (const py::handle s : symbols) out.push_back(py::str(s));
  }
  return out;
}

std::vector<std::string> Names(const Grammar& g, const std::vector<SymbolId>& ids) {
  std::vector<std::string> out;
  out.reserve(ids.size());
  for (SymbolId s : ids) out.push_back(g.symbol_name(s));
  return out;
}

}  // namespace

void BindGrammar(py::module_& m) {
  py::class_<Validation>(m, "Validation",
                         "The verdict of Grammar.validate: truthy when the string is valid.")
      .def_readonly("valid", &Validation::valid)
      .def_readonly("actions", &Validation::actions)
      .def_readonly("position", &Validation::position,
                    "Invalid: the first position (0-based) with no continuation; len(actions) "
                    "when the string is a proper prefix of a valid one.")
      .def_readonly("expected", &Validation::expected, "Terminals valid at `position`.")
      .def_readonly("end_expected", &Validation::end_expected)
      .def_readonly("unknown_symbol", &Validation::unknown_symbol,
                    "The action at `position` is not a terminal of the grammar.")
      .def_readonly("message", &Validation::message, "The CLI's one-line diagnostic.")
      .def_readonly("tree", &Validation::tree, "Valid: the first parse tree, indented text.")
      .def_readonly("trees", &Validation::trees, "Valid: how many parse trees.")
      .def_readonly("infinitely_many_trees", &Validation::infinitely_many_trees)
      .def("__bool__", [](const Validation& v) { return v.valid; })
      .def("__repr__", [](const Validation& v) {
        return v.valid ? std::string("<mogra.Validation valid>")
                       : "<mogra.Validation invalid: " + v.message + ">";
      });
  py::class_<PySuggestion>(m, "Suggestion", "What may follow a prefix (Grammar.suggest).")
      .def_readonly("prefix_valid", &PySuggestion::prefix_valid)
      .def_readonly("failed_at", &PySuggestion::failed_at)
      .def_readonly("complete", &PySuggestion::complete, "The prefix is itself a valid string.")
      .def_readonly("next", &PySuggestion::next, "Terminals that may come next.")
      .def_readonly("message", &PySuggestion::message)
      .def("__repr__", [](const PySuggestion& s) {
        std::string next;
        for (const std::string& n : s.next) next += (next.empty() ? "" : " ") + n;
        return s.prefix_valid ? "<mogra.Suggestion next: " + next + ">"
                              : "<mogra.Suggestion invalid prefix: " + s.message + ">";
      });

  py::class_<Grammar>(m, "Grammar", "A motion grammar read from a .mg file.")
      .def(py::init([](const std::filesystem::path& path) {
             return Unwrap(LoadGrammar(path.string()));
           }),
           py::arg("path"))
      .def_property_readonly("name", &Grammar::name)
      .def_property_readonly("file", &Grammar::file)
      .def_property_readonly(
          "terminals",
          [](const Grammar& g) {
            std::vector<std::string> out;
            for (SymbolId t = 0; t < g.terminal_count(); ++t) out.push_back(g.symbol_name(t));
            return out;
          },
          "The terminals: the symbols clips carry.")
      .def_property_readonly(
          "starts",
          [](const Grammar& g) {
            return Names(g, std::vector<SymbolId>(g.starts().begin(), g.starts().end()));
          },
          "The start symbols.")
      .def(
          "validate",
          [](const Grammar& g, const py::object& symbols, const std::string& start) {
            Validation v;
            v.actions = Actions(symbols);
            const SymbolId s = Unwrap(g.ResolveStart(start));
            py::gil_scoped_release release;
            EarleyParser parser(g);
            const std::vector<SymbolId> ids = ActionIds(g, v.actions);
            ParseResult result = ParseWithTree(parser, ids, s);
            v.valid = result.valid;
            if (result.valid) {
              v.tree = FormatTree(g, result.tree);
              v.trees = result.trees.count;
              v.infinitely_many_trees = result.trees.saturated;
            } else {
              const Diagnostic d = parser.Diagnose(ids, s, v.actions);
              v.position = d.position;
              v.expected = Names(g, d.expected);
              v.end_expected = d.end_expected;
              v.unknown_symbol = d.unknown_symbol;
              v.message = d.message;
            }
            return v;
          },
          py::arg("symbols"), py::kw_only(), py::arg("start") = "",
          "Validates an action string (a list of terminals, or one string of them separated by "
          "spaces or commas) from `start` (default: any start symbol), as `mogra validate`.")
      .def(
          "suggest",
          [](const Grammar& g, const py::object& prefix, const std::string& start) {
            const std::vector<std::string> actions = Actions(prefix);
            const SymbolId s = Unwrap(g.ResolveStart(start));
            py::gil_scoped_release release;
            EarleyParser parser(g);
            const std::vector<SymbolId> ids = ActionIds(g, actions);
            const Suggestion found = parser.Suggest(ids, s);
            PySuggestion out;
            out.prefix_valid = found.prefix_valid;
            out.complete = found.complete;
            out.failed_at = found.failed_at;
            out.next = Names(g, found.next);
            if (!found.prefix_valid) out.message = parser.Diagnose(ids, s, actions).message;
            return out;
          },
          py::arg("prefix"), py::kw_only(), py::arg("start") = "",
          "The terminals that may follow `prefix`, as `mogra suggest`.")
      .def(
          "sample",
          [](const Grammar& g, uint32_t n, uint64_t seed, const std::string& start,
             uint32_t min_length, uint32_t max_length) {
            const SymbolId s = Unwrap(g.ResolveStart(start));
            std::vector<std::vector<std::string>> out;
            RandomDeriver deriver(g, std::max<uint32_t>(max_length, 1));
            std::mt19937_64 rng(seed);
            for (uint32_t i = 0; i < n; ++i) {
              ParseTree tree = Unwrap(deriver.Derive(s, {min_length, max_length}, rng));
              out.push_back(Names(g, tree.Leaves()));
            }
            return out;
          },
          py::arg("n"), py::kw_only(), py::arg("seed") = 1, py::arg("start") = "",
          py::arg("min_length") = 1, py::arg("max_length") = 32,
          "n random action strings derived from `start` (default: the first start symbol), "
          "each of min_length..max_length terminals; the same seed gives the same strings.")
      .def("__repr__", [](const Grammar& g) {
        return "<mogra.Grammar '" + g.name() + "' " + std::to_string(g.terminal_count()) +
               " terminals>";
      });
}

}  // namespace mogra::python
